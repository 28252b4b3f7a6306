#include "methods/volume_raymarch.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "methods/offline_services.h"
#include "pipeline/core/error.h"
#include "pipeline/stages/vertex_list.h"
#include "shared/push_constants.h"

namespace strandlab {

ParamTable VolumeRaymarchMethod::parameters() const {
    return {integer("grid_resolution", 128, 2, shader::DENSITY_MAX_RESOLUTION,
                    "voxels along each groom's longest axis (256^3 floats = 64 MiB)"),
            integer("steps", 32, 1, 1024, "samples per grid crossed, evenly spaced from start_offset to the grid exit (or the light)"),
            integer("environment_steps", 16, 0, 1024,
                    "samples per grid crossed towards the uniform environment's directions (0: `steps`); each stands "
                    "for an eighth of the sphere, whose visibility is smooth (16 with environment_step_growth 1: chosen "
                    "on the training scenes, the transmittance error of 32 even steps at 0.8x the time)"),
            real("step_growth", 0.0, 0.0, 1.0,
                 "steps growing linearly away from the vertex, weighted by their lengths: 0 even steps; 1 the first "
                 "shrinks to 0 and the last is twice the mean, crowding samples where the hair around a vertex is densest"),
            real("environment_step_growth", 1.0, 0.0, 1.0, "step_growth towards the environment's directions"),
            real("environment_cone", 0.0, 0.0, 4.0,
                 "with density_image: each environment direction stands for a cone this wide per unit distance, and "
                 "a sample reads the density's mip level of the cone's width there (cone tracing); 0: the axis alone, "
                 "at full resolution (an eighth of the sphere is a cone of width 1.76). Off: 0.5 with 6 steps has a "
                 "lower training error and 0.38x the march on an H100, but darkens dense hair (the hard cases' image "
                 "error up to 2.2x, docs/methods.md)"),
            cone_model_param("mean"),
            flag("cone_blend", false, "with a cone: blend the two nearest mip levels instead of reading the nearest (2x the "
                                       "fetches' cost on an H100: 1.431 against 0.733 ms for hero's march)"),
            real("environment_near", 2.0, 0.0, 4096.0,
                 "with density_image: an environment direction marches this many voxels from the vertex and reads the "
                 "rest of its ray from a far field marched once per frame from coarse cells (environment_far_cell); 0: "
                 "every vertex marches the whole ray (2 with 2 steps and cells of 2: the whole march's training errors "
                 "within 0.2 %, 0.53x its time on all of hero on an H200)"),
            integer("environment_near_steps", 2, 1, 1024, "with environment_near: even samples over the near part"),
            integer("environment_far_cell", 2, 1, 16,
                    "with environment_near: voxels per side of the far field's cells (each marched towards the "
                    "environment's directions with environment_steps and environment_step_growth)"),
            real("environment_far_vertices", 0.5, 0.0, kUnbounded,
                 "with environment_near: a groom's far field is marched only in frames where it lists more than this "
                 "many vertices per cell (a sparse groom, a crowd's distant character, marches its vertices' whole rays "
                 "instead); 0: always. 0.5: on training-long a cell cost 0.44 of the march a vertex is spared"),
            choice("environment_far_interpolation", "transmittance", {"transmittance", "optical-depth"},
                   "with environment_near: what the far field's cells hold and the texture unit interpolates, T or "
                   "-ln T (darker between cells: exp of a mean optical depth is below the mean T; it darkened the "
                   "dense hard cases, results/training/README.md)"),
            real("start_offset", 0.0, 0.0, kUnbounded, "voxels skipped from the vertex before sampling (limits self-occlusion; 0 was best on the training scenes)"),
            flag("density_image", true, "sample a 3D image copy of the density (`density_atlas`) with the texture unit's "
                                        "trilinear filter instead of interpolating 8 buffer reads per sample (the same "
                                        "error and 0.6x the march on the training scenes; falls back to the buffer, with "
                                        "a warning, where the device cannot hold the image)"),
            flag("density_half", true, "with density_image: the image holds 16-bit floats (half its bytes; chosen on the "
                                      "training scenes: the same error, 0.80x the march on an H200)"),
            flag("merge_splat", true, "the density splat adds the overlapping deposits of a segment's steps and of a "
                                      "strand's segments before their atomic (fewer atomics; the same density to the bit)"),
            flag("early_stop", true, "stop a march once its transmittance rounds to 0 in 8 bits"),
            flag("share_directions", true, "lights whose shadow rays coincide (one direction, or one position) march once"),
            text("dump_vdb", "", "write the density grids to this OpenVDB file after the frames (full binary only)")};
}

void VolumeRaymarchMethod::prepare(MethodSetup& s) {
    const int64_t res = params_["grid_resolution"].get<int64_t>();
    std::string vdb = params_["dump_vdb"].get<std::string>();
    if (!vdb.empty() && !offline_services().vdb_writer) fail("method 'volume-raymarch': dump_vdb={}: {}", vdb, kVdbNeedsFullBinary);

    volume_.prepare(s, uint32_t(res), params_["environment_cone"].get<float>(),
                    cone_model_from_name(params_["cone_model"].get<std::string>(), "volume-raymarch"));
    atlas_ = volume_.use_atlas(s, params_["density_image"].get<bool>(), "volume-raymarch", params_["density_half"].get<bool>());
    cone_ = volume_.cone_read(atlas_, "volume-raymarch", "environment_cone");
    cone_model_ = volume_.cone_model_read(atlas_);
    near_ = params_["environment_near"].get<float>();
    far_cell_ = params_["environment_far_cell"].get<uint32_t>();
    // Without a shadow-casting environment there is nothing for a far field to hold.
    const bool environment = std::any_of(s.scene.lights.begin(), s.scene.lights.end(),
                                         [](const Light& l) { return l.type == LightType::Environment && l.shadows; });
    if (!environment) near_ = 0.f;
    if (near_ > 0.f && cone_ > 0.f) {  // a cone reads coarser levels along the whole ray; the far field holds axes
        spdlog::info("volume-raymarch: environment_cone={} marches whole rays (environment_near={} is off with a cone)",
                     cone_, near_);
        near_ = 0.f;
    }
    if (near_ > 0.f && !atlas_) {
        spdlog::warn("volume-raymarch: environment_near={} needs the density image (density_image), from which the far "
                     "field is marched; every vertex marches the whole ray",
                     near_);
        near_ = 0.f;
    }
    if (near_ > 0.f) {
        const std::string why = EnvironmentFar::unsupported(s.gpu, volume_.grids(), far_cell_);
        if (!why.empty()) {  // many grooms stack past the device's 3D image limit: march whole rays
            spdlog::warn("volume-raymarch: environment_near={}: {}; every vertex marches the whole ray", near_, why);
            near_ = 0.f;
        } else {
            far_.prepare(s, volume_.grids(), far_cell_);
        }
    }
    uint64_t vertices = 0;
    for (auto& m : s.setup.models) vertices += m.vertex_count;
    visibility_bytes_ = std::max<uint64_t>(vertices * s.setup.visibility_stride * 4, 4);
    s.res.create("light_visibility", visibility_bytes_);
    ctx_ = &s.gpu;
    res_ = &s.res;
}

namespace {
class RaymarchPass : public Pass {
public:
    RaymarchPass(gpu::Context& ctx, uint32_t steps, uint32_t environment_steps, float growth,
                 float environment_growth, float environment_cone, bool cone_blend, uint32_t cone_model, float start_offset, bool atlas,
                 bool early_stop, bool share, float near, uint32_t near_steps, uint32_t far_cell, float far_vertices, bool far_depth)
        : Pass(ctx),
          offset_(start_offset),
          // The atlas variant samples the image `density_atlas`, the other reads the buffer `density`.
          // near > 0 (with the atlas only) also samples the far field's image `environment_far`.
          prog_(program(!atlas ? "volume_raymarch_lights" : near > 0.f ? "volume_raymarch_atlas_far" : "volume_raymarch_atlas",
                        {steps, uint32_t(early_stop), uint32_t(share), environment_steps ? environment_steps : steps,
                         std::bit_cast<uint32_t>(growth), std::bit_cast<uint32_t>(environment_growth),
                         std::bit_cast<uint32_t>(environment_cone), uint32_t(cone_blend), cone_model,
                         std::bit_cast<uint32_t>(near), near_steps, far_cell, std::bit_cast<uint32_t>(far_vertices),
                         uint32_t(far_depth)})) {}
    std::string name() const override { return "volume_raymarch"; }
    void record(PassContext& pc) override {
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m) dispatch_listed(pc, prog_, shader::RaymarchPush{m, offset_}, m);
    }

private:
    float offset_;
    const gpu::Program& prog_;
};
}  // namespace

