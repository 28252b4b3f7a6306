// mesh_shade: mesh radiance (Lambert) and full-resolution depth (shaders/stages/mesh_shade.comp.glsl).
// With the skin-shadows effect (spec constant 0 on) it also reads `skin_shadow`; without it
// the program is specialised to the original shading, so the image is unchanged. With the
// shadow-maps effect (spec constant 1 on) it reads `shadow_frame`, `shadow_depth` and
// `shadow_receiver` (pipeline/effects/shadow_maps.h), likewise specialised away without it.
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class MeshShadePass : public Pass {
public:
    MeshShadePass(gpu::Context& ctx, bool skin_shadows, bool shadow_maps)
        : Pass(ctx), prog_(program("mesh_shade", {skin_shadows ? 1u : 0u, shadow_maps ? 1u : 0u},
                                   unused(skin_shadows, shadow_maps))) {}
    std::string name() const override { return "mesh_shade"; }
    void record(PassContext& pc) override {
        dispatch_named(pc, prog_, NoPush{}, gpu::groups_for(pc.setup.resolution.x, 8),
                       gpu::groups_for(pc.setup.resolution.y, 8));
    }

private:
    // Without an effect its bindings are specialised away.
    static std::vector<std::string> unused(bool skin_shadows, bool shadow_maps) {
        std::vector<std::string> out;
        if (!skin_shadows) out.push_back("skin_shadow");
        if (!shadow_maps) out.insert(out.end(), {"shadow_frame", "shadow_depth", "shadow_receiver"});
        return out;
    }
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_mesh_shade_pass(gpu::Context& ctx, bool skin_shadows, bool shadow_maps) {
    return std::make_unique<MeshShadePass>(ctx, skin_shadows, shadow_maps);
}
}  // namespace strandlab
