// deep-opacity: deep opacity maps (Yuksel and Keyser 2008) per shadow-casting light, the
// anchor the talk set aside for its memory ("Deep opacity maps were considered at first but
// ultimately discarded due to memory requirements") and for rasterizing the hair once per
// light. Per frame and light: a depth map of the nearest hair (dom_depth, with the head
// mesh's depth alongside), the expected fibre crossings of every segment splatted into
// `layers` depth layers behind it and summed front to back (dom_accumulate), and a lookup
// per vertex that interpolates the cumulative crossings (dom_lookup): transmittance =
// t^crossings, 0 behind the head.
//
// Layers are uniform: layer k covers [k, k+1) * layer_spacing * (the groom's depth extent
// along the light) behind the texel's first hair, the last layer everything beyond. The
// paper lets the layers grow; uniform spacing keeps the interpolation exact for a uniform
// slab and makes `layers * layer_spacing` the depth of hair resolved (the default 4 x 0.1
// covers 40% of the groom's extent, more than the shell of hair in front of a scalp).
#pragma once
#include <cstdint>
#include <vector>

#include "methods/visibility_method.h"
#include "shared/gpu_types.h"

namespace strandlab {

// The maps' memory, the number the talk's decision rests on.
struct DeepOpacityMemory {
    uint32_t map_size = 0, layers = 0, maps = 0;
    uint64_t layer_bytes = 0;   // map_size^2 * layers * maps * 4 (cumulative crossings, 32-bit)
    uint64_t depth_bytes = 0;   // map_size^2 * maps * 4 each for the hair start depth and the mesh depth
    uint64_t total() const { return layer_bytes + 2 * depth_bytes; }
};
DeepOpacityMemory deep_opacity_memory(uint32_t map_size, uint32_t layers, uint32_t maps);

// Map index of every light of frame.light[] (UINT32_MAX: no map, visibility 1): the
// shadow-casting lights in order, the environment's directions only if `environment`.
std::vector<uint32_t> deep_opacity_light_maps(const std::vector<shader::LightGpu>& lights, bool environment);

class DeepOpacityMethod : public VisibilityMethod {
public:
    std::string name() const override { return "deep-opacity"; }
    std::string description() const override {
        return "deep opacity maps (Yuksel and Keyser 2008) per shadow-casting light: hair rasterized per light "
               "into depth layers of fibre crossings";
    }
    ParamTable parameters() const override;
    bool provides_visibility() const override { return true; }
    void prepare(MethodSetup& ms) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;
    nlohmann::json report() const override;

    // Throws strandlab::Error naming the parameter if a value is out of range.

private:
    DeepOpacityMemory memory_;
    std::vector<uint32_t> map_of_light_;
    uint32_t vertices_ = 0, triangles_ = 0, lights_ = 0;
    uint64_t visibility_bytes_ = 0;
};

}  // namespace strandlab