std::vector<PassPtr> VolumeRaymarchMethod::passes(gpu::Context& ctx) {
    std::vector<PassPtr> p;
    p.push_back(volume_.make_pass(ctx, params_["merge_splat"].get<bool>()));
    if (atlas_) p.push_back(volume_.make_atlas_pass(ctx));
    const uint32_t environment_steps = params_["environment_steps"].get<uint32_t>();
    const bool far_depth = params_["environment_far_interpolation"].get<std::string>() == "optical-depth";
    if (near_ > 0.f)
        p.push_back(far_.make_pass(ctx, environment_steps ? environment_steps : params_["steps"].get<uint32_t>(),
                                   params_["environment_step_growth"].get<float>(), params_["early_stop"].get<bool>(),
                                   params_["environment_far_vertices"].get<float>(), far_depth));
    p.push_back(std::make_unique<RaymarchPass>(ctx, params_["steps"].get<uint32_t>(),
                                               params_["environment_steps"].get<uint32_t>(), params_["step_growth"].get<float>(),
                                               params_["environment_step_growth"].get<float>(), cone_,
                                               params_["cone_blend"].get<bool>(), cone_model_,
                                               params_["start_offset"].get<float>(),
                                               atlas_, params_["early_stop"].get<bool>(),
                                               params_["share_directions"].get<bool>(), near_,
                                               params_["environment_near_steps"].get<uint32_t>(), far_cell_,
                                               params_["environment_far_vertices"].get<float>(), far_depth));
    return p;
}

