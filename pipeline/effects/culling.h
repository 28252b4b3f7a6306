// Culling effects (the talk, "Culling"). `occlusion-culling` and `hat-culling` each need the
// internal effect `culling`, which adds frustum culling and the passes: depth_downsample
// (with occlusion), cull, sort; with it the rasterizer draws the sorted visible list.
#pragma once
#include "pipeline/effect.h"

namespace strandlab {

class CullingEffect : public Effect {
public:
    std::string name() const override { return "culling"; }
    std::string description() const override {
        return "(internal, added by occlusion- and hat-culling) frustum culling, the cull and sort passes";
    }
    void prepare(EffectSetup& es) override;
    void update_frame(FrameUpdate& fu) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;

private:
    bool occlusion_ = false, hat_ = false;
    bool sort_ = true;  // FrameSetup::sort_segments at prepare
};

class OcclusionCullingEffect : public Effect {
public:
    std::string name() const override { return "occlusion-culling"; }
    std::string description() const override {
        return "segments behind the opaque depth (16x downscaled) are not drawn, nor shaded";
    }
    std::vector<std::string> requires_effects() const override { return {"culling"}; }
};

class HatCullingEffect : public Effect {
public:
    std::string name() const override { return "hat-culling"; }
    std::string description() const override {
        return "segments inside the hat's box, outside its preserving sphere, are not drawn";
    }
    std::vector<std::string> sections() const override { return {"hat"}; }
    std::vector<std::string> requires_effects() const override { return {"culling"}; }
};

// World -> hat box space (the box is [-1, 1]^3 there) at a frame.
glm::mat4 hat_box_matrix(const Hat& h, float frame);

}  // namespace strandlab
