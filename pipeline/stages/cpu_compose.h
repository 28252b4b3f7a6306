// A plain CPU implementation of the compositor (the GPU one is shaders/stages/compose.comp.glsl),
// on the same shared per-pixel math (shaders/shared/compose_math.h).
#pragma once
#include <vector>

#include "pipeline/core/image.h"
#include "pipeline/stages/cpu_raster.h"
#include "shared/transparent_math.h"

namespace strandlab {

struct CpuComposeInput {
    glm::uvec2 resolution;
    uint32_t alpha_degree = 2;
    const std::vector<shader::ModelGpu>* models;  // slot order: far to near
    const std::vector<shader::ModelAtlasGpu>* model_atlas;  // as atlas_alloc left it
    const std::vector<shader::ClipVertex>* clip;
    const std::vector<glm::vec3>* shaded;  // buffer `shaded` (ShadedVertex: three floats)
    const std::vector<glm::vec4>* mesh_color;
    const CpuAtlas* atlas;
    const std::vector<uint32_t>* vertex_flags;  // segment ends under the LOD vertex stride
    // The compose items as the renderer wrote them (buffer compose_items; nullptr: the models in
    // slot order, over the meshes only) and what transparent items need.
    const std::vector<glm::uvec4>* items = nullptr;
    const std::vector<shader::TransparentGpu>* transparents = nullptr;
    const shader::FrameGpu* frame = nullptr;
    const std::vector<float>* mesh_depth = nullptr;
    std::vector<float>* out_depth = nullptr;  // if given: the composed depth, as the GPU's out_depth
};

Image cpu_compose(const CpuComposeInput& in);

}  // namespace strandlab
