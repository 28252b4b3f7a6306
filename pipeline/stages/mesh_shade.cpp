// mesh_shade: mesh radiance (Lambert) and full-resolution depth (shaders/stages/mesh_shade.comp.glsl).
// With the skin-shadows effect (spec constant 0 on) it also reads `skin_shadow`; without it
// the program is specialised to the original shading, so the image is unchanged.
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class MeshShadePass : public Pass {
public:
    MeshShadePass(gpu::Context& ctx, bool skin_shadows)
        : ctx_(ctx), skin_(skin_shadows), prog_(gpu::create_program(ctx, "mesh_shade", {skin_shadows ? 1u : 0u})) {}
    ~MeshShadePass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "mesh_shade"; }
    std::vector<std::string> inputs() const override {
        std::vector<std::string> in{"frame", "mesh_positions", "mesh_normals", "mesh_albedo", "mesh_indices", "mesh_vis"};
        if (skin_) in.push_back("skin_shadow");
        return in;
    }
    std::vector<std::string> outputs() const override { return {"mesh_color", "mesh_depth"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        // Without the effect the shadow binding is never read: mesh_vis (read-only) stands in.
        gpu::Buffer& shadow = skin_ ? r.get("skin_shadow") : r.get("mesh_vis");
        gpu::dispatch(ctx_, pc.cmd, prog_,
                      {&r.get("frame"), &r.get("mesh_positions"), &r.get("mesh_normals"), &r.get("mesh_albedo"),
                       &r.get("mesh_indices"), &r.get("mesh_vis"), &r.get("mesh_color"), &r.get("mesh_depth"), &shadow},
                      gpu::groups_for(pc.setup.resolution.x, 8), gpu::groups_for(pc.setup.resolution.y, 8));
    }

private:
    gpu::Context& ctx_;
    bool skin_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_mesh_shade_pass(gpu::Context& ctx, bool skin_shadows) {
    return std::make_unique<MeshShadePass>(ctx, skin_shadows);
}
}  // namespace strandlab
