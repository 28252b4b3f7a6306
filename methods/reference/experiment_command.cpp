#include <chrono>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "methods/reference/experiment.h"
#include "methods/reference/flip.h"
#include "methods/reference/metrics.h"
#include "methods/reference/path_tracer.h"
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

// Path-traced reference of a scene, cached by scene hash (references are expensive: render
// once, commit under results/references/, reuse).
Image path_reference(const Scene& scene, const SceneAssets& assets, const json& cfg, const fs::path& dir,
                     const std::string& label, json& info) {
    std::string hash = scene_hash(scene);
    fs::path file = dir / fmt::format("{}-path-{}.exr", label, hash);
    info["path_reference"] = file.string();
    if (fs::exists(file)) {
        ExrAttributes attrs;
        Image img = read_exr(file, &attrs);
        info["path_reference_spp"] = attrs.count("spp") ? attrs["spp"] : "?";
        return img;
    }
    PathTracerOptions o;
    o.spp = cfg.value("spp", 64u);
    o.seed = cfg.value("seed", 1u);
    o.max_depth = cfg.value("max_depth", 32u);
    o.progress = true;
    spdlog::info("path-traced reference of '{}' at {} spp (cached as {})", label, o.spp, file.string());
    auto t0 = std::chrono::steady_clock::now();
    PathTracerStats st;
    Image img = render_path_traced(scene, assets, o, &st);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fs::create_directories(dir);
    write_exr(file, img,
              {{"kind", "path"}, {"scene", scene.name}, {"scene_hash", hash}, {"spp", std::to_string(o.spp)},
               {"seed", std::to_string(o.seed)}, {"max_depth", std::to_string(o.max_depth)},
               {"time_s", fmt::format("{:.3f}", s)}},
              true);
    info["path_reference_spp"] = std::to_string(o.spp);
    return read_exr(file);  // the committed (half) image, so a rerun sees the same reference
}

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
    check_keys(cfg, {"name", "out", "scenes", "methods", "set", "references", "timed_frames", "warmup_frames"}, where, "");
    fs::path base = opt.config.parent_path();
    // Paths in the config are relative to the config file.
    auto rel = [&](const fs::path& p) { return p.is_absolute() ? p : (base / p).lexically_normal(); };
    fs::path out = opt.out.empty() ? rel(cfg.value("out", "experiment-results")) : opt.out;
    json refs = cfg.value("references", json::object());
    check_keys(refs, {"dir", "path", "visibility"}, where, "references");
    fs::path ref_dir = refs.contains("dir") ? rel(refs["dir"].get<std::string>()) : out / "references";
    json path_cfg = refs.value("path", json::object());
    check_keys(path_cfg, {"spp", "seed", "max_depth"}, where, "references.path");
    std::vector<std::string> global_sets = cfg.value("set", std::vector<std::string>{});
    if (!cfg.contains("scenes") || !cfg["scenes"].is_array() || cfg["scenes"].empty())
        fail_file(where, "\"scenes\" must be a non-empty list");
    if (!cfg.contains("methods") || !cfg["methods"].is_array() || cfg["methods"].empty())
        fail_file(where, "\"methods\" must be a non-empty list");
    for (auto& m : cfg["methods"]) {
        check_keys(m, {"name", "sweep", "set"}, where, "methods[]");
        create_method(m.at("name").get<std::string>());  // unknown names fail before any work
    }
    fs::create_directories(out / "images");
    std::ofstream csv(out / "results.csv");
    csv << "scene,method,params,rmse_path,relmse_path,smape_path,flip_path,rmse_vis,relmse_vis,smape_vis,flip_vis,"
           "frame_ms,method_ms,passes,memory_bytes,method_memory_bytes,offline_s,segments,device,image\n";
    json manifest = {{"config", where}, {"scenes", json::array()}};
    size_t rows = 0;
    gpu::Context ctx({opt.device, false});
    for (auto& sc : cfg["scenes"]) {
        check_keys(sc, {"file", "label", "set"}, where, "scenes[]");
        fs::path file = base / sc.at("file").get<std::string>();
        std::string label = sc.value("label", file.stem().string());
        std::vector<std::string> sets = global_sets;
        for (auto& s : sc.value("set", std::vector<std::string>{})) sets.push_back(s);
        Scene scene = load_scene(file, sets);
        SceneAssets assets = load_assets(scene);
        json info = {{"label", label}, {"file", file.string()}};
        Image ref_path = path_reference(scene, assets, path_cfg, ref_dir, label, info);
        // The exact-visibility reference: the pipeline's shading with exactly traced visibility.
        auto exact = create_method("exact-visibility");
        Renderer exact_r(ctx, scene, assets, *exact, RenderOptions{2, 0, 0, 1});
        Image ref_vis = exact_r.render().image;
        write_png(out / "images" / (file_safe(label) + "_reference-path.png"), ref_path);
        write_png(out / "images" / (file_safe(label) + "_reference-visibility.png"), ref_vis);
        for (auto& m : cfg["methods"]) {
            std::string name = m["name"];
            for (auto& params : expand_sweep(m.value("sweep", json()), where)) {
                auto method = create_method(name);
                method->configure(params);
                RenderOptions ro;
                ro.timed_frames = cfg.value("timed_frames", 3);
                ro.warmup_frames = cfg.value("warmup_frames", 1);
                spdlog::info("{}: {} {}", label, name, params_label(params));
                Renderer r(ctx, scene, assets, *method, ro);
                RenderResult res = r.render();
                ImageMetrics mp = compute_metrics(res.image, ref_path, name, "path reference");
                ImageMetrics mv = compute_metrics(res.image, ref_vis, name, "visibility reference");
                std::string stem = file_safe(label + "_" + name + "_" + params_label(params));
                write_png(out / "images" / (stem + ".png"), res.image);
                write_png_display(out / "images" / (stem + "_flip.png"),
                                  make_error_heatmap(compute_flip(res.image, ref_path).map, 1.f));
                double method_ms = 0;
                std::string passes;
                std::set<std::string> frame_passes{"clear", "transform", "mesh_raster", "mesh_shade", "atlas_alloc",
                                                   "raster", "shade", "compose"};
                for (auto& p : res.passes) {
                    passes += (passes.empty() ? "" : ";") + fmt::format("{}={:.3f}", p.name, p.ms);
                    if (!frame_passes.count(p.name)) method_ms += p.ms;
                }
                uint64_t mem = 0;
                for (auto& [k, v] : res.memory) mem += v;
                json rep = method->report();
                csv << csv_escape(label) << "," << name << "," << csv_escape(params_label(params)) << ","
                    << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", mp.rmse, mp.relmse, mp.smape,
                                   mp.flip_mean, mv.rmse, mv.relmse, mv.smape, mv.flip_mean)
                    << "," << fmt::format("{:.4f},{:.4f}", res.frame_ms, method_ms) << "," << csv_escape(passes) << ","
                    << mem << "," << report_bytes(rep) << ","
                    << fmt::format("{:.3f}", rep.contains("offline_s") && rep["offline_s"].is_number() ? rep["offline_s"].get<double>() : 0.0) << "," << res.segments << ","
                    << csv_escape(ctx.device_name()) << "," << stem << ".png\n";
                csv.flush();
                ++rows;
            }
        }
        manifest["scenes"].push_back(info);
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
    cmd->callback([opt] { run_experiment(*opt); });
}

}  // namespace strandlab
