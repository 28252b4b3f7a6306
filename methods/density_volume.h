// The hair density volume: a per-frame pass `density` that voxelizes the CURRENT strand
// positions of every groom into its own grid, for the volume ray-march, the probes and the
// hair shadows on skin. Layout and units: shaders/methods/density_grid.h (integrating the
// density along a ray gives the expected number of fibre crossings). Hair only: meshes
// (the head) do not enter the volume.
//
// Grid of a groom: its world bounds (the ModelGpu bounds_lo/hi) padded by one voxel on
// each side; the longest axis gets `resolution` voxels, the others proportionally (cubic
// voxels). One grid per groom (each at its own resolution), concatenated in `density`.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "methods/visibility_method.h"
#include "pipeline/core/params.h"
#include "pipeline/core/voxel_grid.h"
#include "shaders/methods/density_grid.h"

namespace strandlab {

// The grid of one groom's bounds at `resolution` (2..DENSITY_MAX_RESOLUTION, else throws).
shader::DensityGridGpu density_grid_layout(const Bounds& bounds, uint32_t resolution, uint32_t first_voxel);

// Writes the volume's grids to an OpenVDB file: OfflineServices::vdb_writer (the full
// `strandlab` binary), empty in `strandlab-rt`.
using DensityVdbWriter = std::function<void(const std::filesystem::path&, const std::vector<VoxelGrid>&)>;

class DensityVolume {
public:
    // Lays out one grid per groom and creates the buffers `density` (float per voxel) and
    // `density_grids` (DensityGridGpu per groom). Throws for a resolution outside
    // 2..256 or a volume larger than the device's largest storage buffer.
    // With a `cone` (a method's cone parameter, > 0) the atlas (create_atlas) gets
    // kConeMipLevels levels, which a cone reads down to 1/16 of the grid's resolution: its
    // grids sit at z origins that are multiples of 16, a coarsest texel of zeros apart, so no
    // level mixes two grooms. With a `cone_model` that reads the variance (DENSITY_CONE_GAMMA,
    // DENSITY_CONE_TWO_POINT) the atlas holds a second channel, density squared, whose levels
    // give the density's variance across a cone.
    void prepare(MethodSetup& s, uint32_t resolution, float cone = 0.f, uint32_t cone_model = shader::DENSITY_CONE_MEAN);
    static constexpr uint32_t kConeMipLevels = 5;
    // The per-frame pass `density`: clear, splat every segment, resolve to float. With
    // merge_splat the overlapping deposits of a segment's steps, and of a strand's consecutive
    // segments, are added before their atomic (the same bits, fewer atomics:
    // shaders/methods/density_splat.comp.glsl).
    PassPtr make_pass(gpu::Context& ctx, bool merge_splat = true) const;
    // The 3D image `density_atlas` that holds every grid at its atlas_origin (density x voxel
    // size, crossings per voxel length: in range at any scene scale), for the texture unit's
    // trilinear filter: R32_SFLOAT, or R16_SFLOAT with `half` (clamped to its largest, 65504);
    // after prepare(). Throws (naming the reason) where atlas_unsupported gives one.
    void create_atlas(MethodSetup& s, bool half = false);
    // Why this device cannot hold the atlas (no linear filter for the format, or the stack
    // exceeds maxImageDimension3D); empty when it can. After prepare().
    std::string atlas_unsupported(const gpu::Context& ctx, bool half = false) const;
    // A method's `density_image` and `density_half` parameters: creates the atlas when
    // `wanted` and this device can hold it; otherwise warns (naming `method` and the reason)
    // and returns false, and the method reads the buffer. After prepare().
    bool use_atlas(MethodSetup& s, bool wanted, const std::string& method, bool half = false);
    // After use_atlas(): the cone a method's march can read (its `param`, the `cone` given to
    // prepare): that cone, or 0 with a warning naming `method` where it reads the buffer,
    // which has no mip levels.
    float cone_read(bool atlas, const std::string& method, const std::string& param) const;
    // The cone model a march uses with cone_read's cone: prepare's, or DENSITY_CONE_MEAN where
    // there is no cone (no mip levels, no variance channel).
    uint32_t cone_model_read(bool atlas) const { return cone_ > 0.f && atlas ? cone_model_ : shader::DENSITY_CONE_MEAN; }
    // The per-frame pass `density_atlas`: stores each grid of `density` into the atlas, then
    // averages its mip levels (gpu::generate_mips).
    PassPtr make_atlas_pass(gpu::Context& ctx) const;
    VkExtent3D atlas_extent() const { return atlas_extent_; }
    uint32_t atlas_texel_bytes() const { return (atlas_half_ ? 2 : 4) * (moments_ ? 2 : 1); }
    uint32_t atlas_mip_levels() const { return mip_levels_; }
    uint64_t atlas_bytes() const {
        uint64_t texels = 0;
        for (uint32_t l = 0; l < mip_levels_; ++l)
            texels += uint64_t(atlas_extent_.width >> l) * (atlas_extent_.height >> l) * (atlas_extent_.depth >> l);
        return texels * atlas_texel_bytes();
    }
    // The render report's `density_read` for a method that uses the atlas (or not).
    std::string read_description(bool atlas) const;

    const std::vector<shader::DensityGridGpu>& grids() const { return grids_; }
    uint64_t voxels() const { return voxels_; }
    uint64_t bytes() const { return voxels_ * 4 + grids_.size() * sizeof(shader::DensityGridGpu); }
    nlohmann::json report() const;

    // The grids after a frame (downloads `density`), named "density" for the first groom
    // and "density_<groom name>" for the others.
    std::vector<VoxelGrid> download(gpu::Context& ctx, Resources& res) const;
    // Downloads and writes the grids with the offline services' VDB writer; throws if none is set.
    void write_vdb(gpu::Context& ctx, Resources& res, const std::filesystem::path& file) const;

private:
    std::vector<shader::DensityGridGpu> grids_;
    std::vector<std::string> groom_names_;
    uint64_t voxels_ = 0;
    VkExtent3D atlas_extent_{1, 1, 1};
    bool atlas_half_ = false;
    uint32_t mip_levels_ = 1;
    float cone_ = 0.f;  // prepare's
    uint32_t cone_model_ = shader::DENSITY_CONE_MEAN;  // prepare's
    bool moments_ = false;  // the atlas's second channel: a cone and a cone model that reads it
};

// A method's `cone_model` parameter: how a cone's samples become transmittance
// (shaders/methods/density_grid.h, DENSITY_CONE_*): "mean", "gamma" or "two-point".
Param cone_model_param(const std::string& default_model);
uint32_t cone_model_from_name(const std::string& name, const std::string& method);  // throws for another name

// The message strandlab-rt gives when a VDB file is asked for.
inline const char* kVdbNeedsFullBinary = "VDB output needs the full strandlab binary (this is strandlab-rt)";

}  // namespace strandlab
