// A failed Vulkan call stops the program with file and line, in every build type
// (release timings must not silence an error).
#pragma once
#include <vulkan/vulkan.h>

namespace strandlab::gpu {
[[noreturn]] void vk_fail(VkResult r, const char* expr, const char* file, int line);
const char* vk_result_name(VkResult r);
}  // namespace strandlab::gpu

#define VK_CHECK(expr)                                                               \
    do {                                                                             \
        VkResult vk_check_result_ = (expr);                                          \
        if (vk_check_result_ != VK_SUCCESS)                                          \
            ::strandlab::gpu::vk_fail(vk_check_result_, #expr, __FILE__, __LINE__); \
    } while (0)
