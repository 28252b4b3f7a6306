// The segment grid of baked-sh's dynamic re-bake (parameter `rebake_budget`,
// methods/baked_sh_rebake.h): rebuilt every frame on the GPU from the CURRENT hair segments
// and mesh triangles, so the re-bake traces the pose the frame is in. Layout and limits:
// shaders/methods/baked_rebake.h.
//
// Why a uniform grid (rather than a BVH, or the density grid with a short exact pass): the
// re-bake must count every fibre entry along the whole ray, as the offline bake does, so it
// needs the exact segments, not a density; and a grid is built in one count, one prefix sum
// and one scatter with atomics, a few dispatches per frame whatever the motion, where a BVH
// needs a sort and a hierarchy pass (and refits degrade under wind). Its cost is the walk
// through empty and dense cells, which the budget bounds.
//
// Pass `baked_sh_rebake_grid`: clears the header, reduces the bounds, counts references per
// cell, prefix-sums them and scatters the references. Buffers: `baked_rebake_grid` (header),
// `baked_rebake_cells` (counts, starts, scan blocks), `baked_rebake_refs` (capacity
// REBAKE_REFS_PER_ITEM per segment and triangle, at most the device's largest storage
// buffer); a frame with more references than that is skipped by the re-bake and counted in
// the header.
#pragma once
#include <cstdint>

#include "methods/visibility_method.h"
#include "shaders/methods/baked_rebake.h"

namespace strandlab {

struct RebakeGridSizes {
    uint32_t vertices = 0, mesh_vertices = 0, triangles = 0;
    uint64_t capacity = 0;  // references
};

// Creates the grid's buffers (and `baked_rebake_strand`: per vertex its strand's first vertex and segment count)
// for the scene in `ms`; returns their sizes. Throws (naming the method) when the grid or
// the reference buffer does not fit the device.
RebakeGridSizes prepare_rebake_grid(MethodSetup& ms);
uint64_t rebake_grid_bytes(const RebakeGridSizes& s);
PassPtr make_rebake_grid_pass(gpu::Context& ctx, const RebakeGridSizes& s);

// The header after the last frame (a download): references, capacity, skipped and done
// re-bake frames.
shader::RebakeGridGpu read_rebake_grid(gpu::Context& ctx, Resources& res);

}  // namespace strandlab
