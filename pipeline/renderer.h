// Renders frames of a scene with one visibility method through the pass graph, on one
// Vulkan device; reports per-pass GPU times (median over timed frames), memory per
// buffer and segments drawn.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "methods/visibility_method.h"
#include "pipeline/atlas_report.h"
#include "pipeline/composition.h"
#include "pipeline/core/frame_lights.h"
#include "pipeline/core/image.h"
#include "pipeline/core/params.h"
#include "pipeline/graph.h"
#include "shared/drawn_vertex.h"
#include "shared/gpu_types.h"

namespace strandlab {

enum class RasterOrder { Bucket, Cull };

struct RenderOptions {
    uint32_t alpha_degree = 2;   // coverage-to-alpha fit: 2 (shipped) or 5
    uint32_t atlas_tiles = 0;    // atlas capacity in tiles; 0 = enough for the whole screen
    int warmup_frames = 1;
    // Warm-up also lasts at least this long (frames back to back): a discrete GPU idle for a
    // while (CPU work between configurations) runs its first tens of milliseconds at low
    // clocks, which a few short frames do not cover (seen on an H100: 2-6x slower passes).
    double warmup_s = 0;
    int timed_frames = 5;        // median over these
    float frame = 0.f;           // scene time (frame number) rendered
    // Shade and the methods' per-vertex passes run on every vertex of the drawn prefix, not
    // only on the visible ones (per-vertex metrics read every vertex's transmittance).
    bool every_vertex = false;
    // `shaded`'s entries: shader::SHADED_FLOAT (three floats, exact) or SHADED_RGB9E5 (one
    // shared-exponent word, 4 bytes instead of 12: lossy, pipeline.shaded_format=rgb9e5).
    // RGB9E5 by default since 2026-12-24, chosen on the training scenes: at most 1/255 on 1.3 % of
    // 8-bit pixels, HDR-FLIP <= 6e-4 against float (results/training/shaded-format/), and the
    // render data at the 2M cap 84.5 MB where float's 92.7 MB exceeds the talk's 90.
    uint32_t shaded_format = shader::SHADED_RGB9E5;
    // With a culling effect, the raster's order of the visible segments: the sort pass's
    // buckets (the talk's), or the cull pass's own order with no sort pass
    // (pipeline.raster_order); the atlas is the same.
    RasterOrder raster_order = RasterOrder::Bucket;
    // Transients (pipeline/stages/transient_alias.h) share memory where their lifetimes in the
    // frame do not overlap (pipeline.alias_transients). Off where a caller reads an
    // intermediate buffer after the frame whose bytes a later pass takes (bench raster re-reads
    // the segment lists; the sort tests read them back).
    bool alias_transients = true;
    // Non-zero: the frame's passes reach the graph in a shuffled order (GraphOptions; tests).
    uint32_t graph_add_order_seed = 0;
};

// The pipeline's options a user sets (`--set pipeline.KEY=VALUE`, listed by `strandlab
// effects`): alpha_degree, atlas_tiles, every_vertex, alias_transients, raster_order, shaded_format, described once here.
const ParamTable& pipeline_params();
// Applies `overrides` (KEY -> value, checked against pipeline_params()) to `o`.
void apply_pipeline_params(RenderOptions& o, const nlohmann::json& overrides);

struct RenderResult {
    Image image;                              // linear RGB
    std::vector<gpu::PassTime> passes;        // median per pass, in graph order
    double frame_ms = 0;                      // sum of the pass medians (passes timed one at a time)
    double gpu_frame_ms = 0;                  // median of the measured frames: untimed passes, one timestamp pair
    double gpu_frame_ms_min = 0, gpu_frame_ms_max = 0;  // their spread
    std::map<std::string, uint64_t> memory;   // bytes per GPU buffer
    std::map<std::string, std::string> memory_owner;  // who created each buffer ("pipeline", "effect:NAME", "method")
    std::map<std::string, BufferSize> memory_rule;    // what each buffer's size follows (Resources::size_rule)
    // Transient aliasing: the shared allocation's bytes and each aliased buffer's offset in it
    // (`memory` still lists each buffer's own size; the device holds the heap once).
    uint64_t alias_heap_bytes = 0;
    std::map<std::string, uint64_t> alias_offsets;
    uint64_t segments = 0;                    // segments submitted to the rasterizer
    std::vector<std::string> pass_names;
    std::vector<std::string> dropped_passes;  // passes whose outputs nothing read (PassGraph::compile)
};

class Renderer {
public:
    Renderer(gpu::Context& ctx, const Scene& scene, const SceneAssets& assets, VisibilityMethod& method,
             const RenderOptions& opt);
    ~Renderer();
    // Warm-up frames, then timed frames; the image of the last one.
    RenderResult render();
    // The same at scene time `frame` (frame sequences: `render --frames`).
    RenderResult render_at(float frame);
    // One frame at scene time `frame` (no readback), each pass timed on its own (a barrier
    // between passes).
    std::vector<gpu::PassTime> run_frame(float frame);
    // One frame as it runs untimed (only the barriers its hazards need); its measured GPU
    // time in milliseconds (one timestamp pair around the whole frame).
    double run_frame_untimed(float frame);
    Image read_image();
    // Each drawn vertex slot's radiance in `shaded` (RGB9E5 entries unpacked): for tests and
    // tools, after a frame; fails where a later transient took its memory (alias_transients).
    std::vector<glm::vec3> read_shaded();
    const RenderOptions& options() const { return opt_; }
    // What atlas_alloc did to each model in the last frame: a read-back of the model table
    // (a few hundred bytes per model, one copy and wait). Only callers that report it
    // (`strandlab render`) pay for it; render() and run_frame() never read it back.
    AtlasFrame read_atlas_frame();

    Resources& resources() { return *res_; }
    const FrameSetup& setup() const { return setup_; }
    const PassGraph& graph() const { return graph_; }
    PassGraph& graph() { return graph_; }
    const std::vector<shader::ModelGpu>& models() const { return models_; }

private:
    void upload_static();
    void update_frame(VkCommandBuffer cmd, float frame);

    gpu::Context& ctx_;
    const Scene& scene_;
    const SceneAssets& assets_;
    VisibilityMethod& method_;
    RenderOptions opt_;
    std::unique_ptr<Resources> res_;
    std::unique_ptr<gpu::Timer> timer_;
    FrameSetup setup_;
    PassGraph graph_;
    std::vector<shader::ModelGpu> models_;  // CPU copy of the per-frame model table
    std::vector<uint32_t> model_groom_;     // groom index of each model slot (far to near)
    std::vector<ModelInfo> groom_models_;   // vertex ranges in groom order
    // Each groom's bounds, once: a frame read them twice a groom, 4.9 ms of CPU a frame on hero
    // (2.16M vertices), which left an NVIDIA GPU idle between frames and at a low clock.
    std::vector<Bounds> groom_bounds_;
    nlohmann::json effect_report_ = nlohmann::json::object();
    std::vector<ComposeEntry> compose_order_;  // the last frame's composition order

public:
    // What the effects reported about the last frame (e.g. LOD segment counts).
    const nlohmann::json& effect_report() const { return effect_report_; }
    // The last frame's composition order, back to front: kind, name and sort distance of each
    // hair model and transparent object (render JSON `composition`).
    nlohmann::json composition_report() const;
};

}  // namespace strandlab
