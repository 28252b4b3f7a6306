// transform: clip-space positions cached per vertex (shaders/stages/transform.comp.glsl).
#include "pipeline/stages/stages.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class TransformPass : public Pass {
public:
    explicit TransformPass(gpu::Context& ctx) : Pass(ctx), prog_(program("transform")) {}
    std::string name() const override { return "transform"; }
    void record(PassContext& pc) override {
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            dispatch_named(pc, prog_, shader::ModelPush{m},
                           gpu::groups_for(pc.setup.models[m].vertex_count, prog_.local_size[0]));
    }

private:
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_transform_pass(gpu::Context& ctx) { return std::make_unique<TransformPass>(ctx); }
}  // namespace strandlab
