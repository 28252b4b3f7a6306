// The lights of a frame as the GPU passes see them, from the scene's (animated) lights: the
// runtime's frame, the methods that bake or trace per light, and the references share it.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/core/scene.h"
#include "shared/gpu_types.h"

namespace strandlab {

// The lights as the shading passes see them (frame.light[]): scene lights in order, a
// uniform environment expanded in place into ENV_DIRECTIONS directional lights (type flag
// 256). `environment` receives the environment radiance (background, mesh ambient).
std::vector<shader::LightGpu> frame_lights(const Scene& scene, float frame, glm::vec3* environment = nullptr);

// The uniform environment as ENV_DIRECTIONS directions (a Fibonacci sphere), each carrying
// radiance * 4 pi / ENV_DIRECTIONS: how the per-vertex shading integrates it. The
// exact-visibility reference traces the same directions.
std::vector<glm::vec3> environment_directions();

}  // namespace strandlab