nlohmann::json VolumeRaymarchMethod::report() const {
    std::string vdb = params_["dump_vdb"].get<std::string>();
    if (!vdb.empty() && vdb_written_ != vdb && ctx_ && res_) {
        volume_.write_vdb(*ctx_, *res_, vdb);
        vdb_written_ = vdb;
    }
    nlohmann::json j;
    j["offline_s"] = 0.0;
    j["memory_bytes"] = {{"density", volume_.voxels() * 4},
                         {"density_grids", volume_.grids().size() * sizeof(shader::DensityGridGpu)},
                         {"light_visibility", visibility_bytes_}};
    j["density_read"] = volume_.read_description(atlas_);
    if (atlas_) {
        const VkExtent3D e = volume_.atlas_extent();
        j["memory_bytes"]["density_atlas"] = volume_.atlas_bytes();
        j["density_atlas"] = {e.width, e.height, e.depth};
    }
    if (near_ > 0.f) {
        const VkExtent3D e = far_.extent();
        j["memory_bytes"]["environment_far"] = far_.bytes();
        nlohmann::json cells = nlohmann::json::array();
        for (const auto& f : far_.grids()) cells.push_back(uint64_t(f.cells_z.x) * f.cells_z.y * f.cells_z.z);
        const float per_cell = params_["environment_far_vertices"].get<float>();
        j["environment_far"] = {{"extent", {e.width, e.height, e.depth}},
                                {"cell_voxels", far_cell_},
                                {"near_voxels", near_},
                                {"near_steps", params_["environment_near_steps"].get<uint32_t>()},
                                {"interpolation", params_["environment_far_interpolation"].get<std::string>()},
                                {"grid_cells", cells},
                                {"vertices_per_cell", per_cell},
                                {"notes", fmt::format("a groom's far field is marched (and read) in frames where it lists more "
                                                      "than {} x its grid's cells vertices; otherwise its vertices march "
                                                      "the whole environment ray",
                                                      per_cell)}};
    }
    j["volume"] = volume_.report();
    j["per_frame"] = atlas_
                         ? nlohmann::json{"density (clear, splat, resolve)", "density_atlas (stores)", "volume_raymarch"}
                         : nlohmann::json{"density (clear, splat, resolve)", "volume_raymarch"};
    if (near_ > 0.f) j["per_frame"].insert(j["per_frame"].end() - 1, "environment_far (cells marched)");
    j["notes"] = "hair only: the head mesh does not enter the volume and casts no shadow; each groom's grid "
                 "the ray crosses contributes t_groom^tau; step = (grid exit or light - start) / steps, no jitter";
    if (!vdb_written_.empty()) j["vdb_file"] = vdb_written_;
    return j;
}

}  // namespace strandlab
