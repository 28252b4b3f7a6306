#include "pipeline/gpu/buffer.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "pipeline/core/error.h"

namespace strandlab::gpu {

static uint32_t find_memory(const Context& ctx, uint32_t type_bits, VkMemoryPropertyFlags want) {
    for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) && (ctx.memory.memoryTypes[i].propertyFlags & want) == want) return i;
    return UINT32_MAX;
}

static VkDeviceMemory allocate(Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags want,
                               const std::string& name) {
    uint32_t type = find_memory(ctx, req.memoryTypeBits, want);
    if (type == UINT32_MAX) fail("no suitable memory type for '{}'", name);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = type;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VK_CHECK(vkAllocateMemory(ctx.device, &ai, nullptr, &memory));
    return memory;
}

namespace {
// Every buffer has the same usage, so one heap's memory type suits them all (transients).
VkBuffer make_storage_buffer(Context& ctx, VkDeviceSize size) {
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = size;
    bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
               VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    VK_CHECK(vkCreateBuffer(ctx.device, &bi, nullptr, &buffer));
    return buffer;
}

// The requirements of a storage buffer of `size` as create_buffer makes it.
VkMemoryRequirements storage_requirements(Context& ctx, VkDeviceSize size) {
    VkBuffer probe = make_storage_buffer(ctx, size);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, probe, &req);
    vkDestroyBuffer(ctx.device, probe, nullptr);
    return req;
}
}  // namespace

Buffer create_buffer(Context& ctx, VkDeviceSize size, const std::string& name, Memory mem) {
    Buffer b;
    b.name = name;
    b.size = size < 16 ? 16 : size;
    if (b.size > ctx.props.limits.maxStorageBufferRange && mem == Memory::DeviceLocal)
        fail("buffer '{}' needs {} bytes, more than this device's maxStorageBufferRange ({})", name, b.size,
             ctx.props.limits.maxStorageBufferRange);
    b.buffer = make_storage_buffer(ctx, b.size);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
    b.memory = allocate(ctx, req,
                        mem == Memory::DeviceLocal
                            ? VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT
                            : VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                        name);
    VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0));
    if (mem == Memory::Staging) VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    return b;
}


VkDeviceMemory allocate_buffer_heap(Context& ctx, VkDeviceSize bytes, const std::string& name) {
    VkMemoryRequirements req = storage_requirements(ctx, 16);
    req.size = std::max<VkDeviceSize>(bytes, 16);
    return allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, name);
}

VkDeviceSize buffer_alignment(Context& ctx) {
    return std::max<VkDeviceSize>({storage_requirements(ctx, 16).alignment,
                                   ctx.props.limits.minStorageBufferOffsetAlignment, 256});
}

Buffer create_buffer_in(Context& ctx, VkDeviceSize size, const std::string& name, VkDeviceMemory heap,
                        VkDeviceSize offset) {
    Buffer b;
    b.name = name;
    b.size = size < 16 ? 16 : size;
    if (b.size > ctx.props.limits.maxStorageBufferRange)
        fail("buffer '{}' needs {} bytes, more than this device's maxStorageBufferRange ({})", name, b.size,
             ctx.props.limits.maxStorageBufferRange);
    b.buffer = make_storage_buffer(ctx, b.size);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
    if (offset % req.alignment != 0)
        fail("internal: buffer '{}' at offset {} of its heap, which needs alignment {}", name, offset, req.alignment);
    VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, heap, offset));
    return b;
}

void destroy_buffer(Context& ctx, Buffer& b) {
    if (b.sampler) vkDestroySampler(ctx.device, b.sampler, nullptr);
    if (b.view) vkDestroyImageView(ctx.device, b.view, nullptr);
    if (b.level0_view) vkDestroyImageView(ctx.device, b.level0_view, nullptr);
    if (b.image) vkDestroyImage(ctx.device, b.image, nullptr);
    if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(ctx.device, b.memory, nullptr);
    b = Buffer{};
}

namespace {
// Mip levels [first_level, first_level + levels) of `image` from one layout to another.
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkPipelineStageFlags src_stage,
                   VkAccessFlags src_access, VkPipelineStageFlags dst_stage, VkAccessFlags dst_access,
                   uint32_t first_level = 0, uint32_t levels = VK_REMAINING_MIP_LEVELS) {
    VkImageMemoryBarrier ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    ib.srcAccessMask = src_access;
    ib.dstAccessMask = dst_access;
    ib.oldLayout = from;
    ib.newLayout = to;
    ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    ib.image = image;
    ib.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, first_level, levels, 0, 1};
    vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &ib);
}
}  // namespace

