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

// Segment `seg` of model `slot` as the rasterizer draws it, in the model's (possibly
// downscaled) atlas space: fixed-point endpoints, half width (1/256 px), 16-bit depths, the
// 32-bit rule's shift (0 without in.rule32) and raster_box clipped to the model's tiles and the
// screen. false where it draws nothing (no segment starts there, a vertex not drawn, an empty box).
struct CpuSegment {
    glm::ivec2 a, b;
    int r;
    uint32_t da, db;
    int rule_shift;
    glm::ivec2 lo, hi;  // the pixels it tests, inclusive
};
bool cpu_segment(const CpuRasterInput& in, size_t slot, uint32_t seg, CpuSegment& out);

// The CPU rasterizer's inputs as a frame left them on the GPU (models, their atlas placement,
// clip vertices, vertex flags, mesh depth), read back for cpu_raster and raster_work.
struct CpuRasterFrame {
    glm::uvec2 resolution{0};
    uint32_t atlas_pixels = 0;
    std::vector<shader::ModelGpu> models;
    std::vector<shader::ModelAtlasGpu> placement;
    std::vector<shader::ClipVertex> clip;
    std::vector<uint32_t> flags;
    std::vector<float> depth;
    CpuRasterInput input(bool rule32) const {
        return {resolution, atlas_pixels, &models, &placement, &clip, &flags, &depth, rule32};
    }
};
CpuRasterFrame read_cpu_raster_frame(gpu::Context& ctx, Resources& res, const FrameSetup& setup);

}  // namespace strandlab
