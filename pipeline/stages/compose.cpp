// compose: hair models and transparents over the meshes, back to front
// (shaders/stages/compose.comp.glsl; CPU twin in cpu_compose.cpp).
#include "pipeline/stages/stages.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class ComposePass : public Pass {
public:
    ComposePass(gpu::Context& ctx, uint32_t degree) : ctx_(ctx), prog_(gpu::create_program(ctx, "compose", {degree})) {}
    ~ComposePass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "compose"; }
    std::vector<std::string> inputs() const override {
        return {"frame",      "models",       "clip_vertices", "shaded",       "atlas",
                "mesh_color", "vertex_flags", "mesh_depth",    "compose_items", "transparents"};
    }
    std::vector<std::string> outputs() const override { return {"out_color", "out_depth"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        gpu::dispatch_push(ctx_, pc.cmd, prog_,
                      {&r.get("frame"), &r.get("models"), &r.get("clip_vertices"), &r.get("shaded"), &r.get("atlas"),
                       &r.get("mesh_color"), &r.get("out_color"), &r.get("vertex_flags"), &r.get("mesh_depth"),
                       &r.get("compose_items"), &r.get("transparents"), &r.get("out_depth")},
                      shader::ComposePush{pc.setup.atlas_pixels}, gpu::groups_for(pc.setup.resolution.x, 8),
                      gpu::groups_for(pc.setup.resolution.y, 8));
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_compose_pass(gpu::Context& ctx, uint32_t degree) { return std::make_unique<ComposePass>(ctx, degree); }
}  // namespace strandlab