std::string image3d_unsupported(const Context& ctx, VkExtent3D extent, VkFormat format, uint32_t mip_levels) {
    const uint32_t limit = ctx.props.limits.maxImageDimension3D;
    if (extent.width == 0 || extent.height == 0 || extent.depth == 0 || extent.width > limit ||
        extent.height > limit || extent.depth > limit)
        return fmt::format("{}x{}x{} texels: each side must be 1..{} (this device's maxImageDimension3D)", extent.width,
                           extent.height, extent.depth, limit);
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx.physical, format, &fp);
    const VkFormatFeatureFlags want = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
                                      VK_FORMAT_FEATURE_TRANSFER_DST_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT |
                                      VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT;
    if ((fp.optimalTilingFeatures & want) != want)
        return fmt::format("this device cannot sample format {} with linear filtering and store to it", int(format));
    const VkFormatFeatureFlags blit = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT;
    if (mip_levels > 1 && (fp.optimalTilingFeatures & blit) != blit)
        return fmt::format("this device cannot blit format {} (to make its mip levels)", int(format));
    return {};
}

Buffer create_image3d(Context& ctx, VkExtent3D extent, VkFormat format, uint32_t texel_bytes, const std::string& name,
                      uint32_t mip_levels) {
    const std::string why = image3d_unsupported(ctx, extent, format, mip_levels);
    if (!why.empty()) fail("image '{}': {}", name, why);
    const uint32_t align = 1u << (std::max(mip_levels, 1u) - 1);
    if (mip_levels == 0 || mip_levels > 16 || extent.width % align || extent.height % align || extent.depth % align)
        fail("internal: image '{}' of {}x{}x{} texels cannot halve exactly into {} mip levels", name, extent.width,
             extent.height, extent.depth, mip_levels);
    Buffer b;
    b.name = name;
    b.extent = extent;
    b.mip_levels = mip_levels;
    b.size = 0;
    for (uint32_t l = 0; l < mip_levels; ++l)
        b.size += VkDeviceSize(extent.width >> l) * (extent.height >> l) * (extent.depth >> l) * texel_bytes;
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_3D;
    ii.format = format;
    ii.extent = extent;
    ii.mipLevels = mip_levels;
    ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
               VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VK_CHECK(vkCreateImage(ctx.device, &ii, nullptr, &b.image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device, b.image, &req);
    b.memory = allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, name);
    VK_CHECK(vkBindImageMemory(ctx.device, b.image, b.memory, 0));
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = b.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_3D;
    vi.format = format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, mip_levels, 0, 1};
    VK_CHECK(vkCreateImageView(ctx.device, &vi, nullptr, &b.view));
    if (mip_levels > 1) {
        vi.subresourceRange.levelCount = 1;
        VK_CHECK(vkCreateImageView(ctx.device, &vi, nullptr, &b.level0_view));
        vi.subresourceRange.levelCount = mip_levels;
    }
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.magFilter = si.minFilter = VK_FILTER_LINEAR;
    si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    si.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    si.maxLod = float(mip_levels - 1);
    VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &b.sampler));
    // Cleared once (texels nothing writes, the padding between grids, read 0), then at rest in
    // GENERAL, where programs both sample it and store to it (the graph's memory barriers
    // order those accesses like a buffer's).
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        image_barrier(cmd, b.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
        VkClearColorValue zero{};
        vkCmdClearColorImage(cmd, b.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &vi.subresourceRange);
        image_barrier(cmd, b.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                      VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                      VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    });
    return b;
}

namespace {
constexpr VkPipelineStageFlags kAnyStage = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
constexpr VkAccessFlags kAnyAccess =
    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;

// One mip level's move between GENERAL (where programs read and write it) and a transfer's layout.
void level_barrier(VkCommandBuffer cmd, const Buffer& image, uint32_t level, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags src_stage, VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                   VkAccessFlags dst_access) {
    image_barrier(cmd, image.image, from, to, src_stage, src_access, dst_stage, dst_access, level, 1);
}
}  // namespace

