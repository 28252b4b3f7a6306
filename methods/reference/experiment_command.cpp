#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "methods/baked_sh.h"
#include "methods/reference/exact_visibility_method.h"
#include "methods/reference/experiment.h"
#include "methods/reference/flip.h"
#include "methods/reference/metrics.h"
#include "methods/reference/path_tracer.h"
#include "methods/reference/reference_cache.h"
#include "methods/reference/transmittance_error.h"
#include "pipeline/gpu/buffer.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/io/image_io.h"
#include "pipeline/io/offline/exr_io.h"
#include "pipeline/renderer.h"

namespace strandlab {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Every combination of a sweep {"a": [1,2], "b": [3]} -> [{a:1,b:3}, {a:2,b:3}].
std::vector<json> expand_sweep(const json& sweep, const std::string& where) {
    std::vector<json> out{json::object()};
    if (sweep.is_null()) return out;
    if (!sweep.is_object()) fail_file(where, "a method's \"sweep\" must be an object of parameter -> list of values");
    for (auto& [key, values] : sweep.items()) {
        if (!values.is_array() || values.empty()) fail_file(where, "sweep of '{}' must be a non-empty list", key);
        std::vector<json> next;
        for (auto& base : out)
            for (auto& v : values) {
                json j = base;
                j[key] = v;
                next.push_back(j);
            }
        out = next;
    }
    return out;
}

void check_keys(const json& j, const std::set<std::string>& allowed, const std::string& where, const std::string& path) {
    if (!j.is_object()) fail_file(where, "{} must be an object", path);
    for (auto& [k, v] : j.items())
        if (!allowed.count(k)) fail_file(where, "key '{}{}' is not a known key", path.empty() ? "" : path + ".", k);
}

// A method report's memory: a number of bytes, or an object of buffer -> bytes.
uint64_t report_bytes(const json& rep) {
    if (!rep.contains("memory_bytes")) return 0;
    const json& m = rep["memory_bytes"];
    if (m.is_number()) return m.get<uint64_t>();
    uint64_t sum = 0;
    if (m.is_object())
        for (auto& [k, v] : m.items())
            if (v.is_number()) sum += v.get<uint64_t>();
    return sum;
}

std::string csv_escape(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string o = "\"";
    for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
}

std::string params_label(const json& p) {
    std::string s;
    for (auto& [k, v] : p.items()) s += (s.empty() ? "" : " ") + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
    return s.empty() ? "default" : s;
}

std::string file_safe(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
    return s;
}

Image crop_image(const Image& img, const std::array<int, 4>& c) {
    Image out(c[2], c[3], img.channels);
    for (int y = 0; y < c[3]; ++y)
        for (int x = 0; x < c[2]; ++x)
            for (int k = 0; k < img.channels; ++k) out.at(x, y, k) = img.at(c[0] + x, c[1] + y, k);
    return out;
}

// The crop of a scene: the config's [x, y, w, h], else a centred square of at most 512.
std::array<int, 4> scene_crop(const json& sc, const Scene& scene, const std::string& where) {
    const int W = int(scene.resolution.x), H = int(scene.resolution.y);
    if (!sc.contains("crop")) {
        const int s = std::min({512, W, H});
        return {(W - s) / 2, (H - s) / 2, s, s};
    }
    const json& c = sc["crop"];
    if (!c.is_array() || c.size() != 4) fail_file(where, "scenes[].crop must be [x, y, width, height]");
    std::array<int, 4> r{};
    for (int i = 0; i < 4; ++i) {
        if (!c[size_t(i)].is_number_integer()) fail_file(where, "scenes[].crop[{}] must be an integer", i);
        r[size_t(i)] = c[size_t(i)].get<int>();
    }
    if (r[0] < 0 || r[1] < 0 || r[2] <= 0 || r[3] <= 0 || r[0] + r[2] > W || r[1] + r[3] > H)
        fail_file(where, "crop [{}, {}, {}, {}] of '{}' lies outside its {}x{} frame", r[0], r[1], r[2], r[3],
                  scene.name, W, H);
    return r;
}

std::string num(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

size_t run_experiment(const ExperimentOptions& opt) {
    const std::string where = opt.config.string();
    std::ifstream in(opt.config);
    if (!in) fail_file(where, "cannot open experiment config");
    json cfg;
    try {
        cfg = json::parse(in);
    } catch (const json::exception& e) {
        fail_file(where, "not valid JSON: {}", e.what());
    }
    check_keys(cfg, {"name", "out", "scenes", "methods", "set", "references", "timed_frames", "warmup_frames", "warmup_s",
                     "flip", "save_exr"},
               where, "");
    fs::path base = opt.config.parent_path();
    // Paths in the config are relative to the config file.
    auto rel = [&](const fs::path& p) { return p.is_absolute() ? p : (base / p).lexically_normal(); };
    fs::path out = opt.out.empty() ? rel(cfg.value("out", "experiment-results")) : opt.out;
    json refs = cfg.value("references", json::object());
    check_keys(refs, {"dir", "cache", "path"}, where, "references");
    fs::path ref_dir = refs.contains("dir") ? rel(refs["dir"].get<std::string>()) : out / "references";
    fs::path cache_dir = refs.contains("cache") ? rel(refs["cache"].get<std::string>()) : ref_dir / "cache";
    // No "path" (or null): no path-traced reference; the exact-visibility one is always made.
    const bool with_path = refs.contains("path") && !refs["path"].is_null();
    PathReferenceSettings path_settings;
    std::optional<glm::ivec2> path_resolution;
    if (with_path) {
        const json& pc = refs["path"];
        check_keys(pc, {"spp", "batches", "seed", "max_depth", "resolution"}, where, "references.path");
        path_settings.spp = pc.value("spp", 64u);
        path_settings.batches = pc.value("batches", 4u);
        path_settings.seed = pc.value("seed", 1u);
        path_settings.max_depth = pc.value("max_depth", 32u);
        if (pc.contains("resolution")) {
            auto r = pc["resolution"].get<std::vector<int>>();
            if (r.size() != 2 || r[0] <= 0 || r[1] <= 0)
                fail_file(where, "references.path.resolution must be [width, height]");
            path_resolution = glm::ivec2(r[0], r[1]);
        }
    }
    const int timed = cfg.value("timed_frames", 9), warmup = cfg.value("warmup_frames", 3);
    const double warmup_s = cfg.value("warmup_s", 0.0);
    if (timed < 1 || warmup < 0) fail_file(where, "timed_frames must be >= 1 and warmup_frames >= 0");
    const bool full_flip = cfg.value("flip", true), save_exr = cfg.value("save_exr", false);
    std::vector<std::string> global_sets = cfg.value("set", std::vector<std::string>{});
    if (!cfg.contains("scenes") || !cfg["scenes"].is_array() || cfg["scenes"].empty())
        fail_file(where, "\"scenes\" must be a non-empty list");
    if (!cfg.contains("methods") || !cfg["methods"].is_array() || cfg["methods"].empty())
        fail_file(where, "\"methods\" must be a non-empty list");
    size_t total_rows = 0;
    uint32_t max_bake_order = 1;
    for (auto& m : cfg["methods"]) {
        check_keys(m, {"name", "sweep"}, where, "methods[]");
        auto probe = create_method(m.at("name").get<std::string>());  // unknown names fail before any work
        for (auto& params : expand_sweep(m.value("sweep", json()), where)) {
            probe->configure(params);  // so do unknown parameters and wrong types
            ++total_rows;
            // The SH order to bake plain SH at (its lower orders are truncations); other
            // bases' orders are baked as asked.
            if (probe->params().contains("file") && probe->params().contains("order") &&
                probe->params().contains("rays") && probe->params().value("basis", "sh") == "sh" &&
                probe->params().value("window", "none") == "none")
                max_bake_order = std::max(max_bake_order, probe->params()["order"].get<uint32_t>());
        }
    }
    total_rows *= cfg["scenes"].size();
    for (auto& sc : cfg["scenes"]) check_keys(sc, {"file", "label", "set", "crop"}, where, "scenes[]");

    for (auto& label : opt.scenes) {
        bool found = false;
        for (auto& sc : cfg["scenes"])
            found |= sc.value("label", fs::path(sc.at("file").get<std::string>()).stem().string()) == label;
        if (!found) fail_file(where, "--scenes names '{}', which is not a scene label of the config", label);
    }
    auto selected = [&](const std::string& label) {
        return opt.scenes.empty() || std::find(opt.scenes.begin(), opt.scenes.end(), label) != opt.scenes.end();
    };
    if (!opt.scenes.empty()) total_rows = total_rows / cfg["scenes"].size() * opt.scenes.size();

    // The scene's overrides, its path reference's (at the reference's own resolution), and
    // whether a row reads a bake from the cache (a bake-backed method with no file).
    auto scene_sets = [&](const json& sc) {
        std::vector<std::string> sets = global_sets;
        for (auto& s : sc.value("set", std::vector<std::string>{})) sets.push_back(s);
        return sets;
    };
    auto path_sets = [&](std::vector<std::string> sets) {
        if (path_resolution) sets.push_back(fmt::format("resolution={},{}", path_resolution->x, path_resolution->y));
        return sets;
    };
    auto cached_bake = [&](VisibilityMethod& method, const Scene& scene, const SceneAssets& assets,
                           const std::string& label, double* bake_s) {
        if (!method.params().contains("file") || method.params()["file"] != "" || !method.params().contains("order") ||
            !method.params().contains("rays"))
            return false;
        json p = method.params();
        p["file"] = cached_baked_sh(scene, assets, baked_sh_settings(p), max_bake_order, cache_dir, label, bake_s).string();
        method.configure(p);
        return true;
    };
    // A selected scene of the config, loaded; nullopt for one --scenes leaves out.
    struct SceneRun {
        fs::path file;
        std::string label;
        std::vector<std::string> sets;
        Scene scene;
        SceneAssets assets;
    };
    auto open_scene = [&](const json& sc) -> std::optional<SceneRun> {
        fs::path file = base / sc.at("file").get<std::string>();
        std::string label = sc.value("label", file.stem().string());
        if (!selected(label)) return std::nullopt;
        std::vector<std::string> sets = scene_sets(sc);
        Scene scene = load_scene(file, sets);
        SceneAssets assets = load_assets(scene);
        return SceneRun{file, label, std::move(sets), std::move(scene), std::move(assets)};
    };
    if (opt.prepare) {
        // Every reference and bake the rows read, made in this process so that another one times
        // the rows with warm caches: a process that baked for minutes ran its next frames at the
        // GPU's idle clock (results/perf/h200-2026-12-20b/).
        size_t bakes = 0;
        for (auto& sc : cfg["scenes"]) {
            auto run = open_scene(sc);
            if (!run) continue;
            auto& [file, label, sets, scene, assets] = *run;
            scene_crop(sc, scene, where);  // a bad crop fails here too, not in the timing run
            visibility_reference_table(scene, assets, cache_dir, label);
            if (with_path) path_reference(load_scene(file, path_sets(sets)), assets, path_settings, ref_dir, label);
            for (auto& m : cfg["methods"])
                for (auto& params : expand_sweep(m.value("sweep", json()), where)) {
                    auto method = create_method(m["name"].get<std::string>());
                    method->configure(params);
                    bakes += cached_bake(*method, scene, assets, label, nullptr) ? 1 : 0;
                }
            spdlog::info("{}: references and bakes ready", label);
        }
        spdlog::info("--prepare: the references of {} and {} bake-backed rows are in {} and {}; rendered no row",
                     where, bakes, ref_dir.string(), cache_dir.string());
        return 0;
    }
    fs::create_directories(out / "images");
    const bool appending = opt.append && fs::exists(out / "results.csv");
    json old_manifest;
    if (appending) {
        std::ifstream mf(out / "manifest.json");
        try {
            old_manifest = json::parse(mf);
        } catch (const json::exception& e) {
            fail_file((out / "manifest.json").string(), "--append: not valid JSON: {}", e.what());
        }
    }
    std::ofstream csv(out / "results.csv", appending ? std::ios::app : std::ios::trunc);
    if (!csv) fail_file((out / "results.csv").string(), "cannot write");
    if (!appending) csv << "scene,method,params,device,width,height,lod,vertices,segments,timed_frames,warmup_frames,frame_ms,"
           "method_ms,method_memory_bytes,memory_bytes,offline_s,rmse_path,relmse_path,smape_path,flip_path,path_noise,"
           "path_below_noise,rmse_vis,relmse_vis,smape_vis,flip_vis,t_mae,t_p95,t_bias,t_pairs,t_hist,passes,image,"
           "heatmap,pass_sum_ms,frame_ms_min,frame_ms_max\n";
    gpu::Context ctx({opt.device, false});
    json manifest = {{"config", where}, {"device", ctx.device_name()}, {"scenes", json::array()}};
    if (appending) {
        if (old_manifest.value("device", "") != ctx.device_name())
            fail_file((out / "manifest.json").string(), "--append: its rows are from '{}', this run is on '{}'",
                      old_manifest.value("device", ""), ctx.device_name());
        manifest["scenes"] = old_manifest.value("scenes", json::array());
    }
    size_t rows = 0;
    const auto t_start = std::chrono::steady_clock::now();
    for (auto& sc : cfg["scenes"]) {
        auto run = open_scene(sc);
        if (!run) continue;
        auto& [file, label, sets, scene, assets] = *run;
        const auto crop = scene_crop(sc, scene, where);
        const bool lod = std::find(scene.effects.begin(), scene.effects.end(), "lod") != scene.effects.end();
        uint64_t vertices = 0;
        for (auto& g : assets.grooms) vertices += g.vertex_count();
        json info = {{"label", label}, {"file", file.string()}, {"width", scene.resolution.x},
                     {"height", scene.resolution.y}, {"crop", crop}, {"vertices", vertices}, {"lod", lod}};

        // The exact-visibility reference: its per-vertex table (cached) and the frame it shades.
        VisibilityReferenceTable exact_table = visibility_reference_table(scene, assets, cache_dir, label);
        Image ref_vis;
        {
            ExactVisibilityMethod exact;
            VisibilityStats st;
            st.rays = exact_table.rays, st.stopped = exact_table.stopped, st.time_s = exact_table.time_s;
            exact.set_table(unpack_visibility(exact_table), st);
            Renderer er(ctx, scene, assets, exact, RenderOptions{2, 0, 0, 1});
            ref_vis = er.render().image;
        }
        const fs::path vis_exr = ref_dir / fmt::format("{}-visibility-{}.exr", label, exact_table.scene_hash);
        if (!fs::exists(vis_exr)) {
            fs::create_directories(ref_dir);
            write_exr(vis_exr, ref_vis,
                      {{"kind", "visibility"}, {"scene", scene.name}, {"scene_hash", exact_table.scene_hash},
                       {"trace_s", fmt::format("{:.3f}", exact_table.time_s)},
                       {"rays", std::to_string(exact_table.rays)}, {"stopped_rays", std::to_string(exact_table.stopped)},
                       {"device", ctx.device_name()}},
                      true);
        }
        info["reference_visibility"] = vis_exr.string();
        info["exact_visibility_s"] = exact_table.time_s;
        info["exact_visibility_rays"] = exact_table.rays;
        const Image ref_vis_crop = crop_image(ref_vis, crop);
        write_png(out / "images" / (file_safe(label) + "_reference-visibility.png"), ref_vis_crop);
        info["reference_visibility_image"] = file_safe(label) + "_reference-visibility.png";
        if (save_exr) write_exr(out / "images" / (file_safe(label) + "_reference-visibility.exr"), ref_vis);
        std::vector<bool> shadow_light;
        for (auto& l : frame_lights(scene, 0.f)) shadow_light.push_back(l.radiance_shadows.w != 0.f);

        // The path-traced reference, at its own (integer fraction of the frame's) resolution.
        std::optional<PathReference> ref_path;
        if (with_path) {
            Scene pscene = load_scene(file, path_sets(sets));
            ref_path = path_reference(pscene, assets, path_settings, ref_dir, label);
            // Fails early (before any method runs) when the sizes do not divide.
            downsample_box(ref_vis, ref_path->image.width, ref_path->image.height, "the frame");
            const int f = ref_vis.width / ref_path->image.width;
            write_png(out / "images" / (file_safe(label) + "_reference-path.png"),
                      crop_image(ref_path->image, {crop[0] / f, crop[1] / f, crop[2] / f, crop[3] / f}));
            info["reference_path_image"] = file_safe(label) + "_reference-path.png";
            info["reference_path"] = ref_path->file.string();
            info["path_noise"] = ref_path->noise;
            info["path_halves_relmse"] = ref_path->halves_relmse;
            info["path_spp"] = ref_path->spp;
            info["path_batches"] = ref_path->batches;
            info["path_s"] = ref_path->time_s;
            info["path_width"] = ref_path->image.width;
            info["path_height"] = ref_path->image.height;
        } else {
            info["path_noise"] = nullptr;
        }

        for (auto& m : cfg["methods"]) {
            std::string name = m["name"];
            for (auto& params : expand_sweep(m.value("sweep", json()), where)) {
                auto method = create_method(name);
                method->configure(params);
                double bake_s = -1;
                // A bake-backed method with no file gets its bake from the cache (baked once
                // per scene and settings, at the sweep's highest order).
                cached_bake(*method, scene, assets, label, &bake_s);
                RenderOptions ro;
                ro.timed_frames = timed;
                ro.warmup_frames = warmup;
                ro.warmup_s = warmup_s;
                ro.every_vertex = true;  // the per-vertex error reads every vertex
                spdlog::info("[{}/{}] {}: {} {}", rows + 1, total_rows, label, name, params_label(params));
                Renderer r(ctx, scene, assets, *method, ro);
                RenderResult res = r.render();
                std::vector<uint32_t> vis;
                if (method->provides_visibility()) vis = gpu::download<uint32_t>(ctx, r.resources().get("light_visibility"));
                const TransmittanceError te =
                    transmittance_error(vis, exact_table.packed, exact_table.vertex_count, exact_table.stride, shadow_light);
                ImageMetrics mv =
                    compute_metrics(res.image, ref_vis, name, "visibility reference", FlipInput::linear_hdr, full_flip);
                std::optional<ImageMetrics> mp;
                if (ref_path) {
                    Image down = downsample_box(res.image, ref_path->image.width, ref_path->image.height, name);
                    mp = compute_metrics(down, ref_path->image, name, "path reference", FlipInput::linear_hdr, full_flip);
                }
                std::string stem = file_safe(label + "_" + name + "_" + params_label(params));
                const Image img_crop = crop_image(res.image, crop);
                write_png(out / "images" / (stem + ".png"), img_crop);
                write_png_display(out / "images" / (stem + "_heat.png"),
                                  make_error_heatmap(compute_flip(img_crop, ref_vis_crop).map, 1.f));
                if (save_exr) write_exr(out / "images" / (stem + ".exr"), res.image);
                double method_ms = 0;
                std::string passes;
                for (auto& p : res.passes) {
                    if (!passes.empty()) passes += ';';
                    passes += fmt::format("{}={:.4f}", p.name, p.ms);
                    if (p.owner == "method") method_ms += p.ms;
                }
                uint64_t mem = 0;
                for (auto& [k, v] : res.memory) mem += v;
                json rep = method->report();
                double offline_s = bake_s >= 0 ? bake_s
                                   : rep.contains("offline_s") && rep["offline_s"].is_number() ? rep["offline_s"].get<double>()
                                                                                                : 0.0;
                std::string hist;
                for (size_t b = 0; b < te.histogram.size(); ++b) {
                    if (b) hist += ';';
                    hist += std::to_string(te.histogram[b]);
                }
                auto flip_cell = [](double f) { return f < 0 ? std::string() : num(f); };
                csv << csv_escape(label) << "," << name << "," << csv_escape(params_label(params)) << ","
                    << csv_escape(ctx.device_name()) << "," << scene.resolution.x << "," << scene.resolution.y << ","
                    << (lod ? 1 : 0) << "," << vertices << "," << res.segments << "," << timed << "," << warmup << ","
                    << fmt::format("{:.4f},{:.4f}", res.gpu_frame_ms, method_ms) << "," << report_bytes(rep) << ","
                    << mem << "," << fmt::format("{:.3f}", offline_s) << ",";
                if (mp)
                    csv << num(mp->rmse) << "," << num(mp->relmse) << "," << num(mp->smape) << ","
                        << flip_cell(mp->flip_mean) << "," << num(ref_path->noise) << ","
                        << (mp->relmse < 2.0 * ref_path->noise ? 1 : 0) << ",";
                else
                    csv << ",,,,,,";
                csv << num(mv.rmse) << "," << num(mv.relmse) << "," << num(mv.smape) << "," << flip_cell(mv.flip_mean)
                    << "," << num(te.mae) << "," << num(te.p95) << "," << num(te.bias) << "," << te.pairs << ","
                    << hist << "," << csv_escape(passes) << "," << stem << ".png," << stem << "_heat.png,"
                    << fmt::format("{:.4f},{:.4f},{:.4f}", res.frame_ms, res.gpu_frame_ms_min, res.gpu_frame_ms_max) << "\n";
                csv.flush();
                ++rows;
                const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
                spdlog::info("  frame {:.3f} ms (method {:.3f}), relMSE vs exact {:.4g}, transmittance MAE {:.4f}; "
                             "{}/{} rows, {:.0f} s elapsed",
                             res.gpu_frame_ms, method_ms, mv.relmse, te.mae, rows, total_rows, el);
            }
        }
        manifest["scenes"].push_back(info);
        std::ofstream(out / "manifest.json") << manifest.dump(2) << "\n";  // kept current as scenes finish
    }
    std::ofstream(out / "manifest.json") << manifest.dump(2) << "\n";
    if (opt.plots) {
        std::string cmd = fmt::format("/usr/bin/python3 {}/experiments/figures/plot_accuracy.py {}", STRANDLAB_SOURCE_DIR, out.string());
        if (std::system(cmd.c_str()) != 0) spdlog::warn("plotting failed: {}", cmd);
    }
    spdlog::info("{} rows -> {}", rows, (out / "results.csv").string());
    return rows;
}

void add_experiment_command(CLI::App& app) {
    auto opt = std::make_shared<ExperimentOptions>();
    auto* cmd = app.add_subcommand("experiment", "Render a suite of scenes x methods x sweeps and compare with both references");
    cmd->add_option("config", opt->config, "Experiment config (JSON)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out", opt->out, "Output folder (default: the config's \"out\")");
    cmd->add_option("--device", opt->device, "Vulkan device name (substring; default lavapipe)");
    cmd->add_flag("!--no-plots", opt->plots, "Skip the plots");
    cmd->add_option("--scenes", opt->scenes, "Only these scene labels (comma-separated)")->delimiter(',');
    cmd->add_flag("--append", opt->append, "Add to the output folder's results.csv and manifest.json (same device)");
    cmd->add_flag("--prepare", opt->prepare,
                  "Make every reference and bake the rows read (into the config's references folder and cache) and "
                  "render no row; then time the rows in a second run, whose process has done no long CPU work (on an "
                  "NVIDIA GPU such a process can run its frames at the idle clock)");
    cmd->callback([opt] { run_experiment(*opt); });
}

}  // namespace strandlab
