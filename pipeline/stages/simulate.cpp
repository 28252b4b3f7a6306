// simulate: the DFTL hair simulation, one invocation per strand, its substeps in global,
// workgroup or private memory (shaders/stages/simulate.glsl), the head SDF from a buffer or
// a 3D image.
#include <algorithm>

#include "pipeline/stages/simulate.h"

namespace strandlab {
namespace {

// Workgroup memory per simulated vertex: vec4 position and rest length, three floats of velocity.
constexpr uint32_t kBytesPerVertex = 28;
// The longest strand the private arrays hold (longer strands run in global memory).
constexpr uint32_t kPrivateCap = 256;

// Specialization {strands per group, vertices per lane, staged} (the gradient flag follows). Workgroup memory: 32
// strands a group (a warp), fewer when long strands would not fit the device's workgroup
// memory, global memory when even one strand does not. Private arrays: 64 a group, arrays
// of the longest strand's vertices.
std::vector<uint32_t> simulate_spec(const gpu::Context& ctx, uint32_t longest, SimState state) {
    const uint32_t limit = ctx.props.limits.maxComputeSharedMemorySize;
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
    SimulatePass(gpu::Context& ctx, uint32_t strands, bool writes_positions, uint32_t longest, SimState state,
                 bool sdf_image, bool sdf_gradient)
        : Pass(ctx), spec_(spec_with_gradient(simulate_spec(ctx, longest, state), sdf_gradient)),
          // Under skinning the simulation never writes `positions` (sim_params' flags.x is 0):
          // skin does, from sim_pos.
          prog_(program(sdf_image ? "simulate_sdf_image" : "simulate", spec_,
                        writes_positions ? std::vector<std::string>{} : std::vector<std::string>{"positions"})),
          strands_(strands) {}
    std::string name() const override { return "simulate"; }
    void record(PassContext& pc) override {
        // The local size is specialization constant 0.
        dispatch_named(pc, prog_, NoPush{}, gpu::groups_for(strands_, spec_[0]));
    }

private:
    std::vector<uint32_t> spec_;
    const gpu::Program& prog_;
    uint32_t strands_;
};
}  // namespace
PassPtr make_simulate_pass(gpu::Context& ctx, uint32_t strands, bool writes_positions, uint32_t longest,
                           SimState state, bool sdf_image, bool sdf_gradient) {
    return std::make_unique<SimulatePass>(ctx, strands, writes_positions, longest, state, sdf_image, sdf_gradient);
}
}  // namespace strandlab
