#include "methods/environment_far.h"

#include <algorithm>
#include <bit>

#include <fmt/format.h>

#include "pipeline/core/error.h"
#include "shared/gpu_types.h"
#include "shared/push_constants.h"

namespace strandlab {

using shader::EnvironmentFarGridGpu;

std::vector<EnvironmentFarGridGpu> environment_far_layout(const std::vector<shader::DensityGridGpu>& grids, uint32_t cell,
                                                          VkExtent3D& extent) {
    if (cell == 0) fail("internal: environment far field with cells of 0 voxels");
    std::vector<EnvironmentFarGridGpu> out;
    extent = {1, 1, 0};
    for (const auto& g : grids) {
        EnvironmentFarGridGpu f{};
        const glm::uvec3 cells = (glm::uvec3(g.dims_offset) + cell - 1u) / cell;  // the whole grid covered
        if (!out.empty()) extent.depth += 1;  // a slice of zeros after the previous grid
        f.cells_z = glm::uvec4(cells, extent.depth);
        extent.width = std::max(extent.width, cells.x);
        extent.height = std::max(extent.height, cells.y);
        static_assert(shader::ENV_DIRECTIONS % 4 == 0, "four directions a texel");
        extent.depth += (shader::ENV_DIRECTIONS / 4) * (cells.z + 1) - 1;  // the slabs, a slice of zeros apart
        out.push_back(f);
    }
    extent.depth = std::max(extent.depth, 1u);
    return out;
}

std::string EnvironmentFar::unsupported(const gpu::Context& ctx, const std::vector<shader::DensityGridGpu>& grids,
                                        uint32_t cell) {
    VkExtent3D e;
    environment_far_layout(grids, cell, e);
    const std::string why = gpu::image3d_unsupported(ctx, e, kFormat);
    return why.empty() ? why : fmt::format("the environment's far field of {} grids in one 3D image of {}", grids.size(), why);
}

void EnvironmentFar::prepare(MethodSetup& s, const std::vector<shader::DensityGridGpu>& grids, uint32_t cell) {
    cell_ = cell;
    cells_ = environment_far_layout(grids, cell, extent_);
    s.res.create_image3d("environment_far", extent_, kFormat, kTexelBytes);
    auto& table = s.res.create("environment_far_grids", std::max<size_t>(cells_.size(), 1) * sizeof(EnvironmentFarGridGpu));
    if (!cells_.empty()) gpu::upload(s.gpu, table, cells_);
}

namespace {
class EnvironmentFarPass : public Pass {
public:
    EnvironmentFarPass(gpu::Context& ctx, std::vector<EnvironmentFarGridGpu> cells, uint32_t cell, uint32_t steps,
                       float growth, bool early_stop, float vertices_per_cell, bool optical_depth)
        : Pass(ctx), cells_(std::move(cells)),
          prog_(program("volume_raymarch_environment_far",
                        {steps, std::bit_cast<uint32_t>(growth), uint32_t(early_stop), cell,
                         std::bit_cast<uint32_t>(vertices_per_cell), uint32_t(optical_depth)})) {}
    std::string name() const override { return "environment_far"; }
    void record(PassContext& pc) override {
        for (uint32_t g = 0; g < cells_.size(); ++g) {
            const glm::uvec4 c = cells_[g].cells_z;
            dispatch_named(pc, prog_, shader::DensityResolvePush{g}, gpu::groups_for(c.x, prog_.local_size[0]),
                           gpu::groups_for(c.y, prog_.local_size[1]), gpu::groups_for(c.z, prog_.local_size[2]));
        }
    }

private:
    std::vector<EnvironmentFarGridGpu> cells_;
    const gpu::Program& prog_;
};
}  // namespace

PassPtr EnvironmentFar::make_pass(gpu::Context& ctx, uint32_t steps, float growth, bool early_stop,
                                  float vertices_per_cell, bool optical_depth) const {
    return std::make_unique<EnvironmentFarPass>(ctx, cells_, cell_, steps, growth, early_stop, vertices_per_cell,
                                                optical_depth);
}

}  // namespace strandlab
