// skin: world positions from the current head triangles (shaders/stages/skin.comp.glsl).
#include "pipeline/stages/skin.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class SkinPass : public Pass {
public:
    SkinPass(gpu::Context& ctx, uint32_t vertices, bool from_sim)
        : ctx_(ctx), prog_(gpu::create_program(ctx, "skin", {from_sim ? 1u : 0u})), vertices_(vertices), from_sim_(from_sim) {}
    ~SkinPass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "skin"; }
    std::vector<std::string> inputs() const override {
        std::vector<std::string> in{"skin_roots", "skin_vertex_strand", "skin_local", "mesh_positions",
                                    "mesh_rest_positions", "mesh_indices"};
        if (from_sim_) in.push_back("sim_pos");
        return in;
    }
    std::vector<std::string> outputs() const override { return {"positions"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        shader::SkinPush push{vertices_, vertices_};  // the simulation's result is the second half of sim_pos
        gpu::dispatch_push(ctx_, pc.cmd, prog_,
                           {&r.get("skin_roots"), &r.get("skin_vertex_strand"), &r.get("skin_local"),
                            &r.get("mesh_positions"), &r.get("mesh_rest_positions"), &r.get("mesh_indices"),
                            &r.get(from_sim_ ? "sim_pos" : "skin_local"), &r.get("positions")},
                           push, gpu::groups_for(vertices_, prog_.local_size[0]));
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
    uint32_t vertices_;
    bool from_sim_;
};
}  // namespace
PassPtr make_skin_pass(gpu::Context& ctx, uint32_t vertices, bool from_simulation) {
    return std::make_unique<SkinPass>(ctx, vertices, from_simulation);
}
}  // namespace strandlab
