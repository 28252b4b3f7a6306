// motion: per-pixel motion vectors of the hair from the previous frame's vertex cache, then
// this frame's cache (shaders/stages/motion.comp.glsl, motion_store.comp.glsl).
#include "pipeline/stages/motion.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class MotionPass : public Pass {
public:
    MotionPass(gpu::Context& ctx, uint32_t vertices, bool full, std::shared_ptr<const MotionState> state)
        : Pass(ctx),
          motion_(program("motion", {full ? 1u : 0u})),
          store_(program("motion_store", {full ? 1u : 0u})),
          vertices_(vertices),
          words_(full ? 2u : 1u),
          state_(std::move(state)) {}
    std::string name() const override { return "motion"; }
    void record(PassContext& pc) override {
        uint32_t half = vertices_ * words_;
        shader::MotionPush mp{pc.setup.atlas_pixels, (1u - state_->write_half) * half, state_->has_prev};
        dispatch_named(pc, motion_, mp, gpu::groups_for(pc.setup.resolution.x, 8), gpu::groups_for(pc.setup.resolution.y, 8));
        gpu::compute_barrier(pc.cmd);
        shader::MotionStorePush sp{vertices_, state_->write_half * half};
        dispatch_named(pc, store_, sp, gpu::groups_for(vertices_, store_.local_size[0]));
    }

private:
    const gpu::Program &motion_, &store_;
    uint32_t vertices_, words_;
    std::shared_ptr<const MotionState> state_;
};
}  // namespace
PassPtr make_motion_pass(gpu::Context& ctx, uint32_t vertices, bool full_precision,
                         std::shared_ptr<const MotionState> state) {
    return std::make_unique<MotionPass>(ctx, vertices, full_precision, std::move(state));
}
}  // namespace strandlab
