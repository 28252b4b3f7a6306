// The `simulation` effect: DFTL hair simulation (Mueller et al. 2012) of every strand and
// particle in head space, before skinning (only the rigid head joint enters: its motion is a
// change of frame under the hair), with gravity, wind (the `wind` effect) and collisions
// against the head's SDF. Pass `simulate` (BeforeTransform) writes the state `sim_pos`/
// `sim_vel` (two halves: [0, n) the state committed at the previous frame, [n, 2n) this
// frame's result) and, without skinning, `positions`; pass `density` (AfterTransform, the
// shared methods/density_volume) the voxel density grid, unless the visibility method builds
// the same grid itself.
#pragma once
#include <memory>

#include "methods/density_volume.h"
#include "pipeline/core/sdf_grid.h"
#include "pipeline/effect.h"
#include "pipeline/stages/simulate.h"

namespace strandlab {

class SimulationEffect : public Effect {
public:
    std::string name() const override { return "simulation"; }
    std::string description() const override {
        return "DFTL hair simulation with gravity and collisions against the head's SDF";
    }
    std::vector<std::string> sections() const override { return {"simulation"}; }
    void prepare(EffectSetup& s) override;
    void update_frame(FrameUpdate& f) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;

    const DenseSdf& sdf() const { return sdf_; }
    bool sdf_image_half() const { return sdf_half_; }  // the SDF sampled from a 16-bit image, as run
    SimState state() const { return state_; }  // as run (a device without the wavefront's subgroup operations falls back)

private:
    gpu::Context* gpu_ = nullptr;
    Resources* res_ = nullptr;
    const Scene* scene_ = nullptr;
    int collision_mesh_ = -1;
    uint32_t strands_ = 0, vertices_ = 0;
    uint32_t longest_strand_ = 0;  // vertices of the longest simulated strand
    SimState state_ = SimState::Global;
    bool sdf_image_ = false;
    bool sdf_gradient_ = false;  // the SDF's voxels hold (distance, gradient)
    bool sdf_half_ = false;      // the SDF's image holds 16-bit floats
    bool skinning_ = false;
    DenseSdf sdf_;
    std::unique_ptr<DensityVolume> density_;
    std::vector<float> reach_;        // per groom: the longest strand (bounds padding)
    bool started_ = false;
    float last_frame_ = 0.f;
    glm::mat4 joint_last_{1.f}, joint_committed_{1.f};
    nlohmann::json info_;
};

}  // namespace strandlab
