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
};

class Timer {
public:
    Timer(Context& ctx, uint32_t max_passes = 128);
    ~Timer();
    void reset(VkCommandBuffer cmd);
    void begin(VkCommandBuffer cmd, const std::string& name);
    void end(VkCommandBuffer cmd);
    std::vector<PassTime> results();

private:
    Context& ctx_;
    VkQueryPool pool_ = VK_NULL_HANDLE;
    uint32_t max_;
    std::vector<std::string> names_;
};

}  // namespace strandlab::gpu
