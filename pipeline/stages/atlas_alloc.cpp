// atlas_alloc: tiles of the visibility atlas per model from its real screen bounds,
// downscaled when they do not fit (shaders/stages/atlas_alloc.comp.glsl).
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class AtlasAllocPass : public Pass {
public:
    explicit AtlasAllocPass(gpu::Context& ctx) : ctx_(ctx), prog_(gpu::create_program(ctx, "atlas_alloc")) {}
    ~AtlasAllocPass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "atlas_alloc"; }
    std::vector<std::string> inputs() const override { return {"frame", "models"}; }
    std::vector<std::string> outputs() const override { return {"models"}; }
    void record(PassContext& pc) override {
        gpu::dispatch(ctx_, pc.cmd, prog_, {&pc.res.get("frame"), &pc.res.get("models")}, 1);
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_atlas_alloc_pass(gpu::Context& ctx) { return std::make_unique<AtlasAllocPass>(ctx); }
}  // namespace strandlab
