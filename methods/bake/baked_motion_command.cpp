// `strandlab baked-motion SCENE... --out DIR`: baked-sh under motion (issue 10, item 2). Each
// scene is rendered frame by frame with a rest-pose bake in each frame (methods/baked_sh_frame.h:
// world; strand = root + transport; root alone), and each frame's light_visibility is compared
// with the exact-visibility reference of that frame: the pose the pipeline left in
// `positions` (skinned, simulated) and the meshes at that frame, traced with Embree
// (posed_assets). With --rebake (default) a bake of each frame's own pose is added: what a
// bake could do if it were redone every frame, so the two rest bakes' error splits into the
// bake's own error and what the motion adds. With --rebake-budget N (repeatable) the strand
// bake is also rendered with the GPU re-bake of N vertices per frame (parameter rebake_budget,
// methods/baked_sh_rebake.h; issue 10, item 3), and every series' per-frame GPU time of the
// re-bake and of the lookup is kept. Writes DIR/SCENE.csv (one row per frame) and
// DIR/summary.json; experiments/figures/plot_baked_motion.py and plot_dynamic_rebake.py draw them.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <tbb/task_arena.h>

#include "methods/bake/baked_sh_bake.h"
#include "methods/reference/commands.h"
#include "methods/reference/path_tracer.h"
#include "methods/reference/transmittance_error.h"
#include "methods/reference/visibility_reference.h"
#include "pipeline/app/commands.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/renderer.h"

