#include "methods/baked_sh_rebake.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "shared/push_constants.h"

namespace strandlab {

namespace {

class RebakePass : public Pass {
public:
    RebakePass(gpu::Context& ctx, const BakedSh& b, uint32_t budget, uint32_t vertices, bool local_frame)
        : Pass(ctx),
          vertices_(vertices),
          budget_(std::min(budget, vertices)),
          // Outside the strand's frame the frames are not read.
          prog_(program("baked_rebake_trace", {local_frame ? 1u : 0u},
                        local_frame ? std::vector<std::string>{} : std::vector<std::string>{"baked_sh_frames"})) {
        push_.vertices = vertices;
        push_.rays = b.rays;
        push_.order = b.order;
        push_.seed_lo = uint32_t(b.seed);
        push_.seed_hi = uint32_t(b.seed >> 32);
        push_.miss_bias = b.miss_bias;
        push_.mesh_crossings = b.mesh_crossings;
        push_.window1 = sh_window_factor(b.window, b.order, 1);
        push_.window2 = sh_window_factor(b.window, b.order, 2);
    }
    std::string name() const override { return "baked_sh_rebake"; }
    void record(PassContext& pc) override {
        if (budget_ == 0 || vertices_ == 0) return;
        shader::RebakeTracePush p = push_;
        p.first = next_;
        p.count = budget_;
        next_ = uint32_t((uint64_t(next_) + budget_) % vertices_);
        // Workgroups loop over the vertices beyond the device's dispatch limit.
        const uint32_t groups = std::min(budget_, pc.gpu.props.limits.maxComputeWorkGroupCount[0]);
        dispatch_named(pc, prog_, p, groups);
    }

private:
    uint32_t vertices_, budget_, next_ = 0;
    shader::RebakeTracePush push_{};
    const gpu::Program& prog_;
};

}  // namespace

PassPtr make_rebake_pass(gpu::Context& ctx, const BakedSh& b, uint32_t budget, uint32_t vertices, bool local_frame) {
    if (b.basis != shader::BAKED_BASIS_SH)
        fail("method 'baked-sh': rebake_budget re-bakes the sh basis only; this bake is {}",
             baked_basis_description(b));
    if (b.order < 1 || b.order > shader::BAKED_SH_MAX_ORDER || b.rays == 0)
        fail("method 'baked-sh': rebake_budget: the bake's order {} / rays {} cannot be re-baked", b.order, b.rays);
    return std::make_unique<RebakePass>(ctx, b, budget, vertices, local_frame);
}

}  // namespace strandlab
