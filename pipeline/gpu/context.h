// Headless Vulkan: one compute queue on a device picked by name (lavapipe by default).
#pragma once
#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "pipeline/gpu/check.h"

namespace strandlab::gpu {

struct ContextOptions {
    std::string device;       // case-insensitive substring of the device name; "" = lavapipe, else the first
    bool validation = false;  // Khronos validation layer; also on when STRANDLAB_VALIDATION=1
    // Capture each pipeline's compiler statistics (VK_KHR_pipeline_executable_properties;
    // NVIDIA's include the register count, which bounds occupancy). Without the extension,
    // a warning and none.
    bool pipeline_stats = false;
};

struct PipelineStatistic {
    std::string name;  // as the driver names it ("Register Count", ...)
    double value = 0;  // booleans as 0/1, integers converted
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;  // shared by every Context of the process (context.cpp)
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties props{};
    VkPhysicalDeviceMemoryProperties memory{};
    uint32_t subgroup_size = 0;
    VkSubgroupFeatureFlags subgroup_ops = 0;  // supportedOperations
    float timestamp_period_ns = 1.f;
    bool validation = false;
    std::atomic<int> validation_messages{0};  // errors and warnings reported by the layer
    PFN_vkCmdPushDescriptorSetKHR push_descriptor_set = nullptr;
    // ContextOptions::pipeline_stats on a device with the extension: create_program fills
    // pipeline_statistics, keyed by program name and specialization ("simulate[64,4,3,0]");
    // a program of several executables gets each one's statistics in turn.
    bool capture_statistics = false;
    std::string statistics_unsupported;  // why not, when they were asked for and are missing
    std::map<std::string, std::vector<PipelineStatistic>> pipeline_statistics;

    Context(const ContextOptions& opt);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    std::string device_name() const { return props.deviceName; }
    std::string driver_version() const;
};

struct DeviceInfo {
    std::string name, type, api_version;
    uint32_t vendor_id, device_id;
};
// Every physical device the loader sees (for `strandlab info` and error messages).
std::vector<DeviceInfo> list_devices();

// Records commands into a one-shot command buffer, submits them and waits.
template <typename F>
void submit_and_wait(Context& ctx, F&& record);
VkCommandBuffer begin_commands(Context& ctx);
void end_submit_wait(Context& ctx, VkCommandBuffer cmd);

template <typename F>
void submit_and_wait(Context& ctx, F&& record) {
    VkCommandBuffer cmd = begin_commands(ctx);
    record(cmd);
    end_submit_wait(ctx, cmd);
}

}  // namespace strandlab::gpu
