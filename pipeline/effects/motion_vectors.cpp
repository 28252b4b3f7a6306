#include "pipeline/effects/motion_vectors.h"

namespace strandlab {

void MotionVectorsEffect::prepare(EffectSetup& s) {
    full_ = s.scene.motion_vectors.full_precision;
    for (auto& g : s.assets.grooms) vertices_ += uint32_t(g.vertex_count());
    size_t pixels = size_t(s.setup.resolution.x) * s.setup.resolution.y;
    s.res.create("motion", BufferSize{SizeUnit::ScreenPixel, pixels, 16});
    cache_bytes_ = uint64_t(vertices_) * (full_ ? 8 : 4);
    auto& cache = s.res.create("motion_cache", BufferSize{SizeUnit::GroomVertex, vertices_, 2u * (full_ ? 8 : 4)});  // two frames
    gpu::fill(s.gpu, cache, 0u);
}

std::vector<PassPtr> MotionVectorsEffect::passes(gpu::Context& ctx) {
    std::vector<PassPtr> out;
    out.push_back(make_motion_pass(ctx, vertices_, full_, state_));
    return out;
}

void MotionVectorsEffect::update_frame(FrameUpdate& f) {
    // A new frame swaps the cache halves: the last frame's cache becomes "previous".
    if (!started_) {
        started_ = true;
    } else if (f.frame != last_frame_) {
        state_->write_half ^= 1u;
        state_->has_prev = 1;
    }
    last_frame_ = f.frame;
    f.report["motion-vectors"] = {{"precision", full_ ? "float32 x 2" : "unorm16 x 2"},
                                  {"cache_bytes", cache_bytes_},
                                  {"has_previous", state_->has_prev == 1}};
}

}  // namespace strandlab
