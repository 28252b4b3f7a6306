// A plain CPU implementation of the compositor (the GPU one is shaders/stages/compose.comp.glsl),
// on the same shared per-pixel math (shaders/shared/compose_math.h).
#pragma once
#include <vector>

#include "pipeline/core/image.h"
#include "pipeline/stages/cpu_raster.h"

namespace strandlab {

struct CpuComposeInput {
    glm::uvec2 resolution;
    uint32_t alpha_degree = 2;
    const std::vector<shader::ModelGpu>* models;  // slot order: far to near
    const std::vector<shader::ClipVertex>* clip;
    const std::vector<glm::vec4>* shaded;
    const std::vector<glm::vec4>* mesh_color;
    const CpuAtlas* atlas;
    const std::vector<uint32_t>* vertex_flags;  // segment ends under the LOD vertex stride
};

Image cpu_compose(const CpuComposeInput& in);

}  // namespace strandlab
