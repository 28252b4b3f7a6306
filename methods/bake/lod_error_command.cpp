// `strandlab lod-bake-error`: what the talk only notes - baked visibility is computed once
// for the full groom, but LOD draws a prefix of its strands (widened by sqrt(total/kept)).
// For each kept fraction this compares, on the kept vertices and every shadow-casting light,
// the transmittance of (a) the full bake reused as shipped and (b) a bake of the reduced
// groom, against the exactly traced transmittance of the reduced groom.
#include <cmath>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "methods/bake/baked_sh_bake.h"
#include "methods/baked_sh_file.h"
#include "methods/reference/visibility_reference.h"
#include "pipeline/app/commands.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/renderer.h"

namespace strandlab {

namespace {

struct LodErrorArgs {
    std::filesystem::path scene;
    std::vector<std::string> sets;
    std::vector<double> fractions{1.0, 0.5, 0.25, 0.125};
    uint32_t rays = 32;
    std::filesystem::path json_out;
};

// The groom as the LOD pass draws it: the first `kept` strands, radius x sqrt(total/kept).
Groom lod_prefix(const Groom& g, uint32_t kept, float radius) {
    Groom r = g;
    uint32_t nv = g.strand_offsets[kept];
    r.positions.resize(nv);
    r.strand_offsets.resize(kept + 1);
    float scale = std::sqrt(float(g.strand_count()) / float(kept));
    r.thickness.assign(nv, 0.f);
    for (uint32_t v = 0; v < nv; ++v) r.thickness[v] = (g.thickness.empty() ? radius : g.thickness[v]) * scale;
    return r;
}

glm::vec3 towards_light(const shader::LightGpu& l, const glm::vec3& p) {
    uint32_t type = uint32_t(l.direction_type.w) & 255u;
    if (type == shader::LIGHT_DIRECTIONAL) return -glm::vec3(l.direction_type);
    return glm::normalize(glm::vec3(l.position_cos) - p);
}

void run(const LodErrorArgs& a) {
    Scene scene = load_scene(a.scene, a.sets);
    SceneAssets assets = load_assets(scene);
    if (assets.grooms.size() != 1) fail_file(a.scene.string(), "lod-bake-error expects exactly one groom");
    const Groom& full_groom = assets.grooms[0];
    float radius = scene.grooms[0].material.radius;
    float t_fibre = fibre_transmittance(scene.grooms[0].material);
    BakedShSettings s;
    s.rays = a.rays;
    auto lights = frame_lights(scene, 0.f);
    spdlog::info("baking the full groom ({} strands, {} rays per vertex)", full_groom.strand_count(), s.rays);
    BakedSh full = bake_baked_sh(scene, assets, s, nullptr, 0, false);
    nlohmann::json out = {{"scene", a.scene.string()}, {"strands", full_groom.strand_count()}, {"rays", s.rays},
                          {"order", s.order}, {"miss_bias", s.miss_bias}, {"rows", nlohmann::json::array()}};
    std::cout << fmt::format("{:>9} {:>8} {:>22} {:>22} {:>16}\n", "fraction", "strands", "full bake: mean|dT|",
                             "rebaked: mean|dT|", "full bake: bias");
    for (double f : a.fractions) {
        if (!(f > 0 && f <= 1)) fail("--fractions: {} is not in (0, 1]", f);
        uint32_t kept = std::max<uint32_t>(1, uint32_t(std::ceil(f * full_groom.strand_count())));
        SceneAssets reduced = assets;
        reduced.grooms[0] = lod_prefix(full_groom, kept, radius);
        VisibilityOptions vo;
        VisibilityTable exact = compute_exact_visibility(scene, reduced, vo);
        BakedSh rebaked = bake_baked_sh_prefix(scene, assets, s, {kept});
        double err_full = 0, err_re = 0, bias_full = 0;
        uint64_t n = 0;
        const uint32_t nc = full.coefficient_count();
        std::vector<float> cf(nc), cr(nc);
        for (uint32_t v = 0; v < reduced.grooms[0].vertex_count(); ++v) {
            for (uint32_t k = 0; k < nc; ++k) {
                cf[k] = glm::unpackHalf1x16(full.coeffs[size_t(v) * nc + k]);
                cr[k] = glm::unpackHalf1x16(rebaked.coeffs[size_t(v) * nc + k]);
            }
            for (uint32_t l = 0; l < lights.size(); ++l) {
                if (lights[l].radiance_shadows.w < 0.5f) continue;
                glm::vec3 wi = towards_light(lights[l], reduced.grooms[0].positions[v]);
                float tf = std::pow(t_fibre, sh_eval_clamped(s.order, cf.data(), wi));
                float tr = std::pow(t_fibre, sh_eval_clamped(s.order, cr.data(), wi));
                float te = exact.at(v, l);
                err_full += std::abs(tf - te);
                err_re += std::abs(tr - te);
                bias_full += tf - te;
                ++n;
            }
        }
        err_full /= double(n);
        err_re /= double(n);
        bias_full /= double(n);
        std::cout << fmt::format("{:>9.3f} {:>8} {:>22.4f} {:>22.4f} {:>+16.4f}\n", f, kept, err_full, err_re, bias_full);
        out["rows"].push_back({{"fraction", f}, {"kept_strands", kept}, {"mean_abs_error_full_bake", err_full},
                               {"mean_abs_error_rebaked", err_re}, {"mean_signed_error_full_bake", bias_full},
                               {"samples", n}});
    }
    if (!a.json_out.empty()) std::ofstream(a.json_out) << out.dump(2) << "\n";
}

}  // namespace

void add_lod_error_command(CLI::App& app) {
    auto a = std::make_shared<LodErrorArgs>();
    auto* cmd = app.add_subcommand("lod-bake-error",
                                   "Error that LOD causes on baked visibility (full bake reused vs rebaked, against exact)");
    cmd->add_option("scene", a->scene, "Scene file (one groom)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--set", a->sets, "Scene key=value overrides");
    cmd->add_option("--fractions", a->fractions, "Kept strand fractions")->delimiter(',')->capture_default_str();
    cmd->add_option("--rays", a->rays, "Bake rays per vertex")->capture_default_str()->check(CLI::Range(4, 4096));
    cmd->add_option("--json", a->json_out, "Write the table as JSON");
    cmd->callback([a] { run(*a); });
}

}  // namespace strandlab
