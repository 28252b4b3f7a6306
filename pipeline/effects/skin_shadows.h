// The `skin-shadows` effect: hair shadows on the meshes (the head), with ambient and
// specular occlusion, ray-marched through the hair density volume (the talk: "For skin
// pixels, we use volumetric raymarch shadows ... we can get ambient and specular occlusion
// with the same method"; DESIGN.md: "Hair shadows on skin use the volume ray-march").
//
// Passes (slot BeforeMeshShade, after mesh_raster, before mesh_shade):
//   density       the shared hair density volume (methods/density_volume.h), ours only if no
//                 effect prepared before us built one (the simulation's then serves). When the
//                 visibility method (volume-raymarch, probes) builds one afterwards, it
//                 re-creates the buffers and the graph keeps its pass, moved ahead of
//                 skin_shadows, and drops ours (shared producers: PassGraph::compile).
//   skin_shadows  per mesh pixel (surface from `mesh_vis`): transmittance towards each
//                 shadow-casting light, AO over cosine-distributed directions, SO along the
//                 view ray's reflection (shaders/stages/skin_shadows.comp.glsl) -> `skin_shadow`.
// mesh_shade then multiplies each shadow-casting light's term by its factor and the
// shadow-casting environment's term by the AO. The meshes are Lambertian (no view-dependent
// term), so SO is computed and stored (download_skin_shadows, skin_shadow_debug_image) but
// scales nothing. Lights with shadows:false are untouched. The head casts no shadow on itself.
#pragma once
#include <memory>

#include "methods/density_volume.h"
#include "pipeline/core/image.h"
#include "pipeline/effect.h"

namespace strandlab {


class SkinShadowsEffect : public Effect {
public:
    std::string name() const override { return "skin-shadows"; }
    std::string description() const override {
        return "hair shadows and ambient occlusion on the meshes, ray-marched through the density volume";
    }
    std::vector<std::string> sections() const override { return {"skin_shadows"}; }
    void prepare(EffectSetup& s) override;
    void update_frame(FrameUpdate& f) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;

    // True when the density grid is this effect's own (nobody else built one).
    bool owns_grid() const { return own_ && res_ && res_->owner("density") == "effect:" + name(); }

private:
    SkinShadowParams params_;  // the scene's `skin_shadows`
    Resources* res_ = nullptr;
    std::unique_ptr<DensityVolume> own_;
    uint64_t bytes_ = 0;
};

// Bytes of `skin_shadow` per pixel: (stride + 1) uints, stride = (lights + 3) / 4.
inline uint32_t skin_shadow_words(uint32_t lights) { return (lights + 3) / 4 + 1; }

// The factors of the last frame, per pixel (row-major from the top-left).
struct SkinShadowFactors {
    uint32_t width = 0, height = 0, lights = 0;
    std::vector<float> light;  // [pixel * lights + l]: transmittance (1: unshadowed or not shadow-casting)
    std::vector<float> ao, so;
};
SkinShadowFactors download_skin_shadows(gpu::Context& ctx, Resources& res, const FrameSetup& setup);
// Debug view, three grey panels side by side (values in [0, 1]): light `light`'s factor | AO | SO.
Image skin_shadow_debug_image(const SkinShadowFactors& f, uint32_t light);

}  // namespace strandlab
