// transform: clip-space positions cached per vertex (shaders/stages/transform.comp.glsl).
#include "pipeline/stages/stages.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class TransformPass : public Pass {
public:
    explicit TransformPass(gpu::Context& ctx) : ctx_(ctx), prog_(gpu::create_program(ctx, "transform")) {}
    ~TransformPass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "transform"; }
    std::vector<std::string> inputs() const override { return {"frame", "models", "positions"}; }
    std::vector<std::string> outputs() const override { return {"clip_vertices", "models"}; }
    void record(PassContext& pc) override {
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            gpu::dispatch_push(ctx_, pc.cmd, prog_,
                          {&pc.res.get("frame"), &pc.res.get("models"), &pc.res.get("positions"), &pc.res.get("clip_vertices")},
                          shader::ModelPush{m}, gpu::groups_for(pc.setup.models[m].vertex_count, prog_.local_size[0]));
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_transform_pass(gpu::Context& ctx) { return std::make_unique<TransformPass>(ctx); }
}  // namespace strandlab
