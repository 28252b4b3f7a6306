// The culling passes (effects occlusion-culling, hat-culling; frustum culling whenever one
// of them is on) and the counting sort of the visible segments. Buffers: cull_state
// (CullModelGpu per model after one uvec4 of globals), segment_visible (one bit per
// segment), cull_list / segment_bucket (compacted visible segments and their screen
// buckets, per model from its first vertex), sort_hist / sort_cursor (per model and
// bucket), raster_list (the sorted list the rasterizer draws), occ_depth (16x downscaled).
#pragma once
#include "pipeline/stages/pass.h"

namespace strandlab {

struct CullOptions {
    bool occlusion = false;
    bool hat = false;
    bool count_atomics = false;  // tests: cull_state's globals.y counts visibility-bit atomics
    bool sort = true;            // each visible segment's screen bucket for the sort pass (FrameSetup::sort_segments)
};

// Creates the buffers above for the frame's models (setup.models, resolution).
void create_cull_buffers(Resources& res, const FrameSetup& setup);
// Buckets of the counting sort: per row, and in all (per model).
glm::uvec2 sort_buckets(glm::uvec2 resolution);

PassPtr make_depth_downsample_pass(gpu::Context& ctx);            // mesh_depth -> occ_depth
PassPtr make_cull_pass(gpu::Context& ctx, const CullOptions& opt);  // visibility, list, buckets, bounds
PassPtr make_sort_pass(gpu::Context& ctx);                        // cull_list -> raster_list by bucket

}  // namespace strandlab
