// atlas_alloc: tiles of the visibility atlas per model from its real screen bounds,
// downscaled when they do not fit (shaders/stages/atlas_alloc.comp.glsl). The bounds are
// the transform's, or with culling the visible segments' (cull_state).
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class AtlasAllocPass : public Pass {
public:
    AtlasAllocPass(gpu::Context& ctx, bool from_cull)
        : Pass(ctx),
          prog_(program("atlas_alloc", {from_cull ? 1u : 0u},
                        {from_cull ? std::string("model_screen") : std::string("cull_state")})) {}
    std::string name() const override { return "atlas_alloc"; }
    void record(PassContext& pc) override { dispatch_named(pc, prog_, NoPush{}, 1); }

private:
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_atlas_alloc_pass(gpu::Context& ctx, bool from_cull) {
    return std::make_unique<AtlasAllocPass>(ctx, from_cull);
}
}  // namespace strandlab
