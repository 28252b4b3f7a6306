// A pass of the frame: it declares the named buffers it reads and writes (the graph
// derives barriers from them and the render report lists what ran) and records its
// dispatches. Passes own their compute programs.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/gpu/buffer.h"
#include "pipeline/core/math.h"
#include "pipeline/gpu/program.h"

namespace strandlab {

struct ModelInfo {
    uint32_t first_vertex = 0, vertex_count = 0, segment_count = 0;
};

// What the passes of one frame need to know on the CPU (sizes, counts); the per-frame
// constants themselves live in the `frame` and `models` buffers.
struct FrameSetup {
    glm::uvec2 resolution{0};
    uint32_t atlas_pixels = 0;
    uint32_t triangle_count = 0;
    uint32_t light_count = 0;
    uint32_t visibility_stride = 0;  // uints per vertex in `light_visibility`
    std::vector<ModelInfo> models;
};

// Named GPU buffers (and sampled images) of a renderer.
class Resources {
public:
    explicit Resources(gpu::Context& ctx) : ctx_(ctx) {}
    ~Resources();
    gpu::Buffer& create(const std::string& name, VkDeviceSize bytes);
    // A sampled 3D image under `name` (gpu::create_image3d), replacing any resource of that name.
    gpu::Buffer& create_image3d(const std::string& name, VkExtent3D extent, VkFormat format, uint32_t texel_bytes);
    gpu::Buffer& get(const std::string& name);
    bool has(const std::string& name) const { return buffers_.count(name) != 0; }
    std::map<std::string, VkDeviceSize> sizes() const;

private:
    gpu::Buffer& put(const std::string& name, gpu::Buffer b);  // replaces (and destroys) one of that name
    gpu::Context& ctx_;
    std::map<std::string, gpu::Buffer> buffers_;
};

struct PassContext {
    gpu::Context& gpu;
    VkCommandBuffer cmd;
    Resources& res;
    const FrameSetup& setup;
};

class Pass {
public:
    virtual ~Pass() = default;
    virtual std::string name() const = 0;
    virtual std::vector<std::string> inputs() const = 0;
    virtual std::vector<std::string> outputs() const = 0;
    virtual void record(PassContext& pc) = 0;
};

using PassPtr = std::unique_ptr<Pass>;

}  // namespace strandlab
