// Storage buffers in device-local memory; uploads and readbacks go through a staging
// buffer (host-visible memory would turn every atomic into a bus transaction on a GPU).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/gpu/context.h"

namespace strandlab::gpu {

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;   // only for staging buffers
    std::string name;
};

enum class Memory { DeviceLocal, Staging };

Buffer create_buffer(Context& ctx, VkDeviceSize size, const std::string& name, Memory mem = Memory::DeviceLocal);
void destroy_buffer(Context& ctx, Buffer& b);

void upload(Context& ctx, Buffer& dst, const void* data, size_t bytes, size_t offset = 0);
void download(Context& ctx, const Buffer& src, void* data, size_t bytes, size_t offset = 0);
void fill(Context& ctx, Buffer& dst, uint32_t value);

template <typename T>
void upload(Context& ctx, Buffer& dst, const std::vector<T>& v) { upload(ctx, dst, v.data(), v.size() * sizeof(T)); }
template <typename T>
std::vector<T> download(Context& ctx, const Buffer& src) {
    std::vector<T> v(src.size / sizeof(T));
    download(ctx, src, v.data(), v.size() * sizeof(T));
    return v;
}

// Global compute-to-compute (and transfer) memory barrier.
void compute_barrier(VkCommandBuffer cmd);

}  // namespace strandlab::gpu
