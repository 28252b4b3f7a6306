#include "methods/baked_sh_rebake_grid.h"

#include <algorithm>

#include "pipeline/core/error.h"
#include "shared/push_constants.h"

namespace strandlab {

using namespace shader;

namespace {

// count[MAX_CELLS], start[MAX_CELLS + 1], scan blocks[SCAN_BLOCKS] (baked_rebake_scan.comp.glsl).
constexpr uint64_t kCellWords = 2ull * REBAKE_MAX_CELLS + 1 + REBAKE_SCAN_BLOCKS;

class RebakeGridPass : public Pass {
public:
    RebakeGridPass(gpu::Context& ctx, const RebakeGridSizes& s)
        : Pass(ctx),
          s_(s),
          bounds_(program("baked_rebake_bounds")),
          count_(program("baked_rebake_count")),
          scan_(program("baked_rebake_scan")),
          scatter_(program("baked_rebake_scatter")) {
        touches({}, {"baked_rebake_grid", "baked_rebake_cells"});  // cleared here
    }
    std::string name() const override { return "baked_sh_rebake_grid"; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        auto& grid = r.get("baked_rebake_grid");
        auto& cells = r.get("baked_rebake_cells");
        // Empty bounds (lo = the largest key, hi = the smallest), no references, zero counts;
        // refs.y (capacity) and the persistent counters z, w are left alone.
        vkCmdFillBuffer(pc.cmd, grid.buffer, 0, 16, 0xFFFFFFFFu);
        vkCmdFillBuffer(pc.cmd, grid.buffer, 16, 16, 0u);
        vkCmdFillBuffer(pc.cmd, grid.buffer, 32, 4, 0u);
        vkCmdFillBuffer(pc.cmd, cells.buffer, 0, uint64_t(REBAKE_MAX_CELLS) * 4, 0u);
        gpu::compute_barrier(pc.cmd);
        RebakeBoundsPush bp{s_.vertices, s_.mesh_vertices};
        dispatch_named(pc, bounds_, bp, gpu::groups_for(uint64_t(s_.vertices) + s_.mesh_vertices, bounds_.local_size[0]));
        gpu::compute_barrier(pc.cmd);
        RebakeItemsPush ip{s_.vertices, s_.triangles};
        const uint32_t items = gpu::groups_for(uint64_t(s_.vertices) + s_.triangles, count_.local_size[0]);
        dispatch_named(pc, count_, ip, items);
        for (uint32_t phase = 0; phase < 3; ++phase) {
            gpu::compute_barrier(pc.cmd);
            dispatch_named(pc, scan_, RebakeScanPush{phase}, phase == 1 ? 1u : REBAKE_SCAN_BLOCKS);
        }
        gpu::compute_barrier(pc.cmd);
        dispatch_named(pc, scatter_, ip, items);
    }

private:
    RebakeGridSizes s_;
    const gpu::Program &bounds_, &count_, &scan_, &scatter_;
};

}  // namespace

RebakeGridSizes prepare_rebake_grid(MethodSetup& ms) {
    RebakeGridSizes s;
    // Per vertex, its strand as (first global vertex, segments): the trace skips the ray's
    // own strand by index, without a read per reference.
    std::vector<glm::uvec2> strand;
    uint32_t base = 0;
    for (const Groom& g : ms.assets.grooms) {
        for (size_t k = 0; k < g.strand_count(); ++k) {
            const glm::uvec2 own(base + g.strand_offsets[k], std::max<uint32_t>(g.strand_size(k), 1) - 1);
            for (uint32_t v = g.strand_offsets[k]; v < g.strand_offsets[k + 1]; ++v) strand.push_back(own);
        }
        base += uint32_t(g.vertex_count());
    }
    for (const Mesh& m : ms.assets.meshes) s.mesh_vertices += uint32_t(m.positions.size());
    s.vertices = uint32_t(strand.size());
    s.triangles = ms.setup.triangle_count;
    uint64_t vertices = 0;
    for (auto& m : ms.setup.models) vertices += m.vertex_count;
    if (vertices != s.vertices)
        fail("method 'baked-sh': rebake_budget: {} groom vertices, the frame has {}", s.vertices, vertices);
    if (uint64_t(s.vertices) + s.triangles >= REBAKE_REF_TRIANGLE)
        fail("method 'baked-sh': rebake_budget: {} vertices and {} triangles exceed the grid's 31-bit references",
             s.vertices, s.triangles);
    const uint64_t limit = ms.gpu.props.limits.maxStorageBufferRange;
    s.capacity = std::min<uint64_t>((uint64_t(s.vertices) + s.triangles) * REBAKE_REFS_PER_ITEM, limit / 4);
    s.capacity = std::max<uint64_t>(s.capacity, 1);
    if (kCellWords * 4 > limit)
        fail("method 'baked-sh': rebake_budget: the re-bake grid ({} bytes) exceeds the device's largest storage "
             "buffer ({} bytes)", kCellWords * 4, limit);
    RebakeGridGpu header{};
    header.lo = glm::uvec4(0xFFFFFFFFu);
    header.refs = glm::uvec4(0u, uint32_t(std::min<uint64_t>(s.capacity, 0xFFFFFFFFu)), 0u, 0u);
    gpu::upload(ms.gpu, ms.res.create("baked_rebake_grid", sizeof(RebakeGridGpu)), &header, sizeof(header));
    ms.res.create("baked_rebake_cells", kCellWords * 4);
    ms.res.create("baked_rebake_refs", s.capacity * 4);
    if (strand.empty()) strand.push_back(glm::uvec2(0));
    gpu::upload(ms.gpu, ms.res.create("baked_rebake_strand", strand.size() * 8), strand);
    return s;
}

uint64_t rebake_grid_bytes(const RebakeGridSizes& s) {
    return sizeof(RebakeGridGpu) + kCellWords * 4 + s.capacity * 4 + std::max<uint64_t>(s.vertices, 1) * 8;
}

PassPtr make_rebake_grid_pass(gpu::Context& ctx, const RebakeGridSizes& s) {
    return std::make_unique<RebakeGridPass>(ctx, s);
}

RebakeGridGpu read_rebake_grid(gpu::Context& ctx, Resources& res) {
    RebakeGridGpu g{};
    gpu::download(ctx, res.get("baked_rebake_grid"), &g, sizeof(g));
    return g;
}

}  // namespace strandlab
