// baked-sh: the shipped method (the talk, "baked ray traced visibility"). Offline, Embree
// traces `rays` stratified directions from every hair vertex against all strands and the
// head mesh and counts fibre crossings n along each ray (a mesh hit counts
// `mesh_crossings`, a miss counts -miss_bias); n(direction) is fitted to a small basis and
// stored per vertex (methods/baked_sh_file.h). Per frame, the pass `baked_sh_visibility`
// evaluates n in every light's direction and writes t^max(n,0).
//
// Parameter `basis` (shaders/methods/baked_basis.h; fits in methods/bake/baked_basis_fit.h;
// the talk's future work, "other spherical functions"):
//  - "sh" (default, the shipped method): real SH of `order` 1-3, 2 order^2 B per vertex;
//    `window` "hanning" or "lanczos" scales band l at projection (Sloan 2008) against the
//    ringing that clamping at 0 otherwise cuts;
//  - "sg": a constant plus `lobes` (1-16, default 8) spherical Gaussians of `sharpness`
//    (default 4) on fixed Fibonacci axes, continuous L2 fit, 2 (lobes + 1) B per vertex;
//  - "zonal": a Legendre series of `order` (1-8) terms in the cosine between the light and the
//    vertex's CURRENT tangent (root to tip), least-squares fit, 2 order B per vertex. It has
//    no azimuth: rotation invariant about the strand, it follows the hair under any motion
//    without a frame (`frame` is ignored), and cannot tell the head side from the outside.
// A parameter the chosen basis does not read must keep its default (else a clear error).
//
// Parameter `rebake_budget` (methods/baked_sh_rebake.h; the talk's future work, "dynamic
// recalculation"): vertices re-baked on the GPU per frame against the current segments,
// round-robin, the others keeping their last bake; 0 (default) is off and the method is
// exactly the shipped one. Basis sh only.
//
// Parameter `frame` (methods/baked_sh_frame.h; sh and sg): "strand" (default) bakes each vertex's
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
#include "methods/baked_sh_rebake_grid.h"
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
    // A transmittance floor (0 = off, the shipped method): a ray's value is capped at the
    // crossings n_sat = ln(floor) / ln(t_fibre) of its vertex's groom, past which t^n is below
    // the floor anyway (the exact-visibility reference stops its rays at 0.5/255 for the same
    // reason). Dense directions then no longer dominate the low-order fit, whose ringing the
    // miss bias otherwise has to hold back (see saturation_cap in methods/bake/baked_sh_bake.h).
    float saturate = 0.f;
    uint64_t seed = 1;
    // Strand by default: on a static scene it is the world frame exactly (never worse), and
    // under motion it is the only one whose shadows move with the hair.
    BakedShFrame frame = BakedShFrame::Strand;
    // The stored function's basis (shaders/methods/baked_basis.h): BAKED_BASIS_SH by default
    // (every result before bases existed), "window" for sh only, lobes/sharpness for sg only.
    uint32_t basis = shader::BAKED_BASIS_SH;
    uint32_t window = shader::BAKED_WINDOW_NONE;
    uint32_t lobes = 8;
    float sharpness = 4.f;
    // Off by default: with it off nothing of the method changes (the regression goldens).
    uint32_t rebake_budget = 0;
};
// The parameter table of baked-sh (the method's parameters(); the bake reads the same).
const ParamTable& baked_sh_params();
BakedShSettings baked_sh_settings(const nlohmann::json& params);
// The FRAME_* flags a bake with `s` uses in `scene`: baked_sh_frame_flags of s.frame, except
// zonal, which follows the current tangent and so is always 0 (world).
uint32_t baked_sh_bake_frame(const Scene& scene, const BakedShSettings& s);
// The BakedSh basis fields a bake with `s` writes (order 0 and lobes/sharpness for sg).
void set_baked_basis(BakedSh& b, const BakedShSettings& s);
// Whether b's basis is the one `s` asks for.
bool same_baked_basis(const BakedSh& b, const BakedShSettings& s);

// The offline side's in-process bake (OfflineServices::baked_sh_baker, from
// methods/bake/baked_sh_bake.cpp): used when no `file` is given. Unset in strandlab-rt.
using BakedShBaker = std::function<BakedSh(const Scene&, const SceneAssets&, const BakedShSettings&)>;
// The capability key of baked-sh's offline bake (OfflineServices::bakes, `strandlab bake`).
inline constexpr const char* kBakedVisibilityBake = "per-vertex crossings";

class BakedShMethod : public VisibilityMethod {
public:
    std::string name() const override { return "baked-sh"; }
    std::string description() const override {
        return "shipped: offline Embree bake of fibre crossings per vertex, stored as clamped low-order SH (the shipped basis; also windowed SH, spherical Gaussians or zonal), miss rays biased";
    }
    ParamTable parameters() const override;
    bool provides_visibility() const override { return true; }
    void prepare(MethodSetup& setup) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;
    nlohmann::json report() const override;
    std::string offline_bake() const override { return kBakedVisibilityBake; }

    // The data the GPU uses (after prepare): for tests and experiments.
    const BakedSh& baked() const { return baked_; }

private:
    BakedSh baked_;
    std::string source_;     // file name or "in-process bake"
    StrandFrameTable frames_;  // frames_.flags == baked_.frame; the table only when it is not 0
    double offline_s_ = 0;   // this run: bake or load time
    uint64_t sh_bytes_ = 0, visibility_bytes_ = 0, frame_bytes_ = 0, rebake_bytes_ = 0;
    uint32_t rebake_budget_ = 0;  // clamped to the vertex count
    RebakeGridSizes rebake_grid_;
};

}  // namespace strandlab
