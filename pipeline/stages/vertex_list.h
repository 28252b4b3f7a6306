// The vertex list (issue 9 item 2, "shade only what is visible"): per model, the compacted
// model-local indices of the vertices that the composed image reads, built after culling,
// LOD and atlas allocation (shaders/stages/vertex_list.comp.glsl). Shade and every method's
// per-vertex pass dispatch indirectly over it, so culled hair, the LOD stride's skipped
// vertices and models without atlas space cost nothing there. Buffers: vertex_list (one uint
// per vertex, each model's part from its first vertex), vertex_list_args (one uvec4 per
// model: the indirect dispatch and the count; shared/vertex_list.glsl).
#pragma once
#include <initializer_list>

#include "pipeline/stages/pass.h"
#include "shared/gpu_types.h"

namespace strandlab {

// What the list holds: shader::VERTEX_LIST_ALL, _DRAWN or _VISIBLE (from the cull pass).
PassPtr make_vertex_list_pass(gpu::Context& ctx, uint32_t mode);

// Creates vertex_list and vertex_list_args for the frame's models.
void create_vertex_list_buffers(Resources& res, const FrameSetup& setup);

// Binds the program by name (its bindings include vertex_list and vertex_list_args:
// shaders/shared/vertex_list.glsl), pushes `push` and dispatches indirectly over model m's
// listed vertices. The program must run VERTEX_LIST_GROUP lanes per group (checked).
void dispatch_listed_bytes(PassContext& pc, const gpu::Program& p, const void* push, size_t push_bytes, uint32_t model);
template <typename P>
void dispatch_listed(PassContext& pc, const gpu::Program& p, const P& push, uint32_t model) {
    static_assert(sizeof(P) <= gpu::kPushConstantBytes && !std::is_pointer_v<P>);
    dispatch_listed_bytes(pc, p, &push, sizeof(P), model);
}

// Offset of model m's VkDispatchIndirectCommand in vertex_list_args.
inline VkDeviceSize vertex_list_args_offset(uint32_t m) { return VkDeviceSize(m) * 16; }

}  // namespace strandlab
