// skin: world positions from the current head triangles (shaders/stages/skin.comp.glsl).
#include "pipeline/stages/skin.h"
#include "shared/push_constants.h"

namespace strandlab {
namespace {
class SkinPass : public Pass {
public:
    SkinPass(gpu::Context& ctx, uint32_t vertices, bool from_sim)
        : Pass(ctx),
          // Without the simulation (spec constant 0 off) the strands are skinned from rest: sim_pos is not read.
          prog_(program("skin", {from_sim ? 1u : 0u},
                        from_sim ? std::vector<std::string>{} : std::vector<std::string>{"sim_pos"})),
          vertices_(vertices) {}
    std::string name() const override { return "skin"; }
    void record(PassContext& pc) override {
        shader::SkinPush push{vertices_, vertices_};  // the simulation's result is the second half of sim_pos
        dispatch_named(pc, prog_, push, gpu::groups_for(vertices_, prog_.local_size[0]));
    }

private:
    const gpu::Program& prog_;
    uint32_t vertices_;
};
}  // namespace
PassPtr make_skin_pass(gpu::Context& ctx, uint32_t vertices, bool from_simulation) {
    return std::make_unique<SkinPass>(ctx, vertices, from_simulation);
}
}  // namespace strandlab
