// The passes of the production pipeline, one file each (see DESIGN.md, the pass table).
// Buffer names: frame, models, positions, vertex_flags, clip_vertices, mesh_positions,
// mesh_normals, mesh_albedo, mesh_indices, mesh_vis, mesh_color, mesh_depth, atlas,
// light_visibility, shaded, out_color.
#pragma once
#include "pipeline/stages/pass.h"

namespace strandlab {

PassPtr make_clear_pass();                                   // resets the atlas and the mesh visibility buffer
PassPtr make_transform_pass(gpu::Context& ctx);              // clip-space cache + model screen bounds
PassPtr make_mesh_raster_pass(gpu::Context& ctx);            // meshes into the 64-bit visibility buffer
PassPtr make_mesh_shade_pass(gpu::Context& ctx);             // mesh radiance and depth
PassPtr make_atlas_alloc_pass(gpu::Context& ctx);            // atlas tiles per model (downscaled on overflow)
PassPtr make_raster_pass(gpu::Context& ctx);                 // segments into the visibility atlas
PassPtr make_shade_pass(gpu::Context& ctx, bool use_visibility);  // per-vertex Marschner
PassPtr make_compose_pass(gpu::Context& ctx, uint32_t alpha_degree);  // hair over meshes

}  // namespace strandlab
