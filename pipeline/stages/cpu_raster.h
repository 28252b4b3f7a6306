// A plain CPU implementation of the rasterizer (the GPU one is shaders/stages/raster.comp.glsl).
// It applies the same per-pixel rule (shaders/shared/raster_math.h, or with `rule32` the
// incremental 32-bit rule of shaders/shared/raster_rule32.h) with simple loops and an exact
// top-3 selection per pixel, so the tests can hold the GPU's payload layers to it exactly and
// its additive coverage to a stated tolerance.
#pragma once
#include <vector>

#include "pipeline/stages/pass.h"
#include "shared/gpu_types.h"

namespace strandlab {

struct CpuAtlas {
    uint32_t pixels = 0;
    std::vector<uint32_t> layers;    // ATLAS_LAYERS * pixels, EMPTY where no fragment
    std::vector<uint32_t> coverage;  // pixels, fixed point (COVERAGE_SCALE)
};

struct CpuRasterInput {
    glm::uvec2 resolution;
    uint32_t atlas_pixels;
    const std::vector<shader::ModelGpu>* models;
    const std::vector<shader::ModelAtlasGpu>* model_atlas;  // as atlas_alloc left it (tiles allocated)
    const std::vector<shader::ClipVertex>* clip;
    const std::vector<uint32_t>* vertex_flags;
    const std::vector<float>* mesh_depth;
    bool rule32 = false;  // the 32-bit incremental rule (the GPU's RULE32 variant)
};

CpuAtlas cpu_raster(const CpuRasterInput& in);

}  // namespace strandlab
