// raster: the software conservative rasterizer into the visibility atlas
// (shaders/stages/raster.comp.glsl; CPU twin in cpu_raster.cpp).
#include "pipeline/stages/raster.h"

#include "pipeline/core/error.h"
#include "pipeline/stages/stages.h"
#include "shared/push_constants.h"

namespace strandlab {

gpu::Program create_raster_program(gpu::Context& ctx, const RasterVariant& v, const std::vector<std::string>& also_unused) {
    if (v.stack > kStackSubgroup) fail("raster variant: stack must be 0, 1 (workgroup) or 2 (subgroup), not {}", v.stack);
    if (v.pipeline < 1 || v.pipeline > 2) fail("raster variant: pipeline must be 1 or 2 hits, not {}", v.pipeline);
    // The 64-lane workgroup's stacks are split evenly between its subgroups.
    if (v.stack == kStackSubgroup && (ctx.subgroup_size == 0 || 64 % ctx.subgroup_size != 0))
        fail("raster variant: per-subgroup stacks need a subgroup size dividing 64 (this device: {})", ctx.subgroup_size);
    if (v.capture > kDiagnosticSetup) fail("raster variant: capture must be 0..{}, not {}", kDiagnosticSetup, v.capture);
    if (v.capture >= kDiagnosticTests && !v.rule32) fail("raster variant: the diagnostics need the 32-bit rule");
    if (v.morton > kMortonSubgroup) fail("raster variant: morton must be 0, 1 (workgroup) or 2 (subgroup), not {}", v.morton);
    if (v.column_exit > 3) fail("raster variant: column_exit must be 0..3, not {}", v.column_exit);
    if (v.column_exit && (!v.rule32 || v.naive))
        fail("raster variant: column_exit needs the 32-bit rule in the flattened loop");
    // The exact column spans have a stack of their own: the subgroup's (span_stack_loop).
    if (v.column_exit && v.stack && !(v.column_exit == 3 && v.stack == kStackSubgroup))
        fail("raster variant: of the column exits only the exact column spans (3) take a stack, the subgroup's");
    std::vector<std::string> unused;
    if (!v.from_list) unused.insert(unused.end(), {"cull_state", "raster_list"});
    if (!v.capture) unused.push_back("raster_capture");
    unused.insert(unused.end(), also_unused.begin(), also_unused.end());
    return gpu::create_program(ctx, "raster", {v.from_list ? 1u : 0u, v.morton, v.naive ? 1u : 0u, v.capture,
                                               v.rule32 ? 1u : 0u, v.stack, v.pipeline,
                                               v.column_exit},
                               unused);
}

void record_raster(PassContext& pc, const gpu::Program& prog, const gpu::Buffer* list, const gpu::Buffer* capture) {
    std::vector<BindAs> as;
    if (list) as.push_back({"raster_list", list});
    if (capture) as.push_back({"raster_capture", capture});
    // A dispatch a model. One indirect dispatch over every model (the models' group counts
    // summed, each workgroup finding its model) ran no faster on an H200: crowd 0.129 against
    // 0.128 ms (results/perf/h200-2026-12-24b/), so it was taken out again.
    for (uint32_t m = 0; m < pc.setup.models.size(); ++m) {
        shader::RasterPush push{m, pc.setup.atlas_pixels};
        uint32_t groups = list ? 0 : gpu::groups_for(pc.setup.models[m].vertex_count, prog.local_size[0]);
        dispatch_named(pc, prog, push, groups, 1, 1, as);
        if (list) vkCmdDispatchIndirect(pc.cmd, pc.res.get("cull_state").buffer, cull_args_offset(m));
    }
}

namespace {
// The list is `raster_list` (sorted) or `cull_list` (the cull pass's order), bound to the
// shader's raster_list binding; the pass declares the one it reads.
class RasterPass : public Pass {
public:
    RasterPass(gpu::Context& ctx, bool from_list, std::string list)
        : Pass(ctx), from_list_(from_list), list_(std::move(list)),
          prog_(adopt(create_raster_program(ctx, shipped_raster_variant(from_list),
                                            from_list && list_ != "raster_list" ? std::vector<std::string>{"raster_list"}
                                                                                 : std::vector<std::string>{}))) {
        if (from_list_ && list_ != "raster_list") touches({list_}, {});
    }
    std::string name() const override { return "raster"; }
    void record(PassContext& pc) override { record_raster(pc, prog_, from_list_ ? &pc.res.get(list_) : nullptr); }

private:
    bool from_list_;
    std::string list_;
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_raster_pass(gpu::Context& ctx, bool from_list, const std::string& list) {
    return std::make_unique<RasterPass>(ctx, from_list, list);
}
}  // namespace strandlab
