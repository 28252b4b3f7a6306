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
    explicit SortPass(gpu::Context& ctx)
        : ctx_(ctx), scan_(gpu::create_program(ctx, "sort_scan")), scatter_(gpu::create_program(ctx, "sort_scatter")) {}
    ~SortPass() override {
        gpu::destroy_program(ctx_, scan_);
        gpu::destroy_program(ctx_, scatter_);
    }
    std::string name() const override { return "sort"; }
    std::vector<std::string> inputs() const override {
        return {"frame", "models", "cull_state", "cull_list", "segment_bucket", "sort_hist"};
    }
    std::vector<std::string> outputs() const override { return {"sort_cursor", "raster_list"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        uint32_t models = uint32_t(pc.setup.models.size());
        if (models == 0) return;
        gpu::dispatch(ctx_, pc.cmd, scan_, {&r.get("frame"), &r.get("sort_hist"), &r.get("sort_cursor")}, models);
        gpu::compute_barrier(pc.cmd);
        for (uint32_t m = 0; m < models; ++m) {
            gpu::dispatch_push(ctx_, pc.cmd, scatter_,
                               {&r.get("frame"), &r.get("models"), &r.get("cull_state"), &r.get("cull_list"),
                                &r.get("segment_bucket"), &r.get("sort_cursor"), &r.get("raster_list")},
                               shader::ModelPush{m}, 0);
            // The visible count's dispatch (64 lanes) is the rasterizer's too.
            vkCmdDispatchIndirect(pc.cmd, r.get("cull_state").buffer, cull_args_offset(m));
        }
    }

private:
    gpu::Context& ctx_;
    gpu::Program scan_, scatter_;
};
}  // namespace
PassPtr make_sort_pass(gpu::Context& ctx) { return std::make_unique<SortPass>(ctx); }
}  // namespace strandlab
