// mesh_shade: mesh radiance (Lambert) and full-resolution depth (shaders/stages/mesh_shade.comp.glsl).
// With the skin-shadows effect (spec constant 0 on) it also reads `skin_shadow`; without it
// the program is specialised to the original shading, so the image is unchanged. With the
// shadow-maps effect (spec constant 1 on) it reads `shadow_frame`, `shadow_depth` and
// `shadow_receiver` (pipeline/effects/shadow_maps.h), likewise specialised away without it.
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class MeshShadePass : public Pass {
public:
    MeshShadePass(gpu::Context& ctx, bool skin_shadows, bool shadow_maps)
        : ctx_(ctx),
          skin_(skin_shadows),
          maps_(shadow_maps),
          prog_(gpu::create_program(ctx, "mesh_shade", {skin_shadows ? 1u : 0u, shadow_maps ? 1u : 0u})) {}
    ~MeshShadePass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "mesh_shade"; }
    std::vector<std::string> inputs() const override {
        std::vector<std::string> in{"frame", "mesh_positions", "mesh_normals", "mesh_albedo", "mesh_indices", "mesh_vis"};
        if (skin_) in.push_back("skin_shadow");
        if (maps_) in.insert(in.end(), {"shadow_frame", "shadow_depth", "shadow_receiver"});
        return in;
    }
    std::vector<std::string> outputs() const override { return {"mesh_color", "mesh_depth"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        // Without the effect the shadow binding is never read: mesh_vis (read-only) stands in.
        gpu::Buffer& shadow = skin_ ? r.get("skin_shadow") : r.get("mesh_vis");
        gpu::Buffer& smap = maps_ ? r.get("shadow_frame") : r.get("mesh_vis");
        gpu::Buffer& sdepth = maps_ ? r.get("shadow_depth") : r.get("mesh_vis");
        gpu::Buffer& srecv = maps_ ? r.get("shadow_receiver") : r.get("mesh_vis");
        gpu::dispatch(ctx_, pc.cmd, prog_,
                      {&r.get("frame"), &r.get("mesh_positions"), &r.get("mesh_normals"), &r.get("mesh_albedo"),
                       &r.get("mesh_indices"), &r.get("mesh_vis"), &r.get("mesh_color"), &r.get("mesh_depth"), &shadow,
                       &smap, &sdepth, &srecv},
                      gpu::groups_for(pc.setup.resolution.x, 8), gpu::groups_for(pc.setup.resolution.y, 8));
    }

private:
    gpu::Context& ctx_;
    bool skin_, maps_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_mesh_shade_pass(gpu::Context& ctx, bool skin_shadows, bool shadow_maps) {
    return std::make_unique<MeshShadePass>(ctx, skin_shadows, shadow_maps);
}
}  // namespace strandlab
