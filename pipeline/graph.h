// The scene-driven pass graph: the frame's passes ordered by the resources they read and
// write (their programs' reflected bindings), with barriers derived from the same, passes
// whose outputs nothing reads dropped, and timestamps around every pass.
#pragma once
#include <string>
#include <vector>

#include "pipeline/core/scene.h"
#include "pipeline/effect.h"
#include "pipeline/gpu/timer.h"
#include "pipeline/stages/pass.h"

namespace strandlab {

class VisibilityMethod;

class PassGraph {
public:
    // `owner` tags the pass for time accounting: "pipeline", "effect:NAME" or "method".
    void add(PassPtr p, std::string owner = "pipeline") {
        passes_.push_back(std::move(p));
        owners_.push_back(std::move(owner));
    }
    // Orders and prunes the added passes, whatever order they were added in. Each resource
    // has at most one producer (writes it without reading it, or clears it first) and one
    // modifier (reads and writes it); the producer runs before the modifier, both before its
    // readers (two writers of one kind are refused, naming both). Passes run in waves, one
    // after the last pass they follow, by name inside a wave. Then every pass is dropped that
    // writes nothing `kept` (the frame's outputs) or a later kept pass reads.
    // Shared producers: where passes of several owners produce one resource (the density
    // volume of the simulation, the skin shadows and a method), only the passes of the owner
    // that created it in `res` (the last to prepare it) produce it; the others are dropped.
    // Throws on a cycle.
    void compile(const std::vector<std::string>& kept, const Resources* res = nullptr);
    // Passes compile() dropped, by name.
    const std::vector<std::string>& dropped() const { return dropped_; }
    std::vector<std::string> pass_names() const;
    const std::vector<std::string>& pass_owners() const { return owners_; }
    const std::vector<PassPtr>& passes() const { return passes_; }
    // Records every pass: a barrier before a pass that touches a buffer written (or
    // writes one read) since the last barrier. With a timer, a timestamp pair around each
    // pass and a barrier before every pass, so that timed passes never overlap (their times
    // add up); without one (nullptr), only the barriers the hazards need: the frame as it
    // runs, for the measured whole-frame time.
    void record(PassContext& pc, gpu::Timer* timer);
    // Barriers the hazards needed in the last record() (for tests of the derivation; the
    // extra ones of a timed record are not counted).
    int barriers() const { return barriers_; }
    // The transients of `res` (Resources::mark_transient) that the compiled passes touch, each
    // with its first and last pass; fails where a transient's first pass does not make it from
    // nothing (reads it first, or reads and writes it without clearing it).
    std::vector<TransientUse> transient_uses(const Resources& res) const;
    // The effects whose passes the graph holds (the scene's, plus what they require).
    std::vector<std::unique_ptr<Effect>>& effects() { return effects_; }
    const std::vector<std::unique_ptr<Effect>>& effects() const { return effects_; }
    std::vector<std::string> effect_names() const;

private:
    std::vector<PassPtr> passes_;
    std::vector<std::string> owners_;
    std::vector<std::unique_ptr<Effect>> effects_;
    std::vector<std::string> dropped_;
    int barriers_ = 0;
};

struct GraphOptions {
    uint32_t alpha_degree = 2;  // 2 (quadratic, shipped) or 5
    bool every_vertex = false;  // the vertex list holds every vertex (RenderOptions::every_vertex)
    // Non-zero: the passes are handed to the graph in an order shuffled with this seed. The
    // frame must not change (tests: the order comes from the resources alone).
    uint32_t add_order_seed = 0;
};

// The passes the scene's effects and the method need, and nothing else. Throws for an
// effect this build does not implement. Effects are created and prepared by the renderer
// (prepare_effects) before the passes are built.
std::vector<std::unique_ptr<Effect>> create_scene_effects(const Scene& scene);
// `res` holds every prepared resource with its owner (shared producers: compile()).
PassGraph build_frame_graph(gpu::Context& ctx, const Scene& scene, VisibilityMethod& method, const GraphOptions& opt,
                            std::vector<std::unique_ptr<Effect>> effects, const Resources& res);

}  // namespace strandlab
