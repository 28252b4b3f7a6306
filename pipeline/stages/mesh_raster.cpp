// mesh_raster: the meshes (head, body) into a 64-bit visibility buffer; they are the
// hair's occluder and background (shaders/stages/mesh_raster.comp.glsl).
#include <algorithm>

#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class MeshRasterPass : public Pass {
public:
    explicit MeshRasterPass(gpu::Context& ctx) : Pass(ctx), prog_(program("mesh_raster")) {}
    std::string name() const override { return "mesh_raster"; }
    void record(PassContext& pc) override {
        if (pc.setup.triangle_count == 0) return;
        // One workgroup per triangle (mesh_raster.comp.glsl), rows of 65535 groups.
        const uint32_t n = pc.setup.triangle_count, gx = std::min<uint32_t>(n, 65535u);
        dispatch_named(pc, prog_, NoPush{}, gx, (n + gx - 1) / gx);
    }

private:
    const gpu::Program& prog_;
};
}  // namespace
PassPtr make_mesh_raster_pass(gpu::Context& ctx) { return std::make_unique<MeshRasterPass>(ctx); }
}  // namespace strandlab
