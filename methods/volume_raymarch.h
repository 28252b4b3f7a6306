// volume-raymarch: every frame, voxelize the hair into a density volume (the `density`
// pass, methods/density_volume.h) and march it from each vertex towards each shadow-casting
// light (the `volume_raymarch` pass): transmittance = t^tau, tau the optical depth (expected
// fibre crossings); the environment's directions beyond their first voxels from a far field
// marched once per frame from coarse cells (the `environment_far` pass). The talk: "estimate
// global scattering at runtime by raymarching the hair density volume". Hair only: the head
// mesh does not enter the volume, so it casts no shadow here.
//
// Parameters:
//   grid_resolution int  128  voxels along each groom's longest axis (2..256)
//   steps         int    32   samples per grid crossed; step = (exit - start) / steps, the
//                             exit being where the ray leaves the grid or reaches a point/spot light
//   environment_steps int 16  samples per grid towards the environment's 8 directions (0: steps)
//   step_growth   float  0.0  steps growing linearly away from the vertex (0 even; 1: the first
//                             shrinks to 0, the last is twice the mean), weighted by their lengths
//   environment_step_growth float 1.0  step_growth towards the environment's directions
//   environment_near float 2.0 with density_image: an environment ray marches this many voxels
//                             and reads the rest from a far field marched once per frame from
//                             coarse cells (methods/environment_far.h); 0: the whole ray
//   environment_near_steps int 2  even samples over the near part
//   environment_far_cell int 2  voxels per side of the far field's cells
//   environment_far_vertices float 0.5  a groom's far field is marched only in frames where it
//                             lists more vertices per cell than this (0: always)
//   environment_far_interpolation string transmittance  the cells hold T, or -ln T (optical-depth)
//   start_offset  float  0.0  voxels skipped from the vertex (0 was best on the training scenes)
//   density_image bool   true  sample a 3D image copy of the volume (`density_atlas`) with the
//                             texture unit's trilinear filter instead of 8 buffer reads per sample
//                             (a device that cannot hold it reads the buffer, with a warning)
//   merge_splat   bool   true  the splat adds overlapping deposits (a segment's steps, a strand's
//                             segments) before one atomic (the same density to the bit)
//   early_stop    bool   true  stop a march once its result rounds to 0 in 8 bits
//   share_directions bool true lights with the same shadow rays (one direction, or one
//                             position) march once
//   dump_vdb      string ""   write the density grids of the last frame to this OpenVDB file
//                             (full `strandlab` binary only)
#pragma once
#include "methods/density_volume.h"
#include "methods/environment_far.h"
#include "methods/visibility_method.h"

namespace strandlab {

class VolumeRaymarchMethod : public VisibilityMethod {
public:
    std::string name() const override { return "volume-raymarch"; }
    std::string description() const override {
        return "ray-march a per-frame hair density volume towards each light (hair only, no mesh shadows)";
    }
    ParamTable parameters() const override;
    bool provides_visibility() const override { return true; }
    void prepare(MethodSetup& s) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;
    // Also writes dump_vdb (once, from the last rendered frame) when it is set: the report
    // is taken after the frames, while the renderer's buffers are alive.
    nlohmann::json report() const override;

    const DensityVolume& volume() const { return volume_; }

private:
    DensityVolume volume_;
    gpu::Context* ctx_ = nullptr;
    Resources* res_ = nullptr;
    uint64_t visibility_bytes_ = 0;
    bool atlas_ = false;  // density_image asked for and the device can hold the atlas
    float cone_ = 0.f;    // environment_cone, 0 without the atlas
    uint32_t cone_model_ = 0;  // cone_model's DENSITY_CONE_*, mean without a cone
    float near_ = 0.f;         // environment_near, 0 without the atlas
    uint32_t far_cell_ = 2;    // environment_far_cell
    EnvironmentFar far_;       // with environment_near
    mutable std::string vdb_written_;
};

}  // namespace strandlab
