// The `skin` pass of the skinning effect (pipeline/effects/skinning.h): world positions from
// the current head triangles, from the rest pose or the simulation's head-space result.
#pragma once
#include "pipeline/stages/pass.h"

namespace strandlab {

PassPtr make_skin_pass(gpu::Context& ctx, uint32_t vertices, bool from_simulation);

}  // namespace strandlab
