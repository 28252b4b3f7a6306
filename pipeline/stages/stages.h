// The passes of the production pipeline, one file each (see DESIGN.md, the pass table).
// Buffer names: frame, models, positions, vertex_flags, clip_vertices, mesh_positions,
// mesh_normals, mesh_albedo, mesh_indices, mesh_vis, mesh_color, mesh_depth, atlas,
// light_visibility, shaded, out_color.
#pragma once
#include "pipeline/stages/pass.h"

namespace strandlab {

PassPtr make_clear_pass();                                // resets the atlas and the mesh visibility buffer
PassPtr make_transform_pass(gpu::Context& ctx);              // clip-space cache + model screen bounds
PassPtr make_mesh_raster_pass(gpu::Context& ctx);            // meshes into the 64-bit visibility buffer
// Mesh radiance and depth; with skin_shadows, times the per-pixel hair shadows, AO (and SO)
// of the skin-shadows effect (buffer `skin_shadow`, pipeline/effects/skin_shadows.h); with
// shadow_maps, times the shadow-maps effect's lookups (pipeline/effects/shadow_maps.h).
PassPtr make_mesh_shade_pass(gpu::Context& ctx, bool skin_shadows = false, bool shadow_maps = false);
// Atlas tiles per model (downscaled on overflow) from the transform's screen bounds or, with
// `from_cull`, from the visible segments' (cull_state).
PassPtr make_atlas_alloc_pass(gpu::Context& ctx, bool from_cull);
// Segments into the visibility atlas: all of each model's, or (from_list) the visible ones
// the cull pass listed, in its bucket order (pipeline/stages/raster.h).
// With from_list, the segments of `list`: the sort pass's raster_list, or the cull pass's
// cull_list (pipeline.raster_order=cull).
PassPtr make_raster_pass(gpu::Context& ctx, bool from_list = false, const std::string& list = "raster_list");
PassPtr make_shade_pass(gpu::Context& ctx, bool use_visibility);  // per-vertex Marschner
PassPtr make_compose_pass(gpu::Context& ctx, uint32_t alpha_degree);  // hair over meshes

}  // namespace strandlab
