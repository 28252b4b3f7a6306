// exact-visibility: the exact-visibility reference as a visibility method. prepare() traces
// every (vertex, light) shadow ray through all strands and meshes with Embree
// (visibility_reference.h) and uploads the table as `light_visibility`; no per-frame pass
// runs. Against it, a method's error is only its visibility approximation (DESIGN.md,
// "References"). Its cost is offline (report(): offline_s, rays/s) plus the table's memory.
//
// prepare() traces the rest pose (the assets as loaded). Under skinning or simulation a frame
// has another pose: trace_current_pose() traces the one the renderer's last frame left and
// replaces the table (reference --kind visibility does so for animated scenes).
//
// The table is quantized to 1/255 like every method's (the shade pass reads unorm8), so
// the "exact" reference is exact to 8 bits.
//
// Offline side (Embree): registered by add_offline_commands, so it exists in `strandlab`
// only, not in `strandlab-rt`.
#pragma once
#include <optional>

#include "methods/reference/visibility_reference.h"
#include "methods/visibility_method.h"
#include "pipeline/renderer.h"

namespace strandlab {

class ExactVisibilityMethod : public VisibilityMethod {
public:
    std::string name() const override { return "exact-visibility"; }
    std::string description() const override {
        return "exact reference: every vertex traces every light through all strands and meshes (Embree), "
               "t^crossings, 0 behind a mesh";
    }
    ParamTable parameters() const override;
    bool provides_visibility() const override { return true; }
    void prepare(MethodSetup& ms) override;
    nlohmann::json report() const override;

    // Scene time whose lights the table is traced for (the renderer's RenderOptions::frame).
    void set_frame(float frame) { frame_ = frame; }
    void set_progress(bool on) { progress_ = on; }
    // A table computed beforehand (with its stats): prepare() uploads it instead of tracing.
    void set_table(VisibilityTable table, const VisibilityStats& stats);
    const VisibilityStats& stats() const { return stats_; }
    // For a moving scene whose pose trace_current_pose() traces once the frames have run:
    // prepare() uploads every light fully visible instead of tracing the rest pose, which
    // that frame's table then replaces.
    void defer_to_pose(const Scene& scene, const SceneAssets& assets);
    // The reference of the frame `renderer` (rendering with this method) last ran: the pose it
    // left in `positions` (skinned, simulated: posed_assets) and the meshes at `frame`, traced
    // with the lights of `frame` and uploaded to its `light_visibility`. Run that frame again
    // to shade with it (the same frame again is the same pose: the simulation commits a step
    // only when the frame changes). On a static scene this is prepare()'s table.
    void trace_current_pose(gpu::Context& ctx, Renderer& renderer, const Scene& scene, const SceneAssets& assets,
                            float frame);

private:
    float frame_ = 0.f;
    bool progress_ = true;
    std::optional<VisibilityTable> table_;
    VisibilityStats stats_;
    double offline_s_ = 0.0;
    uint64_t memory_bytes_ = 0;
    uint32_t vertices_ = 0, lights_ = 0;
};

}  // namespace strandlab
