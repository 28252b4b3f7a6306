// The `shadow-maps` effect: shadows on the meshes (head, shoulders, floor) from one
// orthographic depth map per shadow-casting directional light, with the hair casting into
// them through a shadow proxy per groom, as the talk does ("we did a very simple sculpted
// shadow proxy with inverted faces, that we draw into shadow maps"; there the proxy exists
// because "missing shadow is very visible on the floor").
//
// Why a proxy and not the hair's own coverage: it is the talk's choice, and its cost is a few
// thousand triangles per groom, independent of the strand count, where a strand opacity map
// would re-rasterize every segment per light (the visibility methods already do that for the
// hair itself). Against the path tracer a proxy is an opaque stand-in: it darkens the thin
// fringe of a groom's shadow fully where real hair lets some light through, which is what a
// testbed user comparing against the path tracer must see measured (results/shadow-maps/).
// A groom's proxy is generated from its strands' envelope (pipeline/core/shadow_proxy.h), or
// is the user's sculpted mesh (`shadow_maps.proxies`). Proxies are built from the rest pose:
// under skinning or simulation they do not follow the hair.
//
// Pass (slot BeforeMeshShade): `shadow_map` uploads the maps' matrices, clears the maps and
// rasterizes meshes (layer 0) and proxies (layer 1, faces turned away from the light only)
// (shaders/stages/shadow_map.comp.glsl). mesh_shade, specialised with SHADOW_MAPS, multiplies
// each shadow-casting light with a map by its PCF lookup (shaders/shared/shadow_lookup.glsl).
// Point and spot lights get no map (they stay unshadowed on meshes, as without the effect).
// With `skin-shadows` also on, the proxies do not shadow the meshes grooms attach to: the skin
// there takes the hair's shadow from the density volume, as in the talk.
#pragma once
#include <memory>

#include "pipeline/effect.h"
#include "shared/shadow_map.h"

namespace strandlab {

class ShadowMapsEffect : public Effect {
public:
    std::string name() const override { return "shadow-maps"; }
    std::string description() const override {
        return "depth maps of the meshes and the grooms' shadow proxies, read with PCF by the mesh shading";
    }
    std::vector<std::string> sections() const override { return {"shadow_maps"}; }
    void prepare(EffectSetup& s) override;
    void update_frame(FrameUpdate& f) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;

    // What prepare built (for tests and the report).
    uint32_t map_count() const { return maps_; }
    uint32_t proxy_triangles() const { return proxy_triangles_; }

private:
    ShadowMapSettings settings_;
    std::shared_ptr<shader::ShadowFrameGpu> frame_ = std::make_shared<shader::ShadowFrameGpu>();
    std::vector<uint32_t> map_light_;  // frame light index of each map
    Bounds casters_;                   // world bounds of everything drawn into the maps (rest pose, padded)
    uint32_t maps_ = 0, mesh_triangles_ = 0, proxy_triangles_ = 0;
    nlohmann::json report_;
};

// The maps of the last frame, for tests: depth[(map * SHADOW_LAYERS + layer) * res^2 + y * res + x]
// as floats in [0, 1] (1 where nothing was drawn; SHADOW_EMPTY reads as 1).
struct ShadowMapsReadback {
    uint32_t maps = 0, resolution = 0;
    std::vector<float> depth;
    shader::ShadowFrameGpu frame{};
};
ShadowMapsReadback download_shadow_maps(gpu::Context& ctx, Resources& res);

}  // namespace strandlab
