// volume-raymarch's far field of the uniform environment (shaders/methods/environment_far.glsl):
// a per-frame pass `environment_far` that marches, from the centre of every cell (a cube of
// `cell` voxels) of every groom's grid, towards each of the environment's ENV_DIRECTIONS
// directions, and stores T (or -ln T: environment_far_interpolation) in the RGBA16F 3D image
// `environment_far`; the vertex pass then
// marches only the first voxels of an environment ray and reads the rest from there. The
// grids' cells stack along z, each grid as two slabs of four directions a slice of zeros apart
// (EnvironmentFarGridGpu, the table `environment_far_grids`).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "methods/visibility_method.h"
#include "shaders/methods/density_grid.h"

namespace strandlab {

// Each grid's cells and slab origin for cells of `cell` voxels a side (the layout alone), and
// the image extent that holds them.
std::vector<shader::EnvironmentFarGridGpu> environment_far_layout(const std::vector<shader::DensityGridGpu>& grids,
                                                                  uint32_t cell, VkExtent3D& extent);

class EnvironmentFar {
public:
    static constexpr VkFormat kFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
    static constexpr uint32_t kTexelBytes = 8;
    // Why this device cannot hold the image for `grids` (empty when it can).
    static std::string unsupported(const gpu::Context& ctx, const std::vector<shader::DensityGridGpu>& grids, uint32_t cell);
    // Creates the image and the table, after the density volume's prepare.
    void prepare(MethodSetup& s, const std::vector<shader::DensityGridGpu>& grids, uint32_t cell);
    // The pass: every grid's cells marched as the vertex pass marches the environment without a
    // far field (`steps` growing by `growth`, early_stop), from the density image, in frames where
    // the grid's groom lists more than `vertices_per_cell` vertices per cell (environment_far_active).
    // With optical_depth the cells hold -ln T (environment_far_value), else T.
    PassPtr make_pass(gpu::Context& ctx, uint32_t steps, float growth, bool early_stop, float vertices_per_cell,
                      bool optical_depth) const;
    uint64_t bytes() const { return uint64_t(extent_.width) * extent_.height * extent_.depth * kTexelBytes; }
    VkExtent3D extent() const { return extent_; }
    const std::vector<shader::EnvironmentFarGridGpu>& grids() const { return cells_; }

private:
    std::vector<shader::EnvironmentFarGridGpu> cells_;
    uint32_t cell_ = 2;
    VkExtent3D extent_{1, 1, 1};
};

}  // namespace strandlab
