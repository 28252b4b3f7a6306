// baked-sh: the shipped method (the talk, "baked ray traced visibility"). Offline, Embree
// traces `rays` stratified directions from every hair vertex against all strands and the
// head mesh and counts fibre crossings n along each ray (a mesh hit counts
// `mesh_crossings`, a miss counts -miss_bias); n(direction) is projected onto clamped
// low-order real SH and stored per vertex (methods/baked_sh_file.h). Per frame, the pass
// `baked_sh_visibility` evaluates n in every light's direction and writes t^max(n,0).
//
// Parameter `frame` (methods/baked_sh_frame.h): "strand" (default) bakes each vertex's
// function in a frame that moves with its strand (the skinned root TBN, parallel-transported
// along the strand under simulation) and turns the light direction into the vertex's current
// frame at lookup, so the shadows follow skinning and simulation; "world" keeps world (= rest)
// space directions, whose shadows stay where the bake put them. A static scene's strand
// frame is the identity: both give the same bake and image there. The bake is of the
// unreduced groom: with LOD the kept strands still see the removed ones (see
// bake_baked_sh_prefix in methods/bake/baked_sh_bake.h to measure that).
#pragma once
#include <functional>

#include "methods/baked_sh_file.h"
#include "methods/baked_sh_frame.h"
#include "methods/visibility_method.h"

namespace strandlab {

// The bake's settings, validated from the method's parameters.
struct BakedShSettings {
    uint32_t rays = 64;
    uint32_t order = 2;
    // Default 6 crossings, chosen on the TRAINING scenes only (small, small-backlit,
    // training-long; never the evaluation suite): the per-vertex transmittance MAE against
    // exact visibility, averaged over them, was 0.166 at 6 against 0.171 at 4 and 0.169 at 8
    // (16 rays, order 2; results/training/README.md, experiments/configs/training.json).
    // Lower biases darken on average (-0.18 at 0), 6 leaks slightly (+0.046).
    float miss_bias = 6.f;
    float mesh_crossings = 8.f;
    uint64_t seed = 1;
    // Strand by default: on a static scene it is the world frame exactly (never worse), and
    // under motion it is the only one whose shadows move with the hair.
    BakedShFrame frame = BakedShFrame::Strand;
};
BakedShSettings baked_sh_settings(const nlohmann::json& params);

// Set by the offline side (methods/bake/baked_sh_bake.cpp) in the full binary and the
// offline tests: bakes in-process when no `file` is given. Unset in strandlab-rt.
using BakedShBaker = std::function<BakedSh(const Scene&, const SceneAssets&, const BakedShSettings&)>;
void set_baked_sh_baker(BakedShBaker baker);
bool has_baked_sh_baker();

class BakedShMethod : public VisibilityMethod {
public:
    std::string name() const override { return "baked-sh"; }
    std::string description() const override {
        return "shipped: offline Embree bake of fibre crossings per vertex as clamped low-order SH, miss rays biased";
    }
    std::vector<MethodParam> parameters() const override;
    bool provides_visibility() const override { return true; }
    void prepare(MethodSetup& setup) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;
    nlohmann::json report() const override;

    // The data the GPU uses (after prepare): for tests and experiments.
    const BakedSh& baked() const { return baked_; }

private:
    BakedSh baked_;
    std::string source_;     // file name or "in-process bake"
    StrandFrameTable frames_;  // frames_.flags == baked_.frame; the table only when it is not 0
    double offline_s_ = 0;   // this run: bake or load time
    uint64_t sh_bytes_ = 0, visibility_bytes_ = 0, frame_bytes_ = 0;
};

}  // namespace strandlab
