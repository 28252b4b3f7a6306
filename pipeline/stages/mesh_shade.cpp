// mesh_shade: mesh radiance (Lambert) and full-resolution depth (shaders/stages/mesh_shade.comp.glsl).
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class MeshShadePass : public Pass {
public:
    explicit MeshShadePass(gpu::Context& ctx) : ctx_(ctx), prog_(gpu::create_program(ctx, "mesh_shade")) {}
    ~MeshShadePass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "mesh_shade"; }
    std::vector<std::string> inputs() const override {
        return {"frame", "mesh_positions", "mesh_normals", "mesh_albedo", "mesh_indices", "mesh_vis"};
    }
    std::vector<std::string> outputs() const override { return {"mesh_color", "mesh_depth"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        gpu::dispatch(ctx_, pc.cmd, prog_,
                      {&r.get("frame"), &r.get("mesh_positions"), &r.get("mesh_normals"), &r.get("mesh_albedo"),
                       &r.get("mesh_indices"), &r.get("mesh_vis"), &r.get("mesh_color"), &r.get("mesh_depth")},
                      gpu::groups_for(pc.setup.resolution.x, 8), gpu::groups_for(pc.setup.resolution.y, 8));
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_mesh_shade_pass(gpu::Context& ctx) { return std::make_unique<MeshShadePass>(ctx); }
}  // namespace strandlab
