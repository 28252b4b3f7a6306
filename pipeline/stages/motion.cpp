// motion: per-pixel motion vectors of the hair from the previous frame's vertex cache, then
// this frame's cache (shaders/stages/motion.comp.glsl, motion_store.comp.glsl).
#include "pipeline/stages/motion.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class MotionPass : public Pass {
public:
    MotionPass(gpu::Context& ctx, uint32_t vertices, bool full, std::shared_ptr<const MotionState> state)
        : ctx_(ctx),
          motion_(gpu::create_program(ctx, "motion", {full ? 1u : 0u})),
          store_(gpu::create_program(ctx, "motion_store", {full ? 1u : 0u})),
          vertices_(vertices),
          words_(full ? 2u : 1u),
          state_(std::move(state)) {}
    ~MotionPass() override {
        gpu::destroy_program(ctx_, motion_);
        gpu::destroy_program(ctx_, store_);
    }
    std::string name() const override { return "motion"; }
    std::vector<std::string> inputs() const override { return {"frame", "models", "atlas", "positions", "motion_cache"}; }
    std::vector<std::string> outputs() const override { return {"motion", "motion_cache"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        uint32_t half = vertices_ * words_;
        shader::MotionPush mp{pc.setup.atlas_pixels, (1u - state_->write_half) * half, state_->has_prev};
        gpu::dispatch_push(ctx_, pc.cmd, motion_,
                           {&r.get("frame"), &r.get("models"), &r.get("atlas"), &r.get("positions"),
                            &r.get("motion_cache"), &r.get("motion")},
                           mp, gpu::groups_for(pc.setup.resolution.x, 8), gpu::groups_for(pc.setup.resolution.y, 8));
        gpu::compute_barrier(pc.cmd);
        shader::MotionStorePush sp{vertices_, state_->write_half * half};
        gpu::dispatch_push(ctx_, pc.cmd, store_, {&r.get("frame"), &r.get("positions"), &r.get("motion_cache")}, sp,
                           gpu::groups_for(vertices_, store_.local_size[0]));
    }

private:
    gpu::Context& ctx_;
    gpu::Program motion_, store_;
    uint32_t vertices_, words_;
    std::shared_ptr<const MotionState> state_;
};
}  // namespace
PassPtr make_motion_pass(gpu::Context& ctx, uint32_t vertices, bool full_precision,
                         std::shared_ptr<const MotionState> state) {
    return std::make_unique<MotionPass>(ctx, vertices, full_precision, std::move(state));
}
}  // namespace strandlab
