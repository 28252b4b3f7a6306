// The `motion-vectors` effect (the talk, "motion vectors"): the post-transform vertex cache
// of the previous frame, compressed to 2 x 16 bits (screen x, y; the shipped choice) or kept
// as 2 x float32 (`motion_vectors.full_precision`), gives each hair pixel's motion: pass
// `motion` (AfterCompose) writes `motion` (vec4 per pixel: xy current minus previous screen
// position in pixels, z the front sample's segment, w its t; w = -1 without hair) and then
// this frame's cache. The cache has two halves, swapped on each new frame, so re-rendering
// a frame (warm-up, timing) gives the same vectors.
#pragma once
#include <memory>

#include "pipeline/effect.h"
#include "pipeline/stages/motion.h"

namespace strandlab {

class MotionVectorsEffect : public Effect {
public:
    std::string name() const override { return "motion-vectors"; }
    std::string description() const override {
        return "per-pixel hair motion from the previous frame's compressed vertex cache";
    }
    std::vector<std::string> sections() const override { return {"motion_vectors"}; }
    void prepare(EffectSetup& s) override;
    void update_frame(FrameUpdate& f) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;
    std::vector<std::string> frame_outputs() const override { return {"motion"}; }  // read back per frame

private:
    std::shared_ptr<MotionState> state_ = std::make_shared<MotionState>();
    uint32_t vertices_ = 0;
    bool full_ = false;
    bool started_ = false;
    float last_frame_ = 0.f;
    uint64_t cache_bytes_ = 0;
};

}  // namespace strandlab
