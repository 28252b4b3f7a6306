// sort: counting sort of each model's visible segments into screen buckets (the talk: "we
// divide the screen into buckets ... close to the size of a visibility atlas tile", never
// downscaled). Shading keeps the original order: it runs over vertices.
// (shaders/stages/sort_scan.comp.glsl, sort_scatter.comp.glsl)
#include "pipeline/stages/cull.h"
#include "pipeline/stages/raster.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class SortPass : public Pass {
public:
    explicit SortPass(gpu::Context& ctx) : Pass(ctx), scan_(program("sort_scan")), scatter_(program("sort_scatter")) {}
    std::string name() const override { return "sort"; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        uint32_t models = uint32_t(pc.setup.models.size());
        if (models == 0) return;
        dispatch_named(pc, scan_, NoPush{}, models);
        gpu::compute_barrier(pc.cmd);
        for (uint32_t m = 0; m < models; ++m) {
            bind_named(pc, scatter_, shader::ModelPush{m});
            // The visible count's dispatch (64 lanes) is the rasterizer's too.
            vkCmdDispatchIndirect(pc.cmd, r.get("cull_state").buffer, cull_args_offset(m));
        }
    }

private:
    const gpu::Program &scan_, &scatter_;
};
}  // namespace
PassPtr make_sort_pass(gpu::Context& ctx) { return std::make_unique<SortPass>(ctx); }
}  // namespace strandlab
