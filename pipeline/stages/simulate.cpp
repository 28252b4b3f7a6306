// simulate: the DFTL hair simulation, one invocation per strand (shaders/stages/simulate.comp.glsl).
#include "pipeline/effects/simulation.h"

namespace strandlab {
namespace {
class SimulatePass : public Pass {
public:
    SimulatePass(gpu::Context& ctx, uint32_t strands, bool writes_positions)
        : ctx_(ctx), prog_(gpu::create_program(ctx, "simulate")), strands_(strands), writes_(writes_positions) {}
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
                      gpu::groups_for(strands_, prog_.local_size[0]));
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
    uint32_t strands_;
    bool writes_;
};
}  // namespace
PassPtr make_simulate_pass(gpu::Context& ctx, uint32_t strands, bool writes_positions) {
    return std::make_unique<SimulatePass>(ctx, strands, writes_positions);
}
}  // namespace strandlab
