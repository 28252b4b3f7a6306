// The `simulate` pass of the simulation effect (pipeline/effects/simulation.h): DFTL, every
// substep of a frame in one dispatch.
#pragma once
#include "pipeline/core/scene.h"
#include "pipeline/stages/pass.h"

namespace strandlab {

struct SimulateSetup {
    uint32_t strands = 0;
    bool writes_positions = true;  // false under skinning (skin reads sim_pos)
    uint32_t longest = 0;          // the most vertices of a simulated strand (sizes the staged state)
    uint32_t substeps = 1;         // the wavefront's lanes a strand follow them
    uint32_t wavefront_lanes = 0;  // at most this many lanes a strand (0: as many as the substeps allow)
    SimState state = SimState::Private;
    bool sdf_image = true;         // the head SDF from the 3D image `head_sdf_image`, else the buffer `head_sdf`
    bool sdf_gradient = false;     // that SDF's voxels are (distance, gradient) (DenseSdf::with_gradient)
};

// Why this device cannot run SimState::Wavefront (empty: it can).
std::string wavefront_unsupported(const gpu::Context& ctx);

PassPtr make_simulate_pass(gpu::Context& ctx, const SimulateSetup& setup);

}  // namespace strandlab