void generate_mips(VkCommandBuffer cmd, const Buffer& image) {
    if (!image.image) fail("internal: mip levels of '{}', which is not an image", image.name);
    auto corner = [&](uint32_t level) {
        return VkOffset3D{int32_t(image.extent.width >> level), int32_t(image.extent.height >> level),
                          int32_t(image.extent.depth >> level)};
    };
    for (uint32_t l = 1; l < image.mip_levels; ++l) {
        // Level l - 1 once written (level 0 by a shader in GENERAL, the others by the last
        // blit), level l once last read.
        level_barrier(cmd, image, l - 1, l == 1 ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kAnyStage,
                      VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      VK_ACCESS_TRANSFER_READ_BIT);
        level_barrier(cmd, image, l, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kAnyStage, kAnyAccess,
                      VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
        // Sides halve exactly (create_image3d), so each texel of level l samples the shared corner
        // of 8 texels of level l - 1: the linear filter's weights are all 1/8, their mean.
        VkImageBlit blit{};
        blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l - 1, 0, 1};
        blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 1};
        blit.srcOffsets[1] = corner(l - 1);
        blit.dstOffsets[1] = corner(l);
        vkCmdBlitImage(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image.image,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
        level_barrier(cmd, image, l - 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      0, kAnyStage, kAnyAccess);
    }
    // The last level back to GENERAL, after its blit and before every later access.
    if (image.mip_levels > 1)
        level_barrier(cmd, image, image.mip_levels - 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                      VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, kAnyStage, kAnyAccess);
}

void copy_buffer_to_image(VkCommandBuffer cmd, const Buffer& src, const Buffer& dst,
                          const std::vector<VkBufferImageCopy>& regions) {
    if (!src.buffer || !dst.image) fail("internal: copy from '{}' to '{}' needs a buffer and an image", src.name, dst.name);
    // After the previous frame's sampling (write after read), before this frame's.
    image_barrier(cmd, dst.image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_ACCESS_TRANSFER_WRITE_BIT);
    if (!regions.empty())
        vkCmdCopyBufferToImage(cmd, src.buffer, dst.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, uint32_t(regions.size()),
                               regions.data());
    image_barrier(cmd, dst.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void upload(Context& ctx, Buffer& dst, const void* data, size_t bytes, size_t offset) {
    if (bytes == 0) return;
    if (!dst.buffer) fail("internal: upload into '{}', which is not a buffer", dst.name);
    if (offset + bytes > dst.size) fail("upload of {} bytes overflows buffer '{}' ({} bytes)", bytes, dst.name, dst.size);
    Buffer staging = create_buffer(ctx, bytes, dst.name + ".staging", Memory::Staging);
    std::memcpy(staging.mapped, data, bytes);
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        VkBufferCopy c{0, offset, bytes};
        vkCmdCopyBuffer(cmd, staging.buffer, dst.buffer, 1, &c);
    });
    destroy_buffer(ctx, staging);
}

void download(Context& ctx, const Buffer& src, void* data, size_t bytes, size_t offset) {
    if (bytes == 0) return;
    if (!src.buffer) fail("internal: download from '{}', which is not a buffer", src.name);
    if (offset + bytes > src.size) fail("download of {} bytes overflows buffer '{}'", bytes, src.name);
    Buffer staging = create_buffer(ctx, bytes, src.name + ".staging", Memory::Staging);
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        VkBufferCopy c{offset, 0, bytes};
        vkCmdCopyBuffer(cmd, src.buffer, staging.buffer, 1, &c);
    });
    std::memcpy(data, staging.mapped, bytes);
    destroy_buffer(ctx, staging);
}

std::vector<uint8_t> download_image_level(Context& ctx, const Buffer& image, uint32_t level, uint32_t texel_bytes) {
    if (!image.image || level >= image.mip_levels)
        fail("internal: level {} of '{}', which is not an image of that many levels", level, image.name);
    const VkExtent3D e{std::max(image.extent.width >> level, 1u), std::max(image.extent.height >> level, 1u),
                       std::max(image.extent.depth >> level, 1u)};
    const size_t bytes = size_t(e.width) * e.height * e.depth * texel_bytes;
    Buffer staging = create_buffer(ctx, bytes, image.name + ".staging", Memory::Staging);
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        level_barrier(cmd, image, level, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kAnyStage,
                      VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy c{};
        c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
        c.imageExtent = e;
        vkCmdCopyImageToBuffer(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.buffer, 1, &c);
        level_barrier(cmd, image, level, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                      VK_PIPELINE_STAGE_TRANSFER_BIT, 0, kAnyStage, kAnyAccess);
    });
    std::vector<uint8_t> out(bytes);
    std::memcpy(out.data(), staging.mapped, bytes);
    destroy_buffer(ctx, staging);
    return out;
}

void fill(Context& ctx, Buffer& dst, uint32_t value) {
    if (!dst.buffer) fail("internal: fill of '{}', which is not a buffer", dst.name);
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, dst.buffer, 0, VK_WHOLE_SIZE, value); });
}

void compute_barrier(VkCommandBuffer cmd) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    // Indirect dispatch arguments written by a shader (the cull pass) are read by the
    // draw-indirect stage, not by a shader: it needs its own stage and access bits.
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                       VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                             VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                         0, 1, &mb, 0, nullptr, 0, nullptr);
}

}  // namespace strandlab::gpu
