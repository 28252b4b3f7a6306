// atlas_alloc: tiles of the visibility atlas per model from its real screen bounds,
// downscaled when they do not fit (shaders/stages/atlas_alloc.comp.glsl).
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class AtlasAllocPass : public Pass {
public:
    explicit AtlasAllocPass(gpu::Context& ctx) : Pass(ctx), prog_(program("atlas_alloc")) {}
    std::string name() const override { return "atlas_alloc"; }
    void record(PassContext& pc) override { dispatch_named(pc, prog_, NoPush{}, 1); }

private:
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_atlas_alloc_pass(gpu::Context& ctx) { return std::make_unique<AtlasAllocPass>(ctx); }
}  // namespace strandlab