namespace strandlab {

namespace {

namespace fs = std::filesystem;

struct BakedMotionArgs {
    std::vector<fs::path> scenes;
    std::vector<std::string> sets;
    fs::path out;
    uint32_t frames = 0;  // 0: the scene's own `frames`
    uint32_t rays = 32;
    uint32_t order = 2;
    bool rebake = true;
    std::vector<uint32_t> budgets;  // GPU re-bake series, vertices per frame
    uint32_t warmup = 2;            // frames left out of the timing medians
    uint32_t threads = 0;
    std::string device;
    std::string command_line;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

glm::vec3 towards_light(const shader::LightGpu& l, const glm::vec3& p) {
    if ((uint32_t(l.direction_type.w) & 255u) == shader::LIGHT_DIRECTIONAL) return -glm::vec3(l.direction_type);
    return glm::normalize(glm::vec3(l.position_cos) - p);
}

// A world-frame bake evaluated on the CPU as baked_sh_visibility does (t^max(0, SH(w))),
// packed like light_visibility (round(255 t); padding and unshadowed lights 255). The GPU
// pass agrees with this within 1.5/255 (tests/methods/test_baked_sh.cpp).
std::vector<uint32_t> evaluate_world_bake(const BakedSh& b, const Scene& scene, const SceneAssets& pose, float frame,
                                          uint32_t stride) {
    if (b.frame != 0) fail("evaluate_world_bake: the bake is not in the world frame");
    const auto lights = frame_lights(scene, frame);
    const uint32_t K = b.coefficient_count();
    std::vector<uint32_t> out;
    std::vector<float> c(K);
    uint64_t v = 0;
    for (size_t g = 0; g < pose.grooms.size(); ++g) {
        const float t_fibre = fibre_transmittance(scene.grooms[g].material);
        for (const glm::vec3& p : pose.grooms[g].positions) {
            for (uint32_t k = 0; k < K; ++k) c[k] = glm::unpackHalf1x16(b.coeffs[v * K + k]);
            for (uint32_t w = 0; w < stride; ++w) {
                uint32_t word = 0;
                for (uint32_t j = 0; j < 4; ++j) {
                    const uint32_t l = 4 * w + j;
                    float t = 1.f;
                    if (l < lights.size() && lights[l].radiance_shadows.w != 0.f)
                        t = transmittance_from_crossings(sh_eval_clamped(b.order, c.data(), towards_light(lights[l], p)),
                                                         t_fibre);
                    word |= uint32_t(std::lround(std::clamp(t, 0.f, 1.f) * 255.f)) << (8 * j);
                }
                out.push_back(word);
            }
            ++v;
        }
    }
    return out;
}

nlohmann::json error_json(const TransmittanceError& e) {
    return {{"mae", e.mae}, {"p95", e.p95}, {"bias", e.bias}, {"pairs", e.pairs}};
}

// One rest bake rendered frame by frame.
struct Series {
    std::string name;
    BakedShFrame frame;
    uint32_t flags = 0;
    std::unique_ptr<BakedShMethod> method;
    std::unique_ptr<Renderer> renderer;
    double sum_mae = 0;
    uint32_t budget = 0;  // GPU re-bake series only
    std::vector<double> rebake_ms, lookup_ms;  // per frame: passes baked_sh_rebake_grid + baked_sh_rebake; baked_sh_visibility
};

double median_after(const std::vector<double>& v, uint32_t skip) {
    if (v.size() <= skip) return std::nan("");
    std::vector<double> w(v.begin() + skip, v.end());
    std::nth_element(w.begin(), w.begin() + long(w.size() / 2), w.end());
    return w[w.size() / 2];
}

nlohmann::json run_scene(const BakedMotionArgs& a, const fs::path& file, const fs::path& work) {
    Scene scene = load_scene(file, a.sets);
    SceneAssets assets = load_assets(scene);
    const uint32_t frames = a.frames ? a.frames : scene.frames;
    BakedShSettings s;
    s.rays = a.rays;
    s.order = a.order;
    BakedShSettings sw = s;
    sw.frame = BakedShFrame::World;
    uint64_t nv = 0;
    for (auto& g : assets.grooms) nv += g.vertex_count();
    gpu::Context ctx({a.device, false});
    RenderOptions ro;
    ro.every_vertex = true;  // the per-vertex error reads every vertex

    // world, strand (root + transport), root alone; a frame that resolves to the flags of an
    // earlier one on this scene (root is world without skinning) is that series, not run twice.
    std::vector<Series> series;
    nlohmann::json same_as = nlohmann::json::object();
    double bake_s = 0;
    for (auto [name, frame] : {std::pair{"world", BakedShFrame::World}, std::pair{"strand", BakedShFrame::Strand},
                               std::pair{"root", BakedShFrame::Root}}) {
        const uint32_t flags = baked_sh_frame_flags(scene, frame);
        bool dup = false;
        for (auto& e : series)
            if (e.flags == flags) same_as[name] = e.name, dup = true;
        if (dup) continue;
        BakedShSettings bs = s;
        bs.frame = frame;
        auto t0 = std::chrono::steady_clock::now();
        const BakedSh bake = bake_baked_sh(scene, assets, bs, nullptr, a.threads, false);
        bake_s += seconds_since(t0);
        const fs::path path = work / (scene.name + "-" + name + ".bsh");
        write_baked_sh(path, bake);
        Series e{name, frame, flags, std::make_unique<BakedShMethod>(), nullptr, 0};
        e.method->configure({{"file", path.string()}, {"frame", name}});
        e.renderer = std::make_unique<Renderer>(ctx, scene, assets, *e.method, ro);
        series.push_back(std::move(e));
    }
    // The GPU re-bake starts from the strand frame's rest bake.
    for (uint32_t budget : a.budgets) {
        Series e{fmt::format("rebake{}", budget), BakedShFrame::Strand, baked_sh_frame_flags(scene, BakedShFrame::Strand),
                 std::make_unique<BakedShMethod>(), nullptr, 0};
        e.budget = budget;
        e.method->configure({{"file", (work / (scene.name + "-strand.bsh")).string()},
                             {"frame", "strand"},
                             {"rebake_budget", budget}});
        e.renderer = std::make_unique<Renderer>(ctx, scene, assets, *e.method, ro);
        series.push_back(std::move(e));
    }
    spdlog::info("{}: {} vertices, {} rest bakes ({} rays, order {}) in {:.1f} s, {} re-bake budget(s); {} frames",
                 scene.name, nv, series.size() - a.budgets.size(), s.rays, s.order, bake_s, a.budgets.size(), frames);
    const uint32_t stride = series[0].renderer->setup().visibility_stride;
    const auto lights = frame_lights(scene, 0.f);
    std::vector<bool> shadow;
    for (auto& l : lights) shadow.push_back(l.radiance_shadows.w != 0.f);
    std::vector<glm::vec3> rest;
    for (auto& g : assets.grooms) rest.insert(rest.end(), g.positions.begin(), g.positions.end());

    const fs::path csv_path = a.out / (scene.name + ".csv");
    std::ofstream csv(csv_path);
    if (!csv) fail_file(csv_path.string(), "cannot write");
    // A series that is another on this scene has empty cells (summary.json: same_as).
    std::vector<std::string> all{"world", "strand", "root", "rebaked"};
    for (auto& e : series)
        if (e.budget) all.push_back(e.name);
    csv << "scene,frame,mean_displacement_m,max_displacement_m";
    for (const char* stat : {"mae", "p95", "bias"})
        for (auto& n : all) csv << "," << stat << "_" << n;
    for (auto& e : series) csv << ",lookup_ms_" << e.name;
    for (auto& e : series)
        if (e.budget) csv << ",rebake_ms_" << e.name;
    csv << ",pairs,exact_s,rebake_s,positions_mismatch_m\n";
    nlohmann::json rows = nlohmann::json::array();
    double sum_rebaked = 0;
    std::cout << fmt::format("{}\n{:>6} {:>11}", scene.name, "frame", "moved (mm)");
    for (auto& e : series) std::cout << fmt::format(" {:>11}", "MAE " + e.name);
    std::cout << (a.rebake ? fmt::format(" {:>11}", "MAE rebaked") : std::string()) << "\n";
    for (uint32_t f = 0; f < frames; ++f) {
        const float frame = float(f);
        for (auto& e : series) {
            double rebake_ms = 0, lookup_ms = 0;
            for (const gpu::PassTime& t : e.renderer->run_frame(frame)) {
                if (t.name == "baked_sh_rebake_grid" || t.name == "baked_sh_rebake") rebake_ms += t.ms;
                if (t.name == "baked_sh_visibility") lookup_ms += t.ms;
            }
            e.rebake_ms.push_back(rebake_ms);
            e.lookup_ms.push_back(lookup_ms);
        }
        const auto pos = gpu::download<glm::vec4>(ctx, series[0].renderer->resources().get("positions"));
        // Every renderer runs the same effects from the same state: one pose, which the exact
        // reference is traced in (checked).
        double mismatch = 0, moved = 0, moved_max = 0;
        for (size_t i = 1; i < series.size(); ++i) {
            const auto other = gpu::download<glm::vec4>(ctx, series[i].renderer->resources().get("positions"));
            for (size_t v = 0; v < rest.size(); ++v)
                mismatch = std::max<double>(mismatch, glm::length(glm::vec3(pos[v]) - glm::vec3(other[v])));
        }
        for (size_t v = 0; v < rest.size(); ++v) {
            const double d = glm::length(glm::vec3(pos[v]) - rest[v]);
            moved += d;
            moved_max = std::max(moved_max, d);
        }
        moved /= double(std::max<size_t>(rest.size(), 1));
        const SceneAssets pose = posed_assets(scene, assets, pos, frame);
        VisibilityOptions vo;
        vo.frame = frame;
        vo.threads = a.threads;
        VisibilityStats vs;
        const std::vector<uint32_t> exact = pack_visibility(compute_exact_visibility(scene, pose, vo, &vs), stride);
        std::map<std::string, TransmittanceError> err;
        for (auto& e : series) {
            const auto vis = gpu::download<uint32_t>(ctx, e.renderer->resources().get("light_visibility"));
            err[e.name] = transmittance_error(vis, exact, uint32_t(nv), stride, shadow);
            e.sum_mae += err[e.name].mae;
        }
        double rebake_s = 0;
        if (a.rebake) {
            auto t1 = std::chrono::steady_clock::now();
            const BakedSh pose_bake = bake_baked_sh_posed(scene, assets, pose, sw, nullptr, a.threads);
            err["rebaked"] = transmittance_error(evaluate_world_bake(pose_bake, scene, pose, frame, stride), exact,
                                                 uint32_t(nv), stride, shadow);
            rebake_s = seconds_since(t1);
            sum_rebaked += err["rebaked"].mae;
        }
        csv << fmt::format("{},{},{:.6g},{:.6g}", scene.name, f, moved, moved_max);
        for (int stat = 0; stat < 3; ++stat)
            for (auto& n : all) {
                auto it = err.find(n);
                csv << ",";
                if (it != err.end()) csv << fmt::format("{:.6f}", stat == 0 ? it->second.mae : stat == 1 ? it->second.p95 : it->second.bias);
            }
        for (auto& e : series) csv << fmt::format(",{:.5f}", e.lookup_ms.back());
        for (auto& e : series)
            if (e.budget) csv << fmt::format(",{:.5f}", e.rebake_ms.back());
        csv << fmt::format(",{},{:.3f},{:.3f},{:.3g}\n", err.begin()->second.pairs, vs.build_s + vs.time_s, rebake_s,
                           mismatch);
        csv.flush();  // a run cut short (a device time limit) keeps the frames it measured
        std::cout << fmt::format("{:>6} {:>11.2f}", f, 1e3 * moved);
        for (auto& e : series) std::cout << fmt::format(" {:>11.4f}", err[e.name].mae);
        std::cout << (a.rebake ? fmt::format(" {:>11.4f}", err["rebaked"].mae) : std::string()) << "\n" << std::flush;
        nlohmann::json row = {{"frame", f},
                              {"mean_displacement_m", moved},
                              {"max_displacement_m", moved_max},
                              {"exact_s", vs.build_s + vs.time_s},
                              {"positions_mismatch_m", mismatch}};
        for (auto& [n, e] : err) row[n] = error_json(e);
        if (a.rebake) row["rebake_s"] = rebake_s;
        rows.push_back(row);
        if (mismatch > 1e-6)
            spdlog::warn("{} frame {}: the renders' hair positions differ by up to {:.3g} m (the reference is the "
                         "world render's pose)", scene.name, f, mismatch);
    }
    if (!csv) fail_file(csv_path.string(), "write failed");
    nlohmann::json out = {{"scene", scene.name},
                          {"scene_file", file.string()},
                          {"scene_hash", scene_hash(scene)},
                          {"effects", scene.effects},
                          {"vertices", nv},
                          {"frames", frames},
                          {"bake_s", bake_s},
                          {"same_as", same_as},
                          {"csv", csv_path.filename().string()},
                          {"device", ctx.device_name()}};
    const double n = std::max(frames, 1u);
    for (auto& e : series) {
        out["frame_flags"][e.name] = baked_sh_frame_description(e.flags);
        out["mean_mae"][e.name] = e.sum_mae / n;
        // GPU times: the median over the frames after the warm-up ones.
        out["lookup_ms"][e.name] = median_after(e.lookup_ms, a.warmup);
        if (e.budget) {
            const shader::RebakeGridGpu g = read_rebake_grid(ctx, e.renderer->resources());
            out["rebake"][e.name] = {{"budget", e.budget},
                                     {"budget_fraction", double(e.budget) / double(std::max<uint64_t>(nv, 1))},
                                     {"rebake_ms", median_after(e.rebake_ms, a.warmup)},
                                     {"lookup_ms", median_after(e.lookup_ms, a.warmup)},
                                     {"ratio", median_after(e.rebake_ms, a.warmup) / median_after(e.lookup_ms, a.warmup)},
                                     {"grid_references_last_frame", g.refs.x},
                                     {"reference_capacity", g.refs.y},
                                     {"frames_skipped_overflow", g.refs.z},
                                     {"frames_rebaked", g.refs.w}};
            if (g.refs.z) spdlog::warn("{}: {} frame(s) of {} skipped their re-bake: the grid's references overflowed",
                                       scene.name, g.refs.z, e.name);
        }
    }
    out["timing_warmup_frames"] = a.warmup;
    if (a.rebake) out["mean_mae"]["rebaked"] = sum_rebaked / n;
    out["rows"] = rows;
    return out;
}

void run(const BakedMotionArgs& a) {
    std::error_code ec;
    fs::create_directories(a.out, ec);
    if (ec) fail_file(a.out.string(), "cannot create the output folder: {}", ec.message());
    const fs::path work = fs::temp_directory_path() / fmt::format("strandlab-baked-motion-{}", ::getpid());
    fs::create_directories(work);
    auto t0 = std::chrono::steady_clock::now();
    nlohmann::json summary = {{"command", a.command_line},
                              {"rays", a.rays},
                              {"order", a.order},
                              {"rebake", a.rebake},
                              {"rebake_budgets", a.budgets},
                              {"sets", a.sets},
                              {"threads", a.threads ? int(a.threads) : tbb::this_task_arena::max_concurrency()},
                              {"measure", "per-vertex transmittance MAE over (vertex, shadow-casting light) pairs of "
                                          "light_visibility (8-bit) against the exact visibility of the same frame's "
                                          "pose (methods/reference/transmittance_error.h)"},
                              {"scenes", nlohmann::json::array()}};
    try {
        for (auto& s : a.scenes) summary["scenes"].push_back(run_scene(a, s, work));
    } catch (...) {
        fs::remove_all(work, ec);
        throw;
    }
    fs::remove_all(work, ec);
    summary["total_s"] = seconds_since(t0);
    const fs::path path = a.out / "summary.json";
    std::ofstream f(path);
    f << summary.dump(2) << "\n";
    if (!f) fail_file(path.string(), "cannot write");
    spdlog::info("baked-motion: {} scene(s) in {:.0f} s -> {}", a.scenes.size(), summary["total_s"].get<double>(),
                 a.out.string());
}

}  // namespace

void add_baked_motion_command(CLI::App& app) {
    auto a = std::make_shared<BakedMotionArgs>();
    auto* cmd = app.add_subcommand(
        "baked-motion",
        "baked-sh under skinning and simulation: per-frame transmittance error of the world and strand frames");
    cmd->add_option("scenes", a->scenes, "Scene files (e.g. head_turn.json wind.json)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out", a->out, "Output folder: SCENE.csv per scene and summary.json")->required();
    cmd->add_option("--set", a->sets, "Scene key=value overrides, applied to every scene");
    cmd->add_option("--frames", a->frames, "Frames 0..N-1 (default: each scene's own `frames`)");
    cmd->add_option("--rays", a->rays, "Bake rays per vertex")->capture_default_str()->check(CLI::Range(1, 65536));
    cmd->add_option("--order", a->order, "SH order")->capture_default_str()->check(CLI::Range(1, 3));
    cmd->add_flag("!--no-rebake", a->rebake, "Skip the bake of every frame's own pose (the lower bound)");
    cmd->add_option("--rebake-budget", a->budgets,
                    "Also render the strand bake with the GPU re-bake of N vertices per frame (repeatable)")
        ->check(CLI::Range(1u, 1u << 31));
    cmd->add_option("--timing-warmup", a->warmup, "Frames left out of the GPU time medians")->capture_default_str();
    cmd->add_option("--threads", a->threads, "CPU threads for the bakes and exact traces (0: all)");
    cmd->add_option("--device", a->device, "Vulkan device name (substring; default lavapipe)");
    cmd->callback([a] {
        a->command_line = "strandlab baked-motion";
        for (auto& s : a->scenes) a->command_line += " " + s.string();
        a->command_line += " --out " + a->out.string();
        for (auto& s : a->sets) a->command_line += " --set " + s;
        if (a->frames) a->command_line += fmt::format(" --frames {}", a->frames);
        a->command_line += fmt::format(" --rays {} --order {}", a->rays, a->order);
        if (!a->rebake) a->command_line += " --no-rebake";
        for (uint32_t b : a->budgets) a->command_line += fmt::format(" --rebake-budget {}", b);
        run(*a);
    });
}

}  // namespace strandlab
