// An effect a scene can ask for (`effects` in the scene file: simulation, wind, skinning,
// lod, occlusion-culling, hat-culling, motion-vectors, skin-shadows). Each effect is one
// implementation of this interface, registered by name; the pass graph contains the passes
// of the effects the scene lists and nothing else ("simulate only the effects a scene calls
// for"). An effect may also act on the CPU side of a frame (LOD counts, animation).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/assets.h"
#include "pipeline/stages/pass.h"
#include "shared/gpu_types.h"

namespace strandlab {

struct EffectSetup {
    gpu::Context& gpu;
    Resources& res;
    const Scene& scene;
    const SceneAssets& assets;
    FrameSetup& setup;
};

// The CPU side of one frame: the model table about to be uploaded (slot order, far to near)
// and the frame constants; an effect may change them (e.g. LOD: vertex counts, radii).
struct FrameUpdate {
    float frame;
    const Scene& scene;
    const SceneAssets& assets;
    shader::FrameGpu& frame_gpu;
    std::vector<shader::ModelGpu>& models;
    std::vector<uint32_t>& model_groom;  // groom index of each slot
    FrameSetup& setup;
    nlohmann::json& report;               // merged into the render JSON under "effects"
};

class Effect {
public:
    virtual ~Effect() = default;
    virtual std::string name() const = 0;
    virtual std::string description() const = 0;  // one line, for `strandlab effects`
    // The scene sections whose keys are this effect's parameters (their tables:
    // pipeline/core/effect_params.h); `strandlab effects` lists them.
    virtual std::vector<std::string> sections() const { return {}; }
    // Effects this one needs (e.g. wind needs simulation); the graph adds them too.
    virtual std::vector<std::string> requires_effects() const { return {}; }
    // Effects whose passes (and frame updates) must come before this one's when both are
    // present (e.g. skinning after simulation); the graph orders them, whatever the scene's order.
    virtual std::vector<std::string> runs_after() const { return {}; }
    // Resources the effect's passes write for the caller (read back, not by another pass):
    // the graph keeps the passes that write them.
    virtual std::vector<std::string> frame_outputs() const { return {}; }
    // The most vertices this effect lets one frame draw (LOD's global cap), 0 for no bound.
    // The drawn-vertex buffers are sized to the smallest bound (Renderer::upload_static).
    virtual uint64_t drawn_vertex_bound(const Scene&, const SceneAssets&) const { return 0; }
    virtual void prepare(EffectSetup&) {}
    virtual void update_frame(FrameUpdate&) {}
    // The effect's passes. Where they run in the frame follows from the resources they read
    // and write (PassGraph::compile), not from the effect.
    virtual std::vector<PassPtr> passes(gpu::Context&) { return {}; }
};

using EffectFactory = std::function<std::unique_ptr<Effect>()>;
void register_effect(const std::string& name, EffectFactory f);
// nullptr if no implementation of that effect is registered.
std::unique_ptr<Effect> create_effect(const std::string& name);
std::vector<std::string> registered_effects();

}  // namespace strandlab
