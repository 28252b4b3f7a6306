// Dynamic re-bake of baked-sh (parameter `rebake_budget`; the talk's future work, "dynamic
// recalculation for visibility, so we could handle strong winds and very long hair better").
// Every frame, `budget` vertices are re-baked on the GPU against the segment grid of that
// frame (methods/baked_sh_rebake_grid.h), by the offline bake's rules: the file's rays,
// seed, miss bias, mesh crossings and basis (SH of its order and window; other bases are
// refused), in the frame the bake is in (the strand frame turns the rays with the hair and
// stores the result in the vertex's current frame, as the lookup reads it). The others keep
// their last bake. Order: round-robin over the global vertex order, so every vertex is at
// most ceil(vertices / budget) frames old; the motion that ages a bake (wind, simulation) is
// spread over the whole groom, so no vertex has a reason to go first.
//
// Pass `baked_sh_rebake`: after baked_sh_frames (when present) and the grid; writes
// `baked_sh`, which baked_sh_visibility then reads.
#pragma once
#include <cstdint>

#include "methods/baked_sh_file.h"
#include "methods/visibility_method.h"

namespace strandlab {

// The pass re-baking `budget` vertices per frame (clamped to `vertices`) of bake `b`;
// local_frame: b.frame != 0 (reads baked_sh_frames). Throws for a basis other than SH.
PassPtr make_rebake_pass(gpu::Context& ctx, const BakedSh& b, uint32_t budget, uint32_t vertices, bool local_frame);

}  // namespace strandlab
