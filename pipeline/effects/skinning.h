// The `skinning` effect: roots bound at import to the closest triangle of their parent mesh
// (pipeline/core/skin_binding: triangle, barycentrics, octahedral normal + tangent, per mesh
// LOD; the meshes here have one LOD), strands stored in the root frame. Each frame the head
// is animated on the CPU (pipeline/core/animation: rigid joint + neck bend) and uploaded as
// `mesh_positions`/`mesh_normals`; pass `skin` (BeforeTransform, after `simulate`) rebuilds
// the world `positions` from the current triangles - from the rest pose, or from the
// simulation's head-space result.
#pragma once
#include "pipeline/core/skin_binding.h"
#include "pipeline/effect.h"
#include "pipeline/stages/skin.h"

namespace strandlab {

class SkinningEffect : public Effect {
public:
    std::string name() const override { return "skinning"; }
    std::string description() const override {
        return "strands follow the animated head: roots bound to its triangles, stored in the root frame";
    }
    std::vector<std::string> runs_after() const override { return {"simulation"}; }
    void prepare(EffectSetup& s) override;
    void update_frame(FrameUpdate& f) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;

    const std::vector<SkinBinding>& bindings() const { return bindings_; }  // per groom

private:
    gpu::Context* gpu_ = nullptr;
    Resources* res_ = nullptr;
    const SceneAssets* assets_ = nullptr;
    uint32_t vertices_ = 0;
    bool from_simulation_ = false;
    std::vector<SkinBinding> bindings_;
    std::vector<int> groom_mesh_;
    nlohmann::json info_;
};

}  // namespace strandlab
