// Storage buffers in device-local memory; uploads and readbacks go through a staging
// buffer (host-visible memory would turn every atomic into a bus transaction on a GPU).
// A named resource may instead be a sampled 3D image (the density volume's hardware
// trilinear filtering): it travels through the same registry and graph under its name.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/gpu/context.h"

namespace strandlab::gpu {

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;  // null for a buffer in another's memory (create_buffer_in)
    VkDeviceSize size = 0;
    void* mapped = nullptr;   // only for staging buffers
    std::string name;
    // A 3D image instead of a buffer (create_image3d; `buffer` is null): a program binds it
    // as a combined image sampler (sampled) or a storage image (imageStore). It rests in
    // GENERAL; copy_buffer_to_image moves it to TRANSFER_DST_OPTIMAL and back around its copies.
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;  // every mip level: what a sampler reads
    VkSampler sampler = VK_NULL_HANDLE;
    // With mip levels: level 0 alone, what a storage image binds (imageStore writes one level).
    VkImageView level0_view = VK_NULL_HANDLE;
    VkExtent3D extent{0, 0, 0};
    uint32_t mip_levels = 1;
};

enum class Memory { DeviceLocal, Staging };

Buffer create_buffer(Context& ctx, VkDeviceSize size, const std::string& name, Memory mem = Memory::DeviceLocal);
// Device-local memory of `bytes` that any storage buffer create_buffer makes can be bound to
// (transient aliasing: several buffers at offsets of it, Resources::apply_alias_plan), and the
// alignment such a buffer's offset needs. The caller frees the memory (vkFreeMemory).
VkDeviceMemory allocate_buffer_heap(Context& ctx, VkDeviceSize bytes, const std::string& name);
VkDeviceSize buffer_alignment(Context& ctx);
// A storage buffer of `size` bound at `offset` of `heap` (memory it does not own: destroy_buffer
// leaves the heap alone).
Buffer create_buffer_in(Context& ctx, VkDeviceSize size, const std::string& name, VkDeviceMemory heap,
                        VkDeviceSize offset);
void destroy_buffer(Context& ctx, Buffer& b);  // also destroys an image

// Why this device cannot make create_image3d's image of `extent`, `format` and `mip_levels` (a
// side beyond maxImageDimension3D, no linear filtering of the format, or with mip levels no
// linear blits of it); empty when it can.
std::string image3d_unsupported(const Context& ctx, VkExtent3D extent, VkFormat format, uint32_t mip_levels = 1);
// A device-local 3D image of `format` (one or two channels; sampled, transfer source and destination),
// cleared to 0, with a sampler that filters linearly (between mip levels too) and reads
// transparent black outside it. Throws, naming the image, where image3d_unsupported gives a
// reason. With mip_levels > 1 every side must be a multiple of 2^(mip_levels - 1), so that each
// level halves the one above exactly (generate_mips averages 2x2x2 texels).
Buffer create_image3d(Context& ctx, VkExtent3D extent, VkFormat format, uint32_t texel_bytes, const std::string& name,
                      uint32_t mip_levels = 1);
// Records level l = 1.. of `image` as the mean of level l - 1's 2x2x2 texels (linear blits in
// GENERAL), after earlier writes of level 0 and before later reads.
void generate_mips(VkCommandBuffer cmd, const Buffer& image);
// Copies tightly packed texels from `src` into boxes of `dst` (each region's bufferOffset,
// imageOffset and imageExtent), between the layout transitions that order them after
// earlier compute reads and before later ones (texels outside the boxes are kept).
void copy_buffer_to_image(VkCommandBuffer cmd, const Buffer& src, const Buffer& dst,
                          const std::vector<VkBufferImageCopy>& regions);

void upload(Context& ctx, Buffer& dst, const void* data, size_t bytes, size_t offset = 0);
void download(Context& ctx, const Buffer& src, void* data, size_t bytes, size_t offset = 0);
void fill(Context& ctx, Buffer& dst, uint32_t value);
// The texels of one mip level of a 3D image (x fastest, `texel_bytes` each), for tests and tools.
std::vector<uint8_t> download_image_level(Context& ctx, const Buffer& image, uint32_t level, uint32_t texel_bytes);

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
