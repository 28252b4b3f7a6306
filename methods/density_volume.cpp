#include "methods/density_volume.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "methods/offline_services.h"
#include "pipeline/core/error.h"
#include "shared/push_constants.h"

namespace strandlab {

using shader::DensityGridGpu;

DensityGridGpu density_grid_layout(const Bounds& bounds, uint32_t resolution, uint32_t first_voxel) {
    if (resolution < 2 || resolution > shader::DENSITY_MAX_RESOLUTION)
        fail("density volume: resolution {} is outside 2..{} (voxels along the groom's longest axis; {}^3 floats "
             "= {} MiB)",
             resolution, shader::DENSITY_MAX_RESOLUTION, shader::DENSITY_MAX_RESOLUTION,
             uint64_t(shader::DENSITY_MAX_RESOLUTION) * shader::DENSITY_MAX_RESOLUTION * shader::DENSITY_MAX_RESOLUTION * 4 >> 20);
    glm::vec3 lo = bounds.empty() ? glm::vec3(0.f) : bounds.lo, hi = bounds.empty() ? glm::vec3(0.f) : bounds.hi;
    glm::vec3 extent = hi - lo;
    float longest = std::max({extent.x, extent.y, extent.z});
    // One voxel of padding on each side: the longest axis spans resolution - 2 voxels of hair.
    float voxel = resolution > 2 && longest > 0.f ? longest / float(resolution - 2) : std::max(longest, 1e-3f);
    DensityGridGpu g{};
    glm::uvec3 dims;
    for (int a = 0; a < 3; ++a)
        dims[a] = std::min(resolution, uint32_t(std::ceil(extent[a] / voxel - 1e-4f)) + 2u);
    dims = glm::max(dims, glm::uvec3(2));
    // Centred on the bounds, so the padding is (nearly) even on both sides of every axis.
    glm::vec3 origin = 0.5f * (lo + hi) - 0.5f * glm::vec3(dims) * voxel;
    g.origin_voxel = glm::vec4(origin, voxel);
    g.dims_offset = glm::uvec4(dims, first_voxel);
    return g;
}

void DensityVolume::prepare(MethodSetup& s, uint32_t resolution, float cone, uint32_t cone_model) {
    grids_.clear();
    groom_names_.clear();
    voxels_ = 0;
    cone_ = cone;
    cone_model_ = cone_model;
    moments_ = cone_model != shader::DENSITY_CONE_MEAN && cone > 0.f;  // read at a cone's mip levels only
    const uint32_t mip_levels = mip_levels_ = cone > 0.f ? kConeMipLevels : 1u;
    // Every side and every grid's z origin a multiple of the coarsest level's texel.
    const uint32_t align = 1u << (mip_levels - 1);
    auto round_up = [&](uint32_t n) { return (n + align - 1) / align * align; };
    atlas_extent_ = {1, 1, 0};
    for (auto& groom : s.assets.grooms) {
        // Same bounds as the renderer's ModelGpu bounds_lo/hi.
        DensityGridGpu g = density_grid_layout(groom.bounds(), resolution, uint32_t(voxels_));
        voxels_ += uint64_t(g.dims_offset.x) * g.dims_offset.y * g.dims_offset.z;
        // Stacked along z in the atlas, one slice of zeros after the previous grid (one of
        // the coarsest level's, with mip levels, so that no level mixes two grids).
        if (!grids_.empty()) atlas_extent_.depth = round_up(atlas_extent_.depth) + align;
        g.atlas_origin = glm::uvec4(0, 0, atlas_extent_.depth, 0);
        atlas_extent_.width = std::max(atlas_extent_.width, g.dims_offset.x);
        atlas_extent_.height = std::max(atlas_extent_.height, g.dims_offset.y);
        atlas_extent_.depth += g.dims_offset.z;
        grids_.push_back(g);
        groom_names_.push_back(groom.name);
    }
    atlas_extent_.depth = std::max(atlas_extent_.depth, 1u);
    atlas_extent_ = {round_up(atlas_extent_.width), round_up(atlas_extent_.height), round_up(atlas_extent_.depth)};
    uint64_t limit = s.gpu.props.limits.maxStorageBufferRange;
    if (voxels_ * 4 > limit)
        fail("density volume: {} grids of {} voxels in all need {} MiB, more than the device's largest storage "
             "buffer ({} MiB); lower the resolution",
             grids_.size(), voxels_, (voxels_ * 4) >> 20, limit >> 20);
    // Shared: the simulation, the skin shadows and a method may each build the volume; the last
    // to prepare it provides it (PassGraph::compile keeps its pass).
    s.res.create_shared("density", std::max<uint64_t>(voxels_, 1) * 4);
    auto& gb = s.res.create_shared("density_grids", std::max<size_t>(grids_.size(), 1) * sizeof(DensityGridGpu));
    if (!grids_.empty()) gpu::upload(s.gpu, gb, grids_);
}

namespace {
class DensityPass : public Pass {
public:
    DensityPass(gpu::Context& ctx, std::vector<DensityGridGpu> grids, bool merge)
        : Pass(ctx), grids_(std::move(grids)), splat_(program("density_splat", {uint32_t(merge)})),
          resolve_(program("density_resolve")) {
        touches({}, {"density"});  // cleared here
    }
    std::string name() const override { return "density"; }
    void record(PassContext& pc) override {
        auto& density = pc.res.get("density");
        vkCmdFillBuffer(pc.cmd, density.buffer, 0, VK_WHOLE_SIZE, 0u);
        gpu::compute_barrier(pc.cmd);
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            dispatch_named(pc, splat_, shader::ModelPush{m},
                           gpu::groups_for(pc.setup.models[m].vertex_count, splat_.local_size[0]));
        gpu::compute_barrier(pc.cmd);
        for (uint32_t g = 0; g < grids_.size(); ++g) {
            uint64_t n = uint64_t(grids_[g].dims_offset.x) * grids_[g].dims_offset.y * grids_[g].dims_offset.z;
            uint32_t groups = std::min<uint32_t>(gpu::groups_for(n, resolve_.local_size[0]), 4096);
            dispatch_named(pc, resolve_, shader::DensityResolvePush{g}, groups);
        }
    }

private:
    std::vector<DensityGridGpu> grids_;
    const gpu::Program &splat_, &resolve_;
};

// Stores the resolved grids into the atlas image (shaders/methods/density_atlas.comp.glsl),
// one dispatch per grid.
class DensityAtlasPass : public Pass {
public:
    DensityAtlasPass(gpu::Context& ctx, const std::vector<DensityGridGpu>& grids, bool half, bool moments)
        : Pass(ctx), grids_(grids),
          prog_(program(std::string(moments ? "density_atlas_moments" : "density_atlas") + (half ? "_half" : ""))) {}
    std::string name() const override { return "density_atlas"; }
    void record(PassContext& pc) override {
        for (uint32_t g = 0; g < grids_.size(); ++g) {
            const glm::uvec4 d = grids_[g].dims_offset;
            dispatch_named(pc, prog_, shader::DensityResolvePush{g}, gpu::groups_for(d.x, prog_.local_size[0]),
                           gpu::groups_for(d.y, prog_.local_size[1]), gpu::groups_for(d.z, prog_.local_size[2]));
        }
        const gpu::Buffer& atlas = pc.res.get("density_atlas");
        if (atlas.mip_levels > 1) gpu::generate_mips(pc.cmd, atlas);
    }

private:
    std::vector<DensityGridGpu> grids_;
    const gpu::Program& prog_;
};
}  // namespace

PassPtr DensityVolume::make_pass(gpu::Context& ctx, bool merge_splat) const {
    return std::make_unique<DensityPass>(ctx, grids_, merge_splat);
}

namespace {
VkFormat atlas_format(bool half, bool moments) {
    if (moments) return half ? VK_FORMAT_R16G16_SFLOAT : VK_FORMAT_R32G32_SFLOAT;
    return half ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R32_SFLOAT;
}
}  // namespace

std::string DensityVolume::atlas_unsupported(const gpu::Context& ctx, bool half) const {
    const std::string why = gpu::image3d_unsupported(ctx, atlas_extent_, atlas_format(half, moments_), mip_levels_);
    return why.empty() ? why : fmt::format("{} grids stacked into one 3D image of {}", grids_.size(), why);
}

bool DensityVolume::use_atlas(MethodSetup& s, bool wanted, const std::string& method, bool half) {
    if (!wanted) return false;
    const std::string why = atlas_unsupported(s.gpu, half);
    if (!why.empty()) {
        spdlog::warn("{}: density_image: {}; it reads the density buffer instead", method, why);
        return false;
    }
    create_atlas(s, half);
    return true;
}

void DensityVolume::create_atlas(MethodSetup& s, bool half) {
    atlas_half_ = half;
    s.res.create_image3d("density_atlas", atlas_extent_, atlas_format(half, moments_), atlas_texel_bytes(), mip_levels_);
}

float DensityVolume::cone_read(bool atlas, const std::string& method, const std::string& param) const {
    if (cone_ <= 0.f || atlas) return cone_;
    spdlog::warn("{}: {}={} needs the density image (density_image), whose mip levels it reads; its rays march at "
                 "full resolution",
                 method, param, cone_);
    return 0.f;
}

std::string DensityVolume::read_description(bool atlas) const {
    if (!atlas) return "buffer, trilinear in the shader";
    std::string d = atlas_half_ ? "3D image of 16-bit floats, hardware trilinear" : "3D image, hardware trilinear";
    if (moments_) d += " (density and its square)";
    return mip_levels_ > 1 ? fmt::format("{}, {} mip levels", d, mip_levels_) : d;
}

PassPtr DensityVolume::make_atlas_pass(gpu::Context& ctx) const {
    return std::make_unique<DensityAtlasPass>(ctx, grids_, atlas_half_, moments_);
}

Param cone_model_param(const std::string& default_model) {
    return choice("cone_model", default_model, {"mean", "gamma", "two-point"},
                  "with a cone: how its samples become transmittance. mean: exp of the cone's mean optical depth "
                  "(darker than the cone's mean transmittance wherever the density varies across it); gamma or "
                  "two-point: from the density's mean and variance across the cone (a second image channel, density "
                  "squared: 2x the image's bytes), as a gamma distribution, or as gaps and clumps of that mean and variance");
}

uint32_t cone_model_from_name(const std::string& name, const std::string& method) {
    if (name == "mean") return shader::DENSITY_CONE_MEAN;
    if (name == "gamma") return shader::DENSITY_CONE_GAMMA;
    if (name == "two-point") return shader::DENSITY_CONE_TWO_POINT;
    fail("method '{}': cone_model '{}' is not one of mean, gamma, two-point", method, name);
}

nlohmann::json DensityVolume::report() const {
    nlohmann::json grids = nlohmann::json::array();
    for (size_t g = 0; g < grids_.size(); ++g)
        grids.push_back({{"groom", groom_names_[g]},
                         {"dims", {grids_[g].dims_offset.x, grids_[g].dims_offset.y, grids_[g].dims_offset.z}},
                         {"voxel_size", grids_[g].origin_voxel.w},
                         {"bytes", uint64_t(grids_[g].dims_offset.x) * grids_[g].dims_offset.y * grids_[g].dims_offset.z * 4}});
    return {{"grids", grids},
            {"bytes", bytes()},
            {"notes", "one grid per groom from the current strand positions (fixed-point atomic splat, resolved to "
                      "float); hair only: meshes (the head) do not enter the volume"}};
}

std::vector<VoxelGrid> DensityVolume::download(gpu::Context& ctx, Resources& res) const {
    auto all = gpu::download<float>(ctx, res.get("density"));
    std::vector<VoxelGrid> out;
    for (size_t g = 0; g < grids_.size(); ++g) {
        VoxelGrid v;
        v.name = g == 0 ? "density" : "density_" + groom_names_[g];
        v.origin = glm::vec3(grids_[g].origin_voxel);
        v.voxel_size = grids_[g].origin_voxel.w;
        v.dims = glm::uvec3(grids_[g].dims_offset);
        size_t first = grids_[g].dims_offset.w, n = size_t(v.dims.x) * v.dims.y * v.dims.z;
        v.values.assign(all.begin() + first, all.begin() + first + n);
        out.push_back(std::move(v));
    }
    return out;
}

void DensityVolume::write_vdb(gpu::Context& ctx, Resources& res, const std::filesystem::path& file) const {
    const auto& writer = offline_services().vdb_writer;
    if (!writer) fail("{}: {}", file.string(), kVdbNeedsFullBinary);
    writer(file, download(ctx, res));
}

}  // namespace strandlab
