// The `motion` pass of the motion-vectors effect (pipeline/effects/motion_vectors.h):
// per-pixel motion from the previous frame's vertex cache, then this frame's cache.
#pragma once
#include <memory>

#include "pipeline/stages/pass.h"

namespace strandlab {

// Which half of the two-half cache this frame writes, and whether the other holds a frame.
struct MotionState {
    uint32_t write_half = 0;
    uint32_t has_prev = 0;
};

PassPtr make_motion_pass(gpu::Context& ctx, uint32_t vertices, bool full_precision,
                         std::shared_ptr<const MotionState> state);

}  // namespace strandlab
