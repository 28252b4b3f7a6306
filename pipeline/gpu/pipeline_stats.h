// The driver's statistics of compiled pipelines (VK_KHR_pipeline_executable_properties):
// register counts and the like, which tell why a kernel runs below its speed of light
// (NVIDIA's register count bounds the warps an SM holds). Asked for with
// ContextOptions::pipeline_stats (`render --pipeline-stats`).
#pragma once
#include <string>
#include <vector>

#include "pipeline/gpu/context.h"

namespace strandlab::gpu {

// "" when the physical device can capture statistics, else why not.
std::string pipeline_statistics_unsupported(VkPhysicalDevice physical);

// The key of a program in Context::pipeline_statistics: "name[spec0,spec1,...]".
std::string statistics_key(const std::string& name, const std::vector<uint32_t>& spec);

// Reads every executable's statistics of `pipeline` (created with
// VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR) into ctx.pipeline_statistics[key].
void record_pipeline_statistics(Context& ctx, const std::string& key, VkPipeline pipeline);

}  // namespace strandlab::gpu
