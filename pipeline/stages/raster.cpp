// raster: the software conservative rasterizer into the visibility atlas
// (shaders/stages/raster.comp.glsl; CPU twin in cpu_raster.cpp).
#include "pipeline/stages/stages.h"

namespace strandlab {
namespace {
class RasterPass : public Pass {
public:
    explicit RasterPass(gpu::Context& ctx) : ctx_(ctx), prog_(gpu::create_program(ctx, "raster")) {}
    ~RasterPass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "raster"; }
    std::vector<std::string> inputs() const override {
        return {"frame", "models", "clip_vertices", "vertex_flags", "mesh_depth"};
    }
    std::vector<std::string> outputs() const override { return {"atlas"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m) {
            struct { uint32_t model, atlas_pixels; } push{m, pc.setup.atlas_pixels};
            gpu::dispatch_push(ctx_, pc.cmd, prog_,
                          {&r.get("frame"), &r.get("models"), &r.get("clip_vertices"), &r.get("vertex_flags"),
                           &r.get("mesh_depth"), &r.get("atlas")},
                          push, gpu::groups_for(pc.setup.models[m].vertex_count, prog_.local_size[0]));
        }
    }

private:
    gpu::Context& ctx_;
    gpu::Program prog_;
};
}  // namespace
PassPtr make_raster_pass(gpu::Context& ctx) { return std::make_unique<RasterPass>(ctx); }
}  // namespace strandlab
