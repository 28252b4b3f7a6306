// probes: every frame, voxelize the hair into the density volume (the `density` pass,
// methods/density_volume.h), trace `rays` stochastic directions from a visibility probe
// every `spacing` vertices of each strand through it and encode each probe's spherical
// visibility function in a low-order basis (`probes_trace`), then per vertex interpolate
// the two nearest probes of its strand and evaluate the basis towards each shadow-casting
// light (`probes_lookup`). The talk: "a fixed amount of ray traces stochastically to get a
// spherical visibility function for each shading point and encode it into spherical
// harmonic or spherical gaussian ... one probe per four vertices ... one lookup to solve
// visibility no matter how many lights". Hair only: the head mesh does not enter the
// volume. A probe stores visibility at infinity per direction: point and spot lights use
// their direction only (a light inside the groom is shadowed as if far away).
//
// Parameters:
//   spacing         int    4     a probe every N vertices of a strand (and at its last vertex)
//   rays            int    32    stochastic traces per probe (1..1024)
//   basis           string sh2   sh2 (4 coefficients), sh3 (9), sg (a constant + 8 spherical
//                                Gaussians on a Fibonacci sphere, 9; L2 least-squares fit)
//   sharpness       float  4.0   lambda of the sg lobes exp(lambda (mu.w - 1)) (0.5..64)
//   grid_resolution int    128   voxels along each groom's longest axis (2..256)
//   steps           int    24    samples per grid a ray crosses (1..1024)
//   step_growth     float  1.0   steps growing away from the probe (as volume-raymarch's)
//   start_offset    float  0.0   voxels skipped from the probe (0 was best on the training scenes)
//   seed            int    1     seeds the per-probe rotations and jitter (the same every frame)
//   trace_lanes     int    8     lanes of a subgroup sharing a probe's rays (a power of two; speed only)
//   merge_splat     bool   true  as volume-raymarch: fewer atomics in the density splat, the same bits
//   listed          bool   true  trace only the probes the vertex list's vertices look up
//                                (probes_mark raises them, probes_list compacts them)
//   trace_row_groups int  65535 with listed: groups a row of the trace's indirect dispatch
// Bases, ray set and projection: shaders/methods/probes_basis.h.
#pragma once
#include <array>

#include "methods/density_volume.h"
#include "methods/visibility_method.h"
#include "shaders/methods/probes_basis.h"

namespace strandlab {

// The basis of a name ("sh2", "sh3", "sg"); throws with the known names otherwise.
uint32_t probes_basis_from_name(const std::string& name);
// Inverse of the Gram matrix of the sg basis (9x9, row-major): constant, then the 8 lobes.
std::array<float, 81> probes_sg_gram_inverse(float sharpness);

// CPU twin of the trace shader's encoding: coefficients of `values` seen in `dirs` (unit).
std::vector<float> probes_project(uint32_t basis, float sharpness, const std::vector<glm::vec3>& dirs,
                                  const std::vector<float>& values);
// Clamped reconstruction in direction d (the lookup shader's evaluation).
float probes_reconstruct(uint32_t basis, float sharpness, const std::vector<float>& coeffs, glm::vec3 d);

// Probes of strands: probe_vertex[k] is the global vertex of probe k (strands in order, a
// probe every `spacing` vertices plus the strand's last vertex); vertex_probe[v] is the
// probe at or before vertex v on its strand.
struct ProbeLayout {
    std::vector<uint32_t> probe_vertex, vertex_probe;
};
ProbeLayout probes_layout(const std::vector<const Groom*>& grooms, const std::vector<uint32_t>& first_vertex,
                          uint32_t spacing);

class ProbesMethod : public VisibilityMethod {
public:
    std::string name() const override { return "probes"; }
    std::string description() const override {
        return "stochastic traces through a per-frame density volume into visibility probes (SH or SG), one "
               "lookup for all lights (hair only)";
    }
    ParamTable parameters() const override;
    bool provides_visibility() const override { return true; }
    void prepare(MethodSetup& s) override;
    std::vector<PassPtr> passes(gpu::Context& ctx) override;
    nlohmann::json report() const override;

    const DensityVolume& volume() const { return volume_; }
    uint32_t probe_count() const { return probe_count_; }
    uint32_t coeff_count() const { return shader::probes_coeff_count(basis_); }

private:
    DensityVolume volume_;
    uint32_t basis_ = shader::PROBES_SH2, probe_count_ = 0, lanes_ = 8;  // lanes_: trace_lanes
    std::vector<uint32_t> probe_vertex_;  // each probe's vertex, ascending (probes_layout)
    uint64_t vertex_count_ = 0, visibility_bytes_ = 0;
    bool atlas_ = false;  // the trace samples the density_atlas image (density_image)
    float cone_ = 0.f;    // `cone`, 0 without the atlas
    uint32_t cone_model_ = 0;  // cone_model's DENSITY_CONE_*, mean without a cone
    bool listed_ = false;  // the trace runs on probe_list (probes_mark, probes_list): `listed`
};

}  // namespace strandlab
