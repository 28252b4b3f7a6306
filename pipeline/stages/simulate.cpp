// simulate: the DFTL hair simulation, one invocation per strand, its substeps in workgroup
// memory when the longest strand fits (shaders/stages/simulate.comp.glsl).
#include <algorithm>

#include "pipeline/stages/simulate.h"

namespace strandlab {
namespace {

// Workgroup memory per simulated vertex: vec4 position and rest length, three floats of velocity.
constexpr uint32_t kBytesPerVertex = 28;

// Specialization {strands per group, vertices per lane, staged}: 32 strands a group (a
// warp), fewer when long strands would not fit the device's workgroup memory, global memory
// when even one strand does not.
std::vector<uint32_t> simulate_spec(const gpu::Context& ctx, uint32_t longest, bool workgroup_memory) {
    const uint32_t limit = ctx.props.limits.maxComputeSharedMemorySize;
    if (!workgroup_memory || longest == 0 || uint64_t(longest) * kBytesPerVertex > limit) return {64u, 1u, 0u};
    uint32_t lanes = 32;
    while (uint64_t(lanes) * longest * kBytesPerVertex > limit) lanes /= 2;  // ends at 1 at the latest
    return {lanes, longest, 1u};
}

class SimulatePass : public Pass {
public:
    SimulatePass(gpu::Context& ctx, uint32_t strands, bool writes_positions, uint32_t longest, bool workgroup_memory)
        : ctx_(ctx), spec_(simulate_spec(ctx, longest, workgroup_memory)),
          prog_(gpu::create_program(ctx, "simulate", spec_)), strands_(strands), writes_(writes_positions) {}
    ~SimulatePass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "simulate"; }
    std::vector<std::string> inputs() const override {
        return {"sim_params", "sim_ranges", "sim_rest", "head_sdf", "sim_pos", "sim_vel"};
    }
    std::vector<std::string> outputs() const override {
        if (writes_) return {"sim_pos", "sim_vel", "positions"};
        return {"sim_pos", "sim_vel"};
    }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        gpu::dispatch(ctx_, pc.cmd, prog_,
                      {&r.get("sim_params"), &r.get("sim_ranges"), &r.get("sim_rest"), &r.get("head_sdf"),
                       &r.get("sim_pos"), &r.get("sim_vel"), &r.get("positions")},
                      gpu::groups_for(strands_, spec_[0]));  // the local size is specialization constant 0
    }

private:
    gpu::Context& ctx_;
    std::vector<uint32_t> spec_;
    gpu::Program prog_;
    uint32_t strands_;
    bool writes_;
};
}  // namespace
PassPtr make_simulate_pass(gpu::Context& ctx, uint32_t strands, bool writes_positions, uint32_t longest,
                           bool workgroup_memory) {
    return std::make_unique<SimulatePass>(ctx, strands, writes_positions, longest, workgroup_memory);
}
}  // namespace strandlab
