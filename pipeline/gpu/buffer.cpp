#include "pipeline/gpu/buffer.h"

#include <cstring>

#include "pipeline/core/error.h"

namespace strandlab::gpu {

static uint32_t find_memory(const Context& ctx, uint32_t type_bits, VkMemoryPropertyFlags want) {
    for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) && (ctx.memory.memoryTypes[i].propertyFlags & want) == want) return i;
    return UINT32_MAX;
}

Buffer create_buffer(Context& ctx, VkDeviceSize size, const std::string& name, Memory mem) {
    Buffer b;
    b.name = name;
    b.size = size < 16 ? 16 : size;
    if (b.size > ctx.props.limits.maxStorageBufferRange && mem == Memory::DeviceLocal)
        fail("buffer '{}' needs {} bytes, more than this device's maxStorageBufferRange ({})", name, b.size,
             ctx.props.limits.maxStorageBufferRange);
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = b.size;
    bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VK_CHECK(vkCreateBuffer(ctx.device, &bi, nullptr, &b.buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
    VkMemoryPropertyFlags want = mem == Memory::DeviceLocal
                                     ? VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT
                                     : VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    uint32_t type = find_memory(ctx, req.memoryTypeBits, want);
    if (type == UINT32_MAX) fail("no suitable memory type for buffer '{}'", name);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = type;
    VK_CHECK(vkAllocateMemory(ctx.device, &ai, nullptr, &b.memory));
    VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0));
    if (mem == Memory::Staging) VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    return b;
}

void destroy_buffer(Context& ctx, Buffer& b) {
    if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(ctx.device, b.memory, nullptr);
    b = Buffer{};
}

void upload(Context& ctx, Buffer& dst, const void* data, size_t bytes, size_t offset) {
    if (bytes == 0) return;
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
    if (offset + bytes > src.size) fail("download of {} bytes overflows buffer '{}'", bytes, src.name);
    Buffer staging = create_buffer(ctx, bytes, src.name + ".staging", Memory::Staging);
    submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        VkBufferCopy c{offset, 0, bytes};
        vkCmdCopyBuffer(cmd, src.buffer, staging.buffer, 1, &c);
    });
    std::memcpy(data, staging.mapped, bytes);
    destroy_buffer(ctx, staging);
}

void fill(Context& ctx, Buffer& dst, uint32_t value) {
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
