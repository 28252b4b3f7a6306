// compose: hair models and transparents over the meshes, back to front
// (shaders/stages/compose.comp.glsl; CPU twin in cpu_compose.cpp).
#include "pipeline/stages/stages.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class ComposePass : public Pass {
public:
    ComposePass(gpu::Context& ctx, uint32_t degree) : Pass(ctx), prog_(program("compose", {degree})) {}
    std::string name() const override { return "compose"; }
    void record(PassContext& pc) override {
        dispatch_named(pc, prog_, shader::ComposePush{pc.setup.atlas_pixels}, gpu::groups_for(pc.setup.resolution.x, 8),
                       gpu::groups_for(pc.setup.resolution.y, 8));
    }

private:
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_compose_pass(gpu::Context& ctx, uint32_t degree) { return std::make_unique<ComposePass>(ctx, degree); }
}  // namespace strandlab
