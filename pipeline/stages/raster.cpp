// raster: the software conservative rasterizer into the visibility atlas
// (shaders/stages/raster.comp.glsl; CPU twin in cpu_raster.cpp).
#include "pipeline/stages/raster.h"

#include "pipeline/core/error.h"
#include "pipeline/stages/stages.h"
#include "shared/push_constants.h"

namespace strandlab {

gpu::Program create_raster_program(gpu::Context& ctx, const RasterVariant& v) {
    if (v.stack > kStackSubgroup) fail("raster variant: stack must be 0, 1 (workgroup) or 2 (subgroup), not {}", v.stack);
    // The 64-lane workgroup's stacks are split evenly between its subgroups.
    if (v.stack == kStackSubgroup && (ctx.subgroup_size == 0 || 64 % ctx.subgroup_size != 0))
        fail("raster variant: per-subgroup stacks need a subgroup size dividing 64 (this device: {})", ctx.subgroup_size);
    return gpu::create_program(ctx, "raster", {v.from_list ? 1u : 0u, v.morton ? 1u : 0u, v.naive ? 1u : 0u, v.capture,
                                               v.rule32 ? 1u : 0u, v.stack});
}

void record_raster(PassContext& pc, const gpu::Program& prog, gpu::Buffer* list_buffer, gpu::Buffer& capture) {
    auto& r = pc.res;
    bool from_list = list_buffer != nullptr;
    // Without culling the list and cull state are not read: the capture buffer stands in.
    gpu::Buffer& state = from_list ? r.get("cull_state") : capture;
    gpu::Buffer& list = from_list ? *list_buffer : capture;
    for (uint32_t m = 0; m < pc.setup.models.size(); ++m) {
        shader::RasterPush push{m, pc.setup.atlas_pixels};
        uint32_t groups = from_list ? 0 : gpu::groups_for(pc.setup.models[m].vertex_count, prog.local_size[0]);
        gpu::dispatch_push(pc.gpu, pc.cmd, prog,
                           {&r.get("frame"), &r.get("models"), &r.get("clip_vertices"), &r.get("vertex_flags"),
                            &r.get("mesh_depth"), &r.get("atlas"), &state, &list, &capture},
                           push, groups);
        if (from_list) vkCmdDispatchIndirect(pc.cmd, state.buffer, cull_args_offset(m));
    }
}

namespace {
class RasterPass : public Pass {
public:
    RasterPass(gpu::Context& ctx, bool from_list)
        : ctx_(ctx), from_list_(from_list), prog_(create_raster_program(ctx, shipped_raster_variant(from_list))),
          unused_(gpu::create_buffer(ctx, 16, "raster_unused")) {}
    ~RasterPass() override {
        gpu::destroy_program(ctx_, prog_);
        gpu::destroy_buffer(ctx_, unused_);
    }
    std::string name() const override { return "raster"; }
    std::vector<std::string> inputs() const override {
        std::vector<std::string> in{"frame", "models", "clip_vertices", "vertex_flags", "mesh_depth"};
        if (from_list_) in.insert(in.end(), {"cull_state", "raster_list"});
        return in;
    }
    std::vector<std::string> outputs() const override { return {"atlas"}; }
    void record(PassContext& pc) override {
        record_raster(pc, prog_, from_list_ ? &pc.res.get("raster_list") : nullptr, unused_);
    }

private:
    gpu::Context& ctx_;
    bool from_list_;
    gpu::Program prog_;
    gpu::Buffer unused_;
};
}  // namespace
PassPtr make_raster_pass(gpu::Context& ctx, bool from_list) { return std::make_unique<RasterPass>(ctx, from_list); }
}  // namespace strandlab
