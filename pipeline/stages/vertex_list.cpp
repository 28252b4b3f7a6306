// vertex_list: the compacted list of listed vertices per model (shaders/stages/vertex_list).
#include "pipeline/stages/vertex_list.h"

#include <vector>

#include "pipeline/core/error.h"
#include "shared/push_constants.h"

namespace strandlab {

void create_vertex_list_buffers(Resources& res, const FrameSetup& setup) {
    res.create("vertex_list", drawn_vertices(setup, 4));
    res.mark_transient("vertex_list");  // rebuilt every frame, read by shade and the methods
    res.create("vertex_list_args", std::max<size_t>(setup.models.size(), 1) * 16);
}

void dispatch_listed_bytes(PassContext& pc, const gpu::Program& p, const void* push, size_t push_bytes, uint32_t model) {
    if (p.local_size[0] != shader::VERTEX_LIST_GROUP || p.local_size[1] != 1 || p.local_size[2] != 1)
        fail("program '{}' runs {}x{}x{} lanes per group; a vertex-list dispatch needs {}", p.name, p.local_size[0],
             p.local_size[1], p.local_size[2], shader::VERTEX_LIST_GROUP);
    if (model >= pc.setup.models.size() || pc.setup.models[model].vertex_count == 0) return;
    if (gpu::find_binding(p, "vertex_list") < 0 || gpu::find_binding(p, "vertex_list_args") < 0)
        fail("program '{}' does not bind vertex_list and vertex_list_args (shared/vertex_list.glsl)", p.name);
    bind_named_bytes(pc, p, push, push_bytes);
    vkCmdDispatchIndirect(pc.cmd, pc.res.get("vertex_list_args").buffer, vertex_list_args_offset(model));
}

namespace {
class VertexListPass : public Pass {
public:
    VertexListPass(gpu::Context& ctx, uint32_t mode)
        : Pass(ctx),
          // Without culling the visibility bits are not read.
          prog_(program("vertex_list", {checked(mode)},
                        mode == shader::VERTEX_LIST_VISIBLE ? std::vector<std::string>{}
                                                            : std::vector<std::string>{"segment_visible"})) {
        touches({}, {"vertex_list_args"});  // cleared here
    }
    std::string name() const override { return "vertex_list"; }
    void record(PassContext& pc) override {
        vkCmdFillBuffer(pc.cmd, pc.res.get("vertex_list_args").buffer, 0, VK_WHOLE_SIZE, 0u);
        gpu::compute_barrier(pc.cmd);
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            dispatch_named(pc, prog_, shader::ModelPush{m},
                           gpu::groups_for(pc.setup.models[m].vertex_count, prog_.local_size[0]));
    }

private:
    static uint32_t checked(uint32_t mode) {
        if (mode > shader::VERTEX_LIST_VISIBLE) fail("vertex list mode {} is not 0, 1 or 2", mode);
        return mode;
    }
    const gpu::Program& prog_;
};
}  // namespace

PassPtr make_vertex_list_pass(gpu::Context& ctx, uint32_t mode) { return std::make_unique<VertexListPass>(ctx, mode); }

}  // namespace strandlab
