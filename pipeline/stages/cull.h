// The culling passes (effects occlusion-culling, hat-culling; frustum culling whenever one
// of them is on) and the counting sort of the visible segments. Buffers: cull_state
// (CullModelGpu per model after one uvec4 of globals), segment_visible (one bit per
// segment), sort_hist / sort_cursor (per model and bucket), raster_list (the visible
// segments sorted by bucket, the list the rasterizer draws; a drawn-vertex buffer from the
// model's ModelGpu.render.x), occ_depth (16x downscaled).
#pragma once
#include "pipeline/stages/pass.h"

namespace strandlab {

struct CullOptions {
    bool occlusion = false;
    bool hat = false;
    bool count_atomics = false;  // tests: cull_state's globals.y counts visibility-bit atomics
};

// Creates the buffers above for the frame's models (setup.models, resolution).
void create_cull_buffers(Resources& res, const FrameSetup& setup);
// Buckets of the counting sort: per row, and in all (per model).
glm::uvec2 sort_buckets(glm::uvec2 resolution);

PassPtr make_depth_downsample_pass(gpu::Context& ctx);            // mesh_depth -> occ_depth
PassPtr make_cull_pass(gpu::Context& ctx, const CullOptions& opt);  // visibility bits, counts, bucket histogram, bounds
PassPtr make_sort_pass(gpu::Context& ctx);                        // visibility bits -> raster_list by bucket

}  // namespace strandlab
