// The `simulate` pass of the simulation effect (pipeline/effects/simulation.h): DFTL, one
// invocation per strand, every substep of a frame in one dispatch.
#pragma once
#include "pipeline/stages/pass.h"

namespace strandlab {

// `longest`: the most vertices of a simulated strand (sizes the workgroup memory).
PassPtr make_simulate_pass(gpu::Context& ctx, uint32_t strands, bool writes_positions, uint32_t longest,
                           bool workgroup_memory);

}  // namespace strandlab
