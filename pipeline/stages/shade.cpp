// shade: per-vertex Marschner shading with the back end's light visibility
// (shaders/stages/shade.comp.glsl).
#include "pipeline/stages/stages.h"
#include "pipeline/stages/vertex_list.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class ShadePass : public Pass {
public:
    ShadePass(gpu::Context& ctx, bool vis)
        : Pass(ctx),
          // Unshadowed (spec constant 0 off) never reads the light visibility.
          prog_(program("shade", {vis ? 1u : 0u}, vis ? std::vector<std::string>{}
                                                     : std::vector<std::string>{"light_visibility"})) {}
    std::string name() const override { return "shade"; }
    void record(PassContext& pc) override {
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m) dispatch_listed(pc, prog_, shader::ModelPush{m}, m);
    }

private:
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_shade_pass(gpu::Context& ctx, bool use_visibility) { return std::make_unique<ShadePass>(ctx, use_visibility); }
}  // namespace strandlab
