#include "pipeline/app/render_command.h"

#include <chrono>
#include <cstdint>
#include <fstream>

#include <spdlog/spdlog.h>

#include "pipeline/app/commands.h"
#include "pipeline/app/frame_outputs.h"
#include "pipeline/app/output.h"
#include "pipeline/app/pipeline_stats_report.h"
#include "pipeline/app/set_overrides.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/io/image_io.h"
#include "pipeline/renderer.h"

namespace strandlab {

nlohmann::json run_render(const RenderRequest& req) {
    auto method = create_method(req.method);
    const SetOverrides set = split_set_overrides(req.sets, *method);
    method->configure(set.method);
    RenderOptions options;
    apply_pipeline_params(options, set.pipeline);
    Scene scene = load_scene(req.scene, set.scene);
    options.timed_frames = req.timed_frames;
    options.warmup_frames = req.warmup_frames;
    options.warmup_s = req.warmup_s;

    auto t0 = std::chrono::steady_clock::now();
    spdlog::info("loading assets of {}", req.scene.string());
    SceneAssets assets = load_assets(scene);
    double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    gpu::Context ctx({req.device, req.validation, req.pipeline_stats});
    spdlog::info("rendering '{}' with {} on {} ({}x{})", scene.name, req.method, ctx.device_name(), scene.resolution.x,
                 scene.resolution.y);
    Renderer renderer(ctx, scene, assets, *method, options);
    std::filesystem::create_directories(req.out_dir);
    const int frames = req.frames > 0 ? req.frames : int(scene.frames);
    std::map<std::string, std::string> seq_attrs{{"method", req.method}, {"device", ctx.device_name()}, {"scene", scene.name}};
    RenderResult r;
    nlohmann::json sequence;
    AtlasReport atlas;
    if (frames > 1 || req.frames > 0) {
        sequence = render_frames(ctx, renderer, frames, req.out_dir / req.method, seq_attrs, r, atlas);
    } else {
        r = renderer.render();
        atlas.add(renderer.read_atlas_frame());  // after the timed frames, outside them
    }
    // Once per render (a sequence warns with its worst frame), never per frame.
    for (const std::string& w : atlas.warnings()) spdlog::warn("{}", w);
    spdlog::info("{}", atlas.summary());
    for (size_t i = 0; i < r.image.data.size(); ++i)
        if (!std::isfinite(r.image.data[i]))
            fail("render of '{}' with {} produced a non-finite pixel value (pixel {}): a bug, please report it",
                 req.scene.string(), req.method, i / 3);
    if (ctx.validation && ctx.validation_messages > 0)
        fail("the Vulkan validation layer reported {} messages", int(ctx.validation_messages));

    std::filesystem::create_directories(req.out_dir);
    auto stem = req.out_dir / req.method;
    nlohmann::json j;
    j["method"] = req.method;
    j["description"] = method->description();
    j["parameters"] = method->params();
    j["pipeline"] = {{"alpha_degree", options.alpha_degree},
                     {"every_vertex", options.every_vertex},
                     {"shaded_format", options.shaded_format == shader::SHADED_RGB9E5 ? "rgb9e5" : "float"},
                     {"raster_order", options.raster_order == RasterOrder::Cull ? "cull" : "bucket"},
                     {"atlas_pixels", renderer.setup().atlas_pixels},
                     {"timed_frames", options.timed_frames},
                     {"warmup_frames", options.warmup_frames}, {"warmup_s", options.warmup_s}};
    j["scene"] = {{"file", req.scene.string()}, {"name", scene.name}, {"resolution", {scene.resolution.x, scene.resolution.y}}};
    j["scene_json"] = scene.json;
    j["device"] = ctx.device_name();
    j["passes"] = nlohmann::json::array();
    for (auto& p : r.passes) j["passes"].push_back({{"name", p.name}, {"ms", p.ms}, {"owner", p.owner}});
    j["dropped_passes"] = r.dropped_passes;  // passes whose outputs nothing read
    // The compiled graph: each pass in frame order with the resources it reads and writes,
    // which are what ordered it (PassGraph::compile).
    j["graph"] = nlohmann::json::array();
    for (auto& p : renderer.graph().passes())
        j["graph"].push_back({{"name", p->name()}, {"reads", p->inputs()}, {"writes", p->outputs()}});
    j["frame_ms"] = r.frame_ms;          // sum of the pass medians
    j["gpu_frame_ms"] = r.gpu_frame_ms;  // median of the measured frames
    j["memory"] = r.memory;
    j["memory_owner"] = r.memory_owner;
    // Each buffer's size rule: unit, units, bytes each (Resources::create).
    nlohmann::json rules = nlohmann::json::object();
    for (const auto& [name, rule] : r.memory_rule)
        rules[name] = {{"unit", size_unit_name(rule.unit)}, {"count", rule.count}, {"bytes_each", rule.each}};
    j["memory_rule"] = rules;
    // The device's bytes: the aliased transients once, as their shared heap.
    uint64_t total = r.alias_heap_bytes;
    for (auto& [k, v] : r.memory)
        if (!r.alias_offsets.count(k)) total += v;
    j["memory_total_bytes"] = total;
    j["memory_aliased"] = {{"heap_bytes", r.alias_heap_bytes}, {"offsets", r.alias_offsets}};
    j["segments"] = r.segments;
    {
        // What shade and the method's per-vertex pass ran on in the last frame (the vertex list).
        auto args = gpu::download<glm::uvec4>(ctx, renderer.resources().get("vertex_list_args"));
        uint64_t listed = 0, drawn = 0;
        for (size_t m = 0; m < renderer.setup().models.size() && m < args.size(); ++m) {
            listed += args[m].w;
            drawn += renderer.setup().models[m].vertex_count;
        }
        j["shaded_vertices"] = {{"listed", listed}, {"of", drawn}, {"every_vertex", options.every_vertex}};
    }
    j["atlas"] = atlas.json();
    j["asset_load_s"] = load_s;
    if (req.pipeline_stats) j["pipeline_statistics"] = pipeline_statistics_json(ctx);
    j["method_report"] = method->report();
    j["effects"] = {{"ran", renderer.graph().effect_names()}, {"report", renderer.effect_report()}};
    j["composition"] = {{"order", renderer.composition_report()},
                        {"hair_bias", scene.composition.hair_bias},
                        {"facial_first", scene.composition.facial_first}};

    std::map<std::string, std::string> attrs{{"method", req.method}, {"device", ctx.device_name()}, {"scene", scene.name}};
    auto linear = write_linear_image(stem, r.image, attrs);
    write_png(stem.string() + ".png", r.image);
    j["image"] = linear.filename().string();
    if (!sequence.is_null()) j.update(sequence);  // "frames" (per-frame pass times) and "temporal"
    else if (renderer.resources().has("motion"))
        j["motion"] = write_motion_images(stem.string() + "_motion", capture_frame(ctx, renderer), attrs);
    std::ofstream(stem.string() + ".json") << j.dump(2) << "\n";
    spdlog::info("{}: frame {:.2f} ms on {}, {} segments -> {}", req.method, r.frame_ms, ctx.device_name(), r.segments,
                 linear.string());
    return j;
}

void add_render_command(CLI::App& app) {
    auto req = std::make_shared<RenderRequest>();
    auto* cmd = app.add_subcommand("render", "Render a scene with one visibility method: DIR/METHOD.{exr,png,json}");
    cmd->add_option("scene", req->scene, "Scene file (JSON)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--method", req->method, "Visibility method (see `strandlab methods`)")->capture_default_str();
    cmd->add_option("--out", req->out_dir, "Output folder")->required();
    cmd->add_option("--device", req->device, "Vulkan device name (substring; default lavapipe)");
    cmd->add_option("--set", req->sets,
                    "key=value: a method parameter (or method.KEY), pipeline.alpha_degree / pipeline.atlas_tiles / pipeline.every_vertex / pipeline.raster_order / pipeline.shaded_format, "
                    "or a scene key path (camera.fov_y_deg=20, resolution=256,256)");
    cmd->add_option("--frames-timed", req->timed_frames, "Frames timed (median reported)")->capture_default_str()->check(CLI::Range(1, 1000));
    cmd->add_option("--warmup", req->warmup_frames, "Warm-up frames before timing")->capture_default_str()->check(CLI::Range(0, 1000));
    cmd->add_option("--warmup-s", req->warmup_s, "Warm-up also lasts at least this many seconds (GPU clocks rise)")
        ->capture_default_str()->check(CLI::Range(0.0, 600.0));
    cmd->add_option("--frames", req->frames,
                    "Render frames 0..N-1 of the animation: DIR/METHOD_fNNNN.* per frame, per-frame pass times and "
                    "temporal stability in the JSON (default: the scene's `frames` when > 1)")
        ->check(CLI::Range(1, 100000));
    cmd->add_flag("--validation", req->validation, "Enable the Vulkan validation layer (fails on any message)");
    cmd->add_flag("--pipeline-stats", req->pipeline_stats,
                  "Report each compute pipeline's compiler statistics (register count, ...) where the driver has "
                  "VK_KHR_pipeline_executable_properties");
    cmd->callback([req] { run_render(*req); });
}

}  // namespace strandlab
