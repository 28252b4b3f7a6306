// GPU timestamps around passes: begin(name) / end() pairs recorded into a command buffer;
// results() after the submission completes gives milliseconds per pass.
#pragma once
#include <string>
#include <vector>

#include "pipeline/gpu/context.h"

namespace strandlab::gpu {

struct PassTime {
    std::string name;
    double ms;
    std::string owner;  // "pipeline", "effect:NAME" or "method" (PassGraph::add)
};

class Timer {
public:
    Timer(Context& ctx, uint32_t max_passes = 128);
    ~Timer();
    void reset(VkCommandBuffer cmd);
    void begin(VkCommandBuffer cmd, const std::string& name, const std::string& owner = "pipeline");
    void end(VkCommandBuffer cmd);
    // A timestamp pair around the whole frame's commands: the measured frame, which
    // overlapping or idle gaps between passes make differ from the sum of the passes.
    void frame_begin(VkCommandBuffer cmd);
    void frame_end(VkCommandBuffer cmd);
    std::vector<PassTime> results();
    // The frame pair's milliseconds after results() (0 if frame_begin/end were not recorded).
    double frame_ms() const { return frame_ms_; }

private:
    Context& ctx_;
    VkQueryPool pool_ = VK_NULL_HANDLE;
    uint32_t max_;
    std::vector<std::string> names_, owners_;
    bool frame_marked_ = false;
    double frame_ms_ = 0;
};

}  // namespace strandlab::gpu
