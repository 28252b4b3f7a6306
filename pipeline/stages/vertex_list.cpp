// vertex_list: the compacted list of listed vertices per model (shaders/stages/vertex_list).
#include "pipeline/stages/vertex_list.h"

#include <vector>

#include "pipeline/core/error.h"
#include "shared/push_constants.h"

namespace strandlab {

void create_vertex_list_buffers(Resources& res, const FrameSetup& setup) {
    uint64_t vertices = 0;
    for (auto& m : setup.models) vertices = std::max<uint64_t>(vertices, uint64_t(m.first_vertex) + m.vertex_count);
    res.create("vertex_list", std::max<uint64_t>(vertices, 1) * 4);
    res.create("vertex_list_args", std::max<size_t>(setup.models.size(), 1) * 16);
}

void add_vertex_list_inputs(std::vector<std::string>& inputs) {
    inputs.push_back("vertex_list");
    inputs.push_back("vertex_list_args");
}

void dispatch_listed_bytes(PassContext& pc, const gpu::Program& p, std::initializer_list<const gpu::Buffer*> buffers,
                           const void* push, size_t push_bytes, uint32_t model) {
    if (p.local_size[0] != shader::VERTEX_LIST_GROUP || p.local_size[1] != 1 || p.local_size[2] != 1)
        fail("program '{}' runs {}x{}x{} lanes per group; a vertex-list dispatch needs {}", p.name, p.local_size[0],
             p.local_size[1], p.local_size[2], shader::VERTEX_LIST_GROUP);
    if (model >= pc.setup.models.size() || pc.setup.models[model].vertex_count == 0) return;
    std::vector<const gpu::Buffer*> all(buffers);
    gpu::Buffer& args = pc.res.get("vertex_list_args");
    all.push_back(&pc.res.get("vertex_list"));
    all.push_back(&args);
    gpu::bind_program(pc.gpu, pc.cmd, p, all.data(), all.size(), push, push_bytes);
    vkCmdDispatchIndirect(pc.cmd, args.buffer, vertex_list_args_offset(model));
}

namespace {
class VertexListPass : public Pass {
public:
    VertexListPass(gpu::Context& ctx, uint32_t mode)
        : ctx_(ctx), mode_(checked(mode)), prog_(gpu::create_program(ctx, "vertex_list", {mode})) {}
    ~VertexListPass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "vertex_list"; }
    std::vector<std::string> inputs() const override {
        std::vector<std::string> in{"models", "vertex_flags"};
        if (mode_ == shader::VERTEX_LIST_VISIBLE) in.push_back("segment_visible");
        return in;
    }
    std::vector<std::string> outputs() const override { return {"vertex_list", "vertex_list_args"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        gpu::Buffer& args = r.get("vertex_list_args");
        vkCmdFillBuffer(pc.cmd, args.buffer, 0, VK_WHOLE_SIZE, 0u);
        gpu::compute_barrier(pc.cmd);
        // Without culling the visibility bits are not read: any buffer stands in.
        gpu::Buffer& bits = r.get(mode_ == shader::VERTEX_LIST_VISIBLE ? "segment_visible" : "vertex_flags");
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            gpu::dispatch_push(ctx_, pc.cmd, prog_,
                               {&r.get("models"), &r.get("vertex_flags"), &bits, &r.get("vertex_list"), &args},
                               shader::ModelPush{m},
                               gpu::groups_for(pc.setup.models[m].vertex_count, prog_.local_size[0]));
    }

private:
    static uint32_t checked(uint32_t mode) {
        if (mode > shader::VERTEX_LIST_VISIBLE) fail("vertex list mode {} is not 0, 1 or 2", mode);
        return mode;
    }
    gpu::Context& ctx_;
    uint32_t mode_;
    gpu::Program prog_;
};
}  // namespace

PassPtr make_vertex_list_pass(gpu::Context& ctx, uint32_t mode) { return std::make_unique<VertexListPass>(ctx, mode); }

}  // namespace strandlab
