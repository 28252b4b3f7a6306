// The rasterizer's programs and their recording, shared by the raster pass and the raster
// benchmark (`strandlab bench raster`), which times variants of it on the same frame.
#pragma once
#include "pipeline/stages/pass.h"
#include "shared/gpu_types.h"

namespace strandlab {

constexpr uint32_t kStackWorkgroup = 1, kStackSubgroup = 2;
constexpr uint32_t kMortonWorkgroup = 1, kMortonSubgroup = 2;
constexpr uint32_t kDiagnosticTests = 3, kDiagnosticSetup = 4;

struct RasterVariant {
    bool from_list = false;  // segments from the cull pass's `raster_list` (indirect dispatch)
    uint32_t morton = 0;     // Morton sort (needs from_list): kMortonWorkgroup inside each workgroup,
                             // kMortonSubgroup inside each subgroup (shuffles, no barrier)
    bool naive = false;      // the 2D loop instead of the flattened one
    uint32_t capture = 0;    // 1: record each fragment's atomic target, 2: the lanes' order; the bench's
                             // diagnostics, which write no atlas: kDiagnosticTests every pixel test without
                             // the fragments' memory traffic, kDiagnosticSetup the segments' setup alone
    bool rule32 = false;     // the 32-bit incremental per-fragment rule (shaders/shared/raster_rule32.h)
    uint32_t stack = 0;      // pixel-request stacks in shared memory (flattened loop; `naive` ignored):
                             // kStackWorkgroup or kStackSubgroup (the talk's: one per wave)
    uint32_t pipeline = 1;   // the naive / flattened loops' hits in flight at each stage (1 or 2)
    uint32_t column_exit = 0;  // the flattened loop with rule32: 1 leaves a column at its first miss after
                               // a hit, 2 also starts each column below the rows it cannot hit, 3 steps
                               // each column's exact run of hits only (rule32_span_rows); 3 takes
                               // kStackSubgroup (the talk's stack over the spans), the others no stack
};

// The raster pass's own variant: the 32-bit rule in the talk's flattened loop, over the cull
// pass's sorted list when there is one. The 32-bit rule was chosen on the NVIDIA H200
// (results/perf/h200-2026-12-19/: 0.46x the talk's 64-bit flattened loop on hero, 0.49x on
// sintel, 0.76x on the crowd, the same atlas bit for bit), in the naive loop, which was faster
// while every box had a pixel row and column to spare on each side. With the tight box
// (raster_box) the flattened loop is faster on an H100: hero 0.737 / 0.730 against the naive
// loop's 0.764 / 0.749 ms, the crowd 0.095 / 0.095 against 0.100 / 0.100 (two processes,
// results/perf/h100-2026-12-25b/; again in h100-2026-12-25c/, where sintel's is 1.08x the
// naive loop's, 0.158 against 0.147 ms). The compositor recomputes a fragment's coverage with the
// 64-bit rule, which the 32-bit one equals below ~1,700 px of segment length
// (tests/stages/test_raster_rule32.cpp).
// A lane leaves a column at its first miss after a hit (`column_exit` 1): on an NVIDIA H200 hero's
// raster 0.727 -> 0.637 ms, the crowd's 0.090 -> 0.086, sintel's 0.150 -> 0.148 (two processes,
// results/perf/h200-2026-12-25b/), the same atlas bits. And starts each column below the rows
// it cannot hit (2, rule32_lead_rows), over the cull pass's bucket order without the
// workgroups' Morton sort, whose barriers cost more than its order gains: on an H200 hero
// 0.638 -> 0.580 ms, the crowd 0.087 -> 0.079 / 0.080, sintel 0.148 / 0.149 -> 0.138 / 0.139
// (two processes, results/perf/h200-2026-12-25d/). And steps each column's exact run of hits
// only (3, rule32_span_rows): on an NVIDIA H100 hero 0.601 -> 0.541 ms, the crowd 0.085 / 0.083
// -> 0.064 / 0.065, sintel 0.145 / 0.147 -> 0.132 / 0.131 (two processes,
// results/perf/h100-2026-12-25d/), the same atlas bits.
constexpr bool kRasterRule32 = true;
constexpr bool kRasterNaive = false;
constexpr uint32_t kRasterColumnExit = 3;
constexpr uint32_t kRasterMorton = 0;
inline RasterVariant shipped_raster_variant(bool from_list) {
    RasterVariant v;
    v.from_list = from_list;
    v.morton = from_list ? kRasterMorton : 0;
    v.naive = kRasterNaive;
    v.rule32 = kRasterRule32;
    v.column_exit = kRasterColumnExit;
    return v;
}

// `also_unused`: bindings the caller binds itself (BindAs) and declares otherwise.
gpu::Program create_raster_program(gpu::Context& ctx, const RasterVariant& v,
                                   const std::vector<std::string>& also_unused = {});

// A program of variant v; the bindings its specialization leaves alone are marked unused
// (the list and cull state without a list, the capture buffer when not capturing).
// Every model's dispatch, binding by name. `capture` (a capturing variant's fragments)
// takes the raster_capture binding. With a `list` (raster_list: sorted, cull_list: cull
// order) the dispatch is indirect from `cull_state` (written by the cull pass); without,
// every segment of each model is drawn.
void record_raster(PassContext& pc, const gpu::Program& prog, const gpu::Buffer* list,
                   const gpu::Buffer* capture = nullptr);

// Offset of model m's VkDispatchIndirectCommand in `cull_state` (shaders/shared/gpu_types.h,
// CullModelGpu).
inline VkDeviceSize cull_args_offset(uint32_t m) {
    return VkDeviceSize(shader::CULL_HEADER_UINTS) * 4 + VkDeviceSize(m) * sizeof(shader::CullModelGpu);
}
// Index of model m's visible segment count (CullModelGpu.args.w) in `cull_state` read as uints.
inline size_t cull_visible_index(uint32_t m) { return cull_args_offset(m) / 4 + 3; }

}  // namespace strandlab
