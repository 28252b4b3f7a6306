// mesh_raster: the meshes (head, body) into a 64-bit visibility buffer; they are the
// hair's occluder and background (shaders/stages/mesh_raster.comp.glsl).
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class MeshRasterPass : public Pass {
public:
    explicit MeshRasterPass(gpu::Context& ctx) : ctx_(ctx), prog_(gpu::create_program(ctx, "mesh_raster")) {}
    ~MeshRasterPass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "mesh_raster"; }
    std::vector<std::string> inputs() const override { return {"frame", "mesh_positions", "mesh_indices"}; }
    std::vector<std::string> outputs() const override { return {"mesh_vis"}; }
    void record(PassContext& pc) override {
        if (pc.setup.triangle_count == 0) return;
        gpu::dispatch(ctx_, pc.cmd, prog_,
                      {&pc.res.get("frame"), &pc.res.get("mesh_positions"), &pc.res.get("mesh_indices"), &pc.res.get("mesh_vis")},
                      gpu::groups_for(pc.setup.triangle_count, prog_.local_size[0]));
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_mesh_raster_pass(gpu::Context& ctx) { return std::make_unique<MeshRasterPass>(ctx); }
}  // namespace strandlab
