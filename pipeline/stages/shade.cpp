// shade: per-vertex Marschner shading with the back end's light visibility
// (shaders/stages/shade.comp.glsl).
#include "pipeline/stages/stages.h"
#include "pipeline/stages/vertex_list.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class ShadePass : public Pass {
public:
    ShadePass(gpu::Context& ctx, bool vis)
        : ctx_(ctx), vis_(vis), prog_(gpu::create_program(ctx, "shade", {vis ? 1u : 0u})) {}
    ~ShadePass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "shade"; }
    std::vector<std::string> inputs() const override {
        std::vector<std::string> in{"frame", "models", "positions", "vertex_flags", "dual_scattering"};
        if (vis_) in.push_back("light_visibility");
        add_vertex_list_inputs(in);
        return in;
    }
    std::vector<std::string> outputs() const override { return {"shaded"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            dispatch_listed(pc, prog_,
                            {&r.get("frame"), &r.get("models"), &r.get("positions"), &r.get("vertex_flags"),
                             &r.get("light_visibility"), &r.get("shaded"), &r.get("dual_scattering")},
                            shader::ModelPush{m}, m);
    }

private:
    gpu::Context& ctx_;
    bool vis_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_shade_pass(gpu::Context& ctx, bool use_visibility) { return std::make_unique<ShadePass>(ctx, use_visibility); }
}  // namespace strandlab
