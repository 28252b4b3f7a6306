// cull: per-segment frustum, occlusion and hat culling, the compacted visible list and the
// models' real screen bounds (shaders/stages/cull_setup, cull, cull_finalize, depth_downsample).
#include "pipeline/stages/cull.h"

#include "pipeline/stages/raster.h"
#include "shared/gpu_types.h"
#include "shared/push_constants.h"

namespace strandlab {

glm::uvec2 sort_buckets(glm::uvec2 res) {
    uint32_t bx = (res.x + shader::SORT_BUCKET - 1) / shader::SORT_BUCKET;
    uint32_t by = (res.y + shader::SORT_BUCKET - 1) / shader::SORT_BUCKET;
    return {bx, bx * by};
}

void create_cull_buffers(Resources& res, const FrameSetup& setup) {
    uint64_t vertices = 0;
    for (auto& m : setup.models) vertices = std::max<uint64_t>(vertices, m.first_vertex + m.vertex_count);
    size_t models = std::max<size_t>(setup.models.size(), 1);
    uint32_t b = shader::OCCLUSION_BLOCK;
    size_t blocks = size_t((setup.resolution.x + b - 1) / b) * ((setup.resolution.y + b - 1) / b);
    res.create("cull_state", shader::CULL_HEADER_UINTS * 4 + models * sizeof(shader::CullModelGpu));
    // One word per 32 segments, each model starting on a word (cull.comp.glsl).
    res.create("segment_visible", (vertices / 32 + models + 2) * 4);
    res.create("cull_list", drawn_vertices(setup, 4));  // drawn-vertex slots (ModelGpu.render)
    res.mark_transient("cull_list");
    if (setup.sort_segments) {
        res.create("segment_bucket", drawn_vertices(setup, 4));
        res.create("raster_list", drawn_vertices(setup, 4));
        res.create("sort_hist", models * sort_buckets(setup.resolution).y * 4);
        res.create("sort_cursor", models * sort_buckets(setup.resolution).y * 4);
        // Made each frame by cull and sort, last read by the rasterizer: their memory is free
        // for the passes after it (pipeline/stages/transient_alias.h).
        for (const char* t : {"segment_bucket", "raster_list"}) res.mark_transient(t);
    }
    res.create("occ_depth", std::max<size_t>(blocks, 1) * 4);
}

namespace {

class DepthDownsamplePass : public Pass {
public:
    explicit DepthDownsamplePass(gpu::Context& ctx) : Pass(ctx), prog_(program("depth_downsample")) {}
    std::string name() const override { return "depth_downsample"; }
    void record(PassContext& pc) override {
        uint32_t b = shader::OCCLUSION_BLOCK;
        dispatch_named(pc, prog_, NoPush{}, gpu::groups_for((pc.setup.resolution.x + b - 1) / b, 8),
                       gpu::groups_for((pc.setup.resolution.y + b - 1) / b, 8));
    }

private:
    const gpu::Program& prog_;
};

class CullPass : public Pass {
public:
    CullPass(gpu::Context& ctx, const CullOptions& o)
        : Pass(ctx), setup_(program("cull_setup")),
          cull_(program("cull", {o.occlusion ? 1u : 0u, o.hat ? 1u : 0u, o.count_atomics ? 1u : 0u, o.sort ? 1u : 0u},
                        unused_bindings(o))),
          finalize_(program("cull_finalize")), sort_(o.sort) {
        touches({}, o.sort ? std::vector<std::string>{"segment_visible", "sort_hist"}
                           : std::vector<std::string>{"segment_visible"});  // cleared here
    }
    std::string name() const override { return "cull"; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        vkCmdFillBuffer(pc.cmd, r.get("segment_visible").buffer, 0, VK_WHOLE_SIZE, 0u);
        if (sort_) vkCmdFillBuffer(pc.cmd, r.get("sort_hist").buffer, 0, VK_WHOLE_SIZE, 0u);
        dispatch_named(pc, setup_, NoPush{}, 1);
        gpu::compute_barrier(pc.cmd);
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            dispatch_named(pc, cull_, shader::ModelPush{m},
                           gpu::groups_for(pc.setup.models[m].vertex_count, cull_.local_size[0]));
        gpu::compute_barrier(pc.cmd);
        dispatch_named(pc, finalize_, NoPush{}, gpu::groups_for(pc.setup.models.size(), 64));
    }

private:
    // Without occlusion culling the occlusion depth is specialised away, without the sort its
    // buckets and histogram.
    static std::vector<std::string> unused_bindings(const CullOptions& o) {
        std::vector<std::string> u;
        if (!o.occlusion) u.push_back("occ_depth");
        if (!o.sort) u.insert(u.end(), {"segment_bucket", "sort_hist"});
        return u;
    }
    const gpu::Program &setup_, &cull_, &finalize_;
    bool sort_;
};

}  // namespace

PassPtr make_depth_downsample_pass(gpu::Context& ctx) { return std::make_unique<DepthDownsamplePass>(ctx); }
PassPtr make_cull_pass(gpu::Context& ctx, const CullOptions& opt) { return std::make_unique<CullPass>(ctx, opt); }

}  // namespace strandlab
