#include "pipeline/gpu/pipeline_stats.h"

#include <cstring>

#include <fmt/format.h>

namespace strandlab::gpu {

std::string pipeline_statistics_unsupported(VkPhysicalDevice physical) {
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateDeviceExtensionProperties(physical, nullptr, &n, exts.data());
    bool found = false;
    for (const auto& e : exts) found = found || std::strcmp(e.extensionName, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME) == 0;
    if (!found) return "lacks " VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME;
    VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR f{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
    vkGetPhysicalDeviceFeatures2(physical, &f2);
    if (!f.pipelineExecutableInfo) return "has " VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME " without pipelineExecutableInfo";
    return {};
}

std::string statistics_key(const std::string& name, const std::vector<uint32_t>& spec) {
    return fmt::format("{}[{}]", name, fmt::join(spec, ","));
}

void record_pipeline_statistics(Context& ctx, const std::string& key, VkPipeline pipeline) {
    auto props_fn = (PFN_vkGetPipelineExecutablePropertiesKHR)vkGetDeviceProcAddr(ctx.device, "vkGetPipelineExecutablePropertiesKHR");
    auto stats_fn = (PFN_vkGetPipelineExecutableStatisticsKHR)vkGetDeviceProcAddr(ctx.device, "vkGetPipelineExecutableStatisticsKHR");
    if (!props_fn || !stats_fn) return;  // the extension was enabled, so not expected
    VkPipelineInfoKHR pi{VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR};
    pi.pipeline = pipeline;
    uint32_t executables = 0;
    if (props_fn(ctx.device, &pi, &executables, nullptr) != VK_SUCCESS) return;
    std::vector<PipelineStatistic> out;
    for (uint32_t e = 0; e < executables; ++e) {
        VkPipelineExecutableInfoKHR ei{VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR};
        ei.pipeline = pipeline;
        ei.executableIndex = e;
        uint32_t n = 0;
        if (stats_fn(ctx.device, &ei, &n, nullptr) != VK_SUCCESS) continue;
        std::vector<VkPipelineExecutableStatisticKHR> stats(n, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR});
        if (stats_fn(ctx.device, &ei, &n, stats.data()) != VK_SUCCESS) continue;
        for (const auto& s : stats) {
            double v = 0;
            switch (s.format) {
                case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR: v = s.value.b32 ? 1 : 0; break;
                case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR: v = double(s.value.i64); break;
                case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR: v = double(s.value.u64); break;
                case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_FLOAT64_KHR: v = s.value.f64; break;
                default: continue;
            }
            out.push_back({executables > 1 ? fmt::format("{}: {}", e, s.name) : std::string(s.name), v});
        }
    }
    ctx.pipeline_statistics[key] = std::move(out);
}

}  // namespace strandlab::gpu
