// Compares a frame's GPU atlas and image with the CPU rasterizer and compositor run on the
// same inputs (the models as the GPU left them: tiles, downscale, LOD counts and stride).
#pragma once
#include <algorithm>
#include <cmath>

#include "frame_fixture.h"
#include "pipeline/stages/cpu_compose.h"
#include "pipeline/stages/cpu_raster.h"
#include "pipeline/stages/raster.h"

namespace strandlab::test {

inline CpuRasterFrame read_raster_inputs(FrameRun& run) {
    return read_cpu_raster_frame(*run.ctx, run.renderer->resources(), run.renderer->setup());
}

struct AtlasComparison {
    size_t layer_mismatches = 0, layer_entries = 0;
    uint32_t max_coverage_diff = 0;
    size_t covered_pixels = 0;
};

struct Comparison : AtlasComparison {
    double max_image_diff = 0;
};

// A GPU atlas (layers, then coverage) against the CPU rasterizer's.
inline AtlasComparison compare_atlas(const std::vector<uint32_t>& gpu_atlas, const CpuAtlas& cpu) {
    AtlasComparison c;
    const uint32_t ap = cpu.pixels;
    for (size_t i = 0; i < size_t(shader::ATLAS_LAYERS) * ap; ++i) {
        if (cpu.layers[i] != shader::PAYLOAD_EMPTY) ++c.layer_entries;
        if (cpu.layers[i] != gpu_atlas[i]) ++c.layer_mismatches;
    }
    for (uint32_t p = 0; p < ap; ++p) {
        uint32_t g = gpu_atlas[size_t(shader::ATLAS_LAYERS) * ap + p], h = cpu.coverage[p];
        c.max_coverage_diff = std::max(c.max_coverage_diff, g > h ? g - h : h - g);
        if (h) ++c.covered_pixels;
    }
    return c;
}

inline Comparison compare(FrameRun& run, uint32_t alpha_degree) {
    const CpuRasterFrame in = read_raster_inputs(run);
    const auto& models = in.models;
    const auto& placement = in.placement;
    const auto& clip = in.clip;
    const auto& flags = in.flags;
    const auto& depth = in.depth;
    auto gpu_atlas = run.get<uint32_t>("atlas");
    const auto& setup = run.renderer->setup();
    CpuAtlas cpu = cpu_raster(in.input(kRasterRule32));
    Comparison c;
    static_cast<AtlasComparison&>(c) = compare_atlas(gpu_atlas, cpu);
    auto shaded = run.renderer->read_shaded();
    auto mesh_color = run.get<glm::vec4>("mesh_color");
    auto items = run.get<glm::uvec4>("compose_items");
    auto quads = run.get<shader::TransparentGpu>("transparents");
    auto frame = run.get<shader::FrameGpu>("frame");
    CpuComposeInput ci{setup.resolution, alpha_degree, &models, &placement, &clip, &shaded, &mesh_color, &cpu, &flags};
    ci.items = &items, ci.transparents = &quads, ci.frame = &frame[0], ci.mesh_depth = &depth;
    Image cimg = cpu_compose(ci);
    Image gimg = run.renderer->read_image();
    for (size_t i = 0; i < gimg.data.size(); ++i)
        c.max_image_diff = std::max(c.max_image_diff,
                                    double(std::abs(gimg.data[i] - cimg.data[i])) / (1.0 + std::abs(cimg.data[i])));
    return c;
}

// Coverage is float per fragment, rounded to 1/4096 before the atomic add; CPU and GPU may
// round a fragment differently by one unit, so a pixel may differ by a few units.
constexpr uint32_t kCoverageTolerance = 8;  // 8/4096 ~ 0.002 of a pixel

}  // namespace strandlab::test
