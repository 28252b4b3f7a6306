// The `simulate` pass of the simulation effect (pipeline/effects/simulation.h): DFTL, one
// invocation per strand, every substep of a frame in one dispatch.
#pragma once
#include "pipeline/core/scene.h"
#include "pipeline/stages/pass.h"

namespace strandlab {

// `longest`: the most vertices of a simulated strand (sizes the staged state). `sdf_image`:
// the head SDF from the 3D image `head_sdf_image` instead of the buffer `head_sdf`.
// `sdf_gradient`: that SDF's voxels are (distance, gradient) (DenseSdf::with_gradient).
PassPtr make_simulate_pass(gpu::Context& ctx, uint32_t strands, bool writes_positions, uint32_t longest,
                           SimState state, bool sdf_image, bool sdf_gradient);

}  // namespace strandlab
