#include "pipeline/stages/pass.h"

#include "pipeline/core/error.h"

namespace strandlab {

Resources::~Resources() {
    for (auto& [name, b] : buffers_) gpu::destroy_buffer(ctx_, b);
}

gpu::Buffer& Resources::put(const std::string& name, gpu::Buffer b) {
    auto it = buffers_.find(name);
    if (it != buffers_.end()) gpu::destroy_buffer(ctx_, it->second);
    return buffers_[name] = b;
}

gpu::Buffer& Resources::create(const std::string& name, VkDeviceSize bytes) {
    return put(name, gpu::create_buffer(ctx_, bytes, name));
}

gpu::Buffer& Resources::create_image3d(const std::string& name, VkExtent3D extent, VkFormat format,
                                       uint32_t texel_bytes) {
    return put(name, gpu::create_image3d(ctx_, extent, format, texel_bytes, name));
}

gpu::Buffer& Resources::get(const std::string& name) {
    auto it = buffers_.find(name);
    if (it == buffers_.end()) fail("internal: buffer '{}' was never created", name);
    return it->second;
}

std::map<std::string, VkDeviceSize> Resources::sizes() const {
    std::map<std::string, VkDeviceSize> out;
    for (auto& [name, b] : buffers_) out[name] = b.size;
    return out;
}

}  // namespace strandlab
