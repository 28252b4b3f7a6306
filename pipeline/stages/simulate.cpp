// simulate: the DFTL hair simulation, one invocation per strand with its substeps in global,
// workgroup or private memory, or a wavefront of lanes a strand, one substep each
// (shaders/stages/simulate.glsl, simulate_wavefront.glsl); the head SDF from a buffer or a
// 3D image, with or without its gradient.
#include "pipeline/stages/simulate.h"

#include <algorithm>

#include "pipeline/core/error.h"

namespace strandlab {
namespace {

// Workgroup memory per simulated vertex: vec4 position and rest length, three floats of velocity.
constexpr uint32_t kBytesPerVertex = 28;
// The longest strand the private arrays hold (longer strands run in global memory).
constexpr uint32_t kPrivateCap = 256;
// The wavefront's lanes a strand at most (lavapipe's subgroups have 8 lanes); more substeps
// run in rounds.
constexpr uint32_t kWavefrontLanes = 8;
constexpr uint32_t kWavefrontGroup = 64;
constexpr VkSubgroupFeatureFlags kWavefrontOps =
    VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT | VK_SUBGROUP_FEATURE_SHUFFLE_RELATIVE_BIT;

}  // namespace

std::string wavefront_unsupported(const gpu::Context& ctx) {
    if ((ctx.subgroup_ops & kWavefrontOps) != kWavefrontOps) return "the device lacks subgroup arithmetic or relative shuffles";
    if (ctx.subgroup_size == 0 || ctx.subgroup_size > kWavefrontGroup || kWavefrontGroup % ctx.subgroup_size != 0)
        return fmt::format("its subgroup size {} does not divide the {}-lane workgroup", ctx.subgroup_size, kWavefrontGroup);
    return {};
}

namespace {
// Lanes a strand: the largest power of two within the substeps, kWavefrontLanes, the subgroup
// and `most` (simulation.wavefront_lanes; 0: no further bound).
uint32_t wavefront_lanes(const gpu::Context& ctx, uint32_t substeps, uint32_t most) {
    uint32_t lanes = 1;
    const uint32_t cap = std::min({substeps, kWavefrontLanes, ctx.subgroup_size, most ? most : kWavefrontLanes});
    while (lanes * 2 <= cap) lanes *= 2;
    return lanes;
}

// Specialization {strands per group (lanes per group for the wavefront), vertices per lane
// (lanes a strand), staged}; the gradient flag follows. Workgroup memory: 32 strands a group
// (a warp), fewer when long strands would not fit the device's workgroup memory, global
// memory when even one strand does not. Private arrays: 64 a group, arrays of the longest
// strand's vertices.
std::vector<uint32_t> simulate_spec(const gpu::Context& ctx, uint32_t longest, SimState state, uint32_t substeps,
                                    uint32_t most_lanes) {
    const uint32_t limit = ctx.props.limits.maxComputeSharedMemorySize;
    if (state == SimState::Wavefront) {
        if (const std::string why = wavefront_unsupported(ctx); !why.empty()) fail("simulation: state wavefront: {}", why);
        return {kWavefrontGroup, wavefront_lanes(ctx, substeps, most_lanes), 3u};
    }
    if (state == SimState::Private && longest > 0 && longest <= kPrivateCap) return {64u, longest, 2u};
    if (state != SimState::Workgroup || longest == 0 || uint64_t(longest) * kBytesPerVertex > limit)
        return {64u, 1u, 0u};
    uint32_t lanes = 32;
    while (uint64_t(lanes) * longest * kBytesPerVertex > limit) lanes /= 2;  // ends at 1 at the latest
    return {lanes, longest, 1u};
}

std::vector<uint32_t> spec_with_gradient(std::vector<uint32_t> spec, bool sdf_gradient) {
    spec.push_back(sdf_gradient ? 1u : 0u);
    return spec;
}

class SimulatePass : public Pass {
public:
    SimulatePass(gpu::Context& ctx, const SimulateSetup& s)
        : Pass(ctx), spec_(spec_with_gradient(simulate_spec(ctx, s.longest, s.state, s.substeps, s.wavefront_lanes), s.sdf_gradient)),
          // Under skinning the simulation never writes `positions` (sim_params' flags.x is 0):
          // skin does, from sim_pos.
          prog_(program(s.sdf_image ? "simulate_sdf_image" : "simulate", spec_,
                        s.writes_positions ? std::vector<std::string>{} : std::vector<std::string>{"positions"})),
          strands_(s.strands) {}
    std::string name() const override { return "simulate"; }
    void record(PassContext& pc) override {
        // The local size is specialization constant 0; the wavefront runs spec_[1] lanes a strand.
        const uint64_t lanes = spec_[2] == 3u ? uint64_t(strands_) * spec_[1] : strands_;
        dispatch_named(pc, prog_, NoPush{}, gpu::groups_for(lanes, spec_[0]));
    }

private:
    std::vector<uint32_t> spec_;
    const gpu::Program& prog_;
    uint32_t strands_;
};
}  // namespace
PassPtr make_simulate_pass(gpu::Context& ctx, const SimulateSetup& setup) {
    return std::make_unique<SimulatePass>(ctx, setup);
}
}  // namespace strandlab
