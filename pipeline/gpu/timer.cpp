#include "pipeline/gpu/timer.h"

#include "pipeline/core/error.h"

namespace strandlab::gpu {

Timer::Timer(Context& ctx, uint32_t max_passes) : ctx_(ctx), max_(max_passes) {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = 2 * max_ + 2;  // the last pair is the frame's
    VK_CHECK(vkCreateQueryPool(ctx.device, &qi, nullptr, &pool_));
}

Timer::~Timer() { vkDestroyQueryPool(ctx_.device, pool_, nullptr); }

void Timer::reset(VkCommandBuffer cmd) {
    vkCmdResetQueryPool(cmd, pool_, 0, 2 * max_ + 2);
    names_.clear();
    owners_.clear();
    frame_marked_ = false;
    frame_ms_ = 0;
}

void Timer::frame_begin(VkCommandBuffer cmd) {
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool_, 2 * max_);
}

void Timer::frame_end(VkCommandBuffer cmd) {
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, 2 * max_ + 1);
    frame_marked_ = true;
}

void Timer::begin(VkCommandBuffer cmd, const std::string& name, const std::string& owner) {
    if (names_.size() >= max_) fail("more than {} timed passes in one frame", max_);
    // Latched once every earlier command has finished (not when the command is reached, as
    // TOP_OF_PIPE would be): with the graph's barrier before each timed pass, the pair then
    // spans this pass alone.
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, uint32_t(2 * names_.size()));
    names_.push_back(name);
    owners_.push_back(owner);
}

void Timer::end(VkCommandBuffer cmd) {
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, uint32_t(2 * names_.size() - 1));
}

std::vector<PassTime> Timer::results() {
    std::vector<PassTime> out;
    if (frame_marked_) {
        uint64_t f[2];
        VK_CHECK(vkGetQueryPoolResults(ctx_.device, pool_, 2 * max_, 2, sizeof(f), f, 8,
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        frame_ms_ = double(f[1] - f[0]) * ctx_.timestamp_period_ns * 1e-6;
    }
    if (names_.empty()) return out;
    std::vector<uint64_t> ts(2 * names_.size());
    VK_CHECK(vkGetQueryPoolResults(ctx_.device, pool_, 0, uint32_t(ts.size()), ts.size() * 8, ts.data(), 8,
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (size_t i = 0; i < names_.size(); ++i)
        out.push_back({names_[i], double(ts[2 * i + 1] - ts[2 * i]) * ctx_.timestamp_period_ns * 1e-6, owners_[i]});
    return out;
}

}  // namespace strandlab::gpu
