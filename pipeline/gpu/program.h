// A compute program from the build's SPIR-V. Its descriptor layout is read from the
// SPIR-V (each binding of set 0 is a storage buffer or a combined image sampler), so it is
// never written twice; resources are bound with push descriptors, so a dispatch is one call.
// Each binding is named by the SPIR-V: a buffer block's name in snake case (GLSL
// `buffer LightVisibility {...}` binds the resource `light_visibility`), a sampler by its
// variable's name; whether it is read or written comes from NonWritable and NonReadable
// (GLSL `readonly`, `writeonly`). Passes bind by those names (pipeline/stages/pass.h).
#pragma once
#include <initializer_list>
#include <string>
#include <type_traits>
#include <vector>

#include "pipeline/gpu/buffer.h"

namespace strandlab::gpu {

constexpr uint32_t kPushConstantBytes = 128;  // the minimum every device supports

// How a program touches a binding, from the SPIR-V's NonWritable/NonReadable decorations.
enum class Access : uint8_t { Read = 1, Write = 2, ReadWrite = 3 };
inline bool reads(Access a) { return (uint8_t(a) & 1) != 0; }
inline bool writes(Access a) { return (uint8_t(a) & 2) != 0; }

struct Binding {
    std::string name;  // the resource it binds
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    Access access = Access::ReadWrite;
};

struct Program {
    std::string name;
    VkShaderModule module = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    std::vector<Binding> bindings;  // in binding order: name, storage buffer or combined image sampler, access
    // Bindings this specialization never touches (a spec constant compiles their use away):
    // set by the program's owner; a by-name dispatch binds a 16-byte stand-in there and the pass
    // does not declare them.
    std::vector<std::string> unused;
    uint32_t local_size[3] = {1, 1, 1};
    uint32_t push_bytes = 0;  // size of the push-constant block (0: none); a dispatch must push exactly this
};

// Folder holding the .spv files: $STRANDLAB_SHADERS, else <executable dir>/shaders, else the build's.
std::string shader_dir();

// Loads <shader_dir>/<name>.spv. `spec` sets specialization constants 0..n-1 (uint32);
// `unused` names bindings that this specialization never touches (checked against the SPIR-V).
Program create_program(Context& ctx, const std::string& name, const std::vector<uint32_t>& spec = {},
                       const std::vector<std::string>& unused = {});
// Index of the binding named `name`, or -1.
int find_binding(const Program& p, const std::string& name);
void destroy_program(Context& ctx, Program& p);

// Binds the program, its buffers (in binding order; an image where the program samples
// one) and push constants (for a dispatch the caller records, such as
// vkCmdDispatchIndirect). Fails unless push_bytes == p.push_bytes and each resource is of
// its binding's kind.
void bind_program(Context& ctx, VkCommandBuffer cmd, const Program& p, const Buffer* const* buffers, size_t count,
                  const void* push, size_t push_bytes);
// Bindings (in binding order) and push constants, then vkCmdDispatch(groups).
void dispatch_bytes(Context& ctx, VkCommandBuffer cmd, const Program& p, std::initializer_list<const Buffer*> buffers,
                    const void* push, size_t push_bytes, uint32_t gx, uint32_t gy = 1, uint32_t gz = 1);
inline void dispatch(Context& ctx, VkCommandBuffer cmd, const Program& p, std::initializer_list<const Buffer*> buffers,
                     uint32_t gx, uint32_t gy = 1, uint32_t gz = 1) {
    dispatch_bytes(ctx, cmd, p, buffers, nullptr, 0, gx, gy, gz);
}

template <typename P>
void dispatch_push(Context& ctx, VkCommandBuffer cmd, const Program& p, std::initializer_list<const Buffer*> buffers,
                   const P& push, uint32_t gx, uint32_t gy = 1, uint32_t gz = 1) {
    static_assert(sizeof(P) <= kPushConstantBytes && !std::is_pointer_v<P>);
    dispatch_bytes(ctx, cmd, p, buffers, &push, sizeof(P), gx, gy, gz);
}

inline uint32_t groups_for(uint64_t items, uint32_t group) { return uint32_t((items + group - 1) / group); }

// SPIR-V reflection (exposed for tests): binding numbers of set 0, their descriptor types,
// names and access, the local size and the push-constant block's size (its largest member
// offset plus that member's size; 0: none).
struct SpirvInfo {
    std::vector<uint32_t> bindings;
    std::vector<VkDescriptorType> types;  // parallel to bindings
    std::vector<std::string> names;       // parallel to bindings
    std::vector<Access> access;           // parallel to bindings
    uint32_t local_size[3] = {1, 1, 1};
    uint32_t push_bytes = 0;
};
SpirvInfo reflect_spirv(const std::vector<uint32_t>& words, const std::string& where);
// A block name in snake case: `LightVisibility` -> `light_visibility`, `HeadSdf` -> `head_sdf`.
std::string snake_case(const std::string& camel);

}  // namespace strandlab::gpu
