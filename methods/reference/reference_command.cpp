// `strandlab reference`: renders a path-traced reference batch (EXR + PNG preview + JSON
// record); with --kind visibility the exact-visibility reference (the pipeline's frame with
// exactly traced light visibility, same files); or with --benchmark compares the path
// tracer's ray throughput against raw Embree queries on the same scene in the same run.
#include <time.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "methods/reference/commands.h"
#include "methods/reference/embree_scene.h"
#include "methods/reference/exact_visibility_method.h"
#include "methods/reference/path_tracer.h"
#include "methods/reference/sampling.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/core/scene.h"
#include "pipeline/io/image_io.h"
#include "pipeline/io/offline/exr_io.h"
#include "pipeline/renderer.h"

namespace strandlab {

namespace {

constexpr uint32_t kMinReferenceDepth = 32;  // DESIGN.md: multiple scattering, depth >= 32

struct ReferenceArgs {
    std::filesystem::path scene;
    uint32_t spp = 64;
    uint64_t seed = 1;
    std::filesystem::path out;
    std::string kind = "path";
    std::vector<std::string> overrides;
    uint32_t max_depth = 64;
    float frame = 0.f;
    uint32_t threads = 0;
    bool benchmark = false;
    std::string device;  // visibility: Vulkan device of the pipeline's frame
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Process CPU time (all threads): on a shared machine, rays per CPU-second is the number
// that other jobs disturb least.
double cpu_seconds() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Timing {
    double wall_s = 0, cpu_s = 0;
};

// What a reference's kind adds to the common record (EXR attributes and JSON).
struct ReferenceRecord {
    double time_s = 0.0, build_s = 0.0;
    uint64_t rays = 0;
    double rays_per_s = 0.0;
    ExrAttributes attrs;
    nlohmann::json json = nlohmann::json::object();
};

void write_reference(const ReferenceArgs& a, const Scene& scene, const Image& img, const ReferenceRecord& rec) {
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (ec) fail_file(a.out.string(), "cannot create the output folder: {}", ec.message());
    const std::string hash = scene_hash(scene);
    ExrAttributes attrs{{"kind", a.kind},
                        {"scene", scene.name},
                        {"scene_hash", hash},
                        {"frame", fmt::format("{}", a.frame)},
                        {"time_s", fmt::format("{}", rec.time_s)},
                        {"rays", std::to_string(rec.rays)},
                        {"rays_per_s", fmt::format("{}", rec.rays_per_s)}};
    for (auto& [k, v] : rec.attrs) attrs[k] = v;
    write_exr(a.out / "reference.exr", img, attrs, /*half=*/false);
    write_png(a.out / "reference.png", img);

    nlohmann::json j;
    j["kind"] = a.kind;
    j["scene"] = scene.name;
    j["scene_file"] = scene.path.string();
    j["scene_hash"] = hash;
    j["resolution"] = {img.width, img.height};
    j["frame"] = a.frame;
    j["threads"] = a.threads ? int(a.threads) : tbb::this_task_arena::max_concurrency();
    j["time_s"] = rec.time_s;
    j["build_s"] = rec.build_s;
    j["rays"] = rec.rays;
    j["rays_per_s"] = rec.rays_per_s;
    for (auto& [k, v] : rec.json.items()) j[k] = v;
    j["scene_json"] = scene.json;
    const auto json_path = a.out / "reference.json";
    std::ofstream f(json_path);
    f << j.dump(2) << "\n";
    if (!f) fail_file(json_path.string(), "cannot write");
}

ReferenceRecord path_record(const ReferenceArgs& a, const PathTracerStats& st) {
    ReferenceRecord r;
    r.time_s = st.time_s, r.build_s = st.build_s, r.rays = st.rays(), r.rays_per_s = st.rays_per_s();
    r.attrs = {{"spp", std::to_string(a.spp)},
               {"seed", std::to_string(a.seed)},
               {"max_depth", std::to_string(a.max_depth)}};
    r.json = {{"spp", a.spp},
              {"seed", a.seed},
              {"max_depth", a.max_depth},
              {"camera_rays", st.camera_rays},
              {"bounce_rays", st.bounce_rays},
              {"shadow_rays", st.shadow_rays}};
    return r;
}

// The exact-visibility reference: the pipeline's own frame (one, spp 1) with every light's
// visibility traced exactly (exact_visibility_method.h). time_s and rays are the trace's.
// Under skinning or simulation the frame's pose is traced, not the rest pose: the frames from
// 0 run first (the simulation integrates them), then the pose they leave is traced and the
// frame runs again with its table.
void run_visibility_reference(const ReferenceArgs& a, const Scene& scene, const SceneAssets& assets) {
    const bool moving = scene.traits().hair_moves();
    VisibilityOptions vo;
    vo.frame = a.frame, vo.threads = a.threads, vo.progress = true;
    VisibilityStats st;
    ExactVisibilityMethod method;
    method.configure({{"threads", a.threads}});
    method.set_frame(a.frame);
    if (moving) {
        method.defer_to_pose(scene, assets);  // traced below, once the frames have run
    } else {
        method.set_table(compute_exact_visibility(scene, assets, vo, &st), st);
    }

    gpu::Context ctx({a.device, false});
    RenderOptions ro;
    ro.frame = a.frame, ro.warmup_frames = 0, ro.timed_frames = 1;
    Renderer renderer(ctx, scene, assets, method, ro);
    if (moving) {
        for (float f = 0.f; f < a.frame; f += 1.f) renderer.run_frame(f);
        renderer.run_frame(a.frame);
        method.trace_current_pose(ctx, renderer, scene, assets, a.frame);
        st = method.stats();
    }
    std::vector<gpu::PassTime> passes = renderer.run_frame(a.frame);
    Image img = renderer.read_image();
    for (size_t i = 0; i < img.data.size(); ++i)
        if (!std::isfinite(img.data[i]))
            fail("reference --kind visibility of '{}' produced a non-finite pixel value (pixel {}): a bug, please "
                 "report it", a.scene.string(), i / 3);

    ReferenceRecord r;
    r.time_s = st.time_s, r.build_s = st.build_s, r.rays = st.rays, r.rays_per_s = st.rays_per_s();
    r.attrs = {{"spp", "1"}, {"device", ctx.device_name()}};
    double frame_ms = 0;
    nlohmann::json pj = nlohmann::json::array();
    for (auto& p : passes) {
        pj.push_back({{"name", p.name}, {"ms", p.ms}});
        frame_ms += p.ms;
    }
    r.json = {{"spp", 1},
              {"device", ctx.device_name()},
              {"queries", st.queries},
              {"crossings", st.crossings},
              {"stopped_rays", st.stopped},
              {"stop_below", vo.stop_below},
              {"pose", moving ? "traced at the frame's skinned/simulated positions" : "rest (static scene)"},
              {"vertices", method.report()["vertices"]},
              {"lights", renderer.setup().light_count},
              {"passes", pj},
              {"frame_ms", frame_ms},
              {"method_report", method.report()}};
    write_reference(a, scene, img, r);
    spdlog::info("reference {} (visibility): {} rays in {:.2f} s ({:.3f} Mrays/s) -> {}", scene.name, st.rays,
                 st.time_s, st.rays_per_s() * 1e-6, (a.out / "reference.exr").string());
}

// Times a batch of independent queries over `threads` threads.
template <typename Fn>
Timing time_parallel(size_t n, uint32_t threads, Fn&& fn) {
    tbb::task_arena arena(threads ? int(threads) : tbb::task_arena::automatic);
    arena.initialize();  // start the workers outside the timed region
    double c0 = cpu_seconds();
    auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
            enable_ftz_daz();
            for (size_t i = r.begin(); i < r.end(); ++i) fn(i);
        });
    });
    return {seconds_since(t0), cpu_seconds() - c0};
}


// Path tracer rays/s against raw rtcIntersect1/rtcOccluded1 on rays prepared beforehand:
// camera rays through random pixel positions, and incoherent rays leaving hair hit points
// in uniformly random directions (skipping their own strand, as the path tracer does).
void run_benchmark(const ReferenceArgs& a, const Scene& scene, const SceneAssets& assets) {
    auto t0 = std::chrono::steady_clock::now();
    EmbreeScene es(scene, assets);
    double build_s = seconds_since(t0);
    fmt::print("scene {}: {}x{}, {} curve segments, {} triangles; BVH build {:.3f} s\n", scene.name,
               scene.resolution.x, scene.resolution.y, es.segment_count(), es.triangle_count(), build_s);

    PathTracerOptions opt;
    opt.spp = a.spp, opt.seed = a.seed, opt.max_depth = a.max_depth, opt.frame = a.frame, opt.threads = a.threads;
    PathTracerStats pt;
    double c0 = cpu_seconds();
    render_path_traced(es, scene, assets, opt, &pt);
    const Timing pt_time{pt.time_s, cpu_seconds() - c0};

    // Raw queries: as many as the path tracer traced, capped to keep the run short.
    const size_t n = std::clamp<size_t>(pt.rays() / 2, 1 << 16, 1 << 21);
    const CameraMatrices cam = camera_matrices(scene, a.frame);
    std::vector<RTCRayHit> camera_hits(n);
    for (size_t i = 0; i < n; ++i) {
        Rng rng(i, 0, a.seed ^ 0xbe9c4a11u);
        glm::vec2 pos = rng.uniform2() * glm::vec2(scene.resolution);
        CameraRay r = camera_ray(cam, scene.resolution, pos);
        camera_hits[i] = es.embree_ray(r.origin, r.direction);
    }
    const Timing camera_t = time_parallel(n, a.threads, [&](size_t i) {
        EmbreeScene::FilterContext ctx;
        EmbreeScene::init_context(ctx, {});
        rtcIntersect1(es.handle(), &ctx.rtc, &camera_hits[i]);
    });

    std::vector<Hit> starts;
    for (const RTCRayHit& rh : camera_hits) {
        Hit h = es.make_hit(rh);
        if (h.kind == Hit::Kind::Hair) starts.push_back(h);
    }
    fmt::print("path tracer: {} spp, max depth {}, {} threads; rays: camera {}, bounce {}, shadow {}\n\n", a.spp,
               a.max_depth, a.threads ? int(a.threads) : tbb::this_task_arena::max_concurrency(), pt.camera_rays,
               pt.bounce_rays, pt.shadow_rays);
    fmt::print("{:<46} {:>10} {:>8} {:>8} {:>9} {:>11}\n", "query", "rays", "wall s", "CPU s", "Mrays/s",
               "Mrays/CPU-s");
    auto row = [](const std::string& name, double rays, Timing t) {
        fmt::print("{:<46} {:>10.0f} {:>8.3f} {:>8.3f} {:>9.3f} {:>11.3f}\n", name, rays, t.wall_s, t.cpu_s,
                   t.wall_s > 0 ? rays / t.wall_s * 1e-6 : 0.0, t.cpu_s > 0 ? rays / t.cpu_s * 1e-6 : 0.0);
    };
    row("path tracer", double(pt.rays()), pt_time);
    row("raw rtcIntersect1, camera rays", double(n), camera_t);
    if (starts.empty()) {
        fmt::print("no camera ray hits hair: incoherent rays and the ratio are not measured\n");
        return;
    }
    std::vector<RTCRayHit> incoherent(n);
    std::vector<SkipStrand> skips(n);
    for (size_t i = 0; i < n; ++i) {
        const Hit& h = starts[i % starts.size()];
        Rng rng(i, 1, a.seed ^ 0x7f4a7c15u);
        incoherent[i] = es.embree_ray(h.p, sample_uniform_sphere(rng.uniform2()));
        skips[i] = h.skip();
    }
    std::vector<RTCRayHit> work = incoherent;
    const Timing isect_t = time_parallel(n, a.threads, [&](size_t i) {
        EmbreeScene::FilterContext ctx;
        EmbreeScene::init_context(ctx, skips[i]);
        rtcIntersect1(es.handle(), &ctx.rtc, &work[i]);
    });
    const Timing occl_t = time_parallel(n, a.threads, [&](size_t i) {
        EmbreeScene::FilterContext ctx;
        EmbreeScene::init_context(ctx, skips[i]);
        rtcOccluded1(es.handle(), &ctx.rtc, &incoherent[i].ray);
    });
    row("raw rtcIntersect1, incoherent from hair hits", double(n), isect_t);
    row("raw rtcOccluded1, incoherent from hair hits", double(n), occl_t);
    // The raw time of the path tracer's own ray mix: camera rays at the camera rate,
    // bounces at the incoherent intersect rate, shadow rays at the occluded rate.
    auto mix = [&](double Timing::*m) {
        return (pt.camera_rays * (camera_t.*m) + pt.bounce_rays * (isect_t.*m) + pt.shadow_rays * (occl_t.*m)) /
               double(n);
    };
    const Timing mix_t{mix(&Timing::wall_s), mix(&Timing::cpu_s)};
    row("raw, the path tracer's ray mix", double(pt.rays()), mix_t);
    fmt::print("\npath tracer / raw throughput: {:.0f}% by wall time, {:.0f}% by CPU time (target >= 70%)\n",
               100.0 * mix_t.wall_s / pt_time.wall_s, 100.0 * mix_t.cpu_s / pt_time.cpu_s);
}

void run_reference(const ReferenceArgs& a) {
    const bool visibility = a.kind == "visibility";
    if (visibility && a.benchmark)
        fail("reference --benchmark measures the path tracer; --kind visibility records its rays/s in reference.json");
    if (!visibility && a.max_depth < kMinReferenceDepth)
        fail("reference --max-depth {}: a reference needs at least {} bounces (multiple scattering)", a.max_depth,
             kMinReferenceDepth);
    if (!visibility && a.spp == 0) fail("reference --spp 0: need at least one sample per pixel");
    if (!a.benchmark && a.out.empty()) fail("reference: --out DIR is required (unless --benchmark)");
    const Scene scene = load_scene(a.scene, a.overrides);
    if (a.frame < 0.f || a.frame > float(scene.frames - 1))
        fail_file(a.scene.string(), "--frame {} is outside the scene's frames [0, {}]", a.frame, scene.frames - 1);
    const SceneAssets assets = load_assets(scene);
    if (a.benchmark) {
        run_benchmark(a, scene, assets);
        return;
    }
    if (visibility) {
        run_visibility_reference(a, scene, assets);
        return;
    }

    PathTracerOptions opt;
    opt.spp = a.spp, opt.seed = a.seed, opt.max_depth = a.max_depth, opt.frame = a.frame, opt.threads = a.threads;
    opt.progress = true;
    PathTracerStats st;
    Image img = render_path_traced(scene, assets, opt, &st);
    write_reference(a, scene, img, path_record(a, st));
    spdlog::info("reference {}: {} spp in {:.2f} s ({:.3f} Mrays/s) -> {}", scene.name, a.spp, st.time_s,
                 st.rays_per_s() * 1e-6, (a.out / "reference.exr").string());
}

}  // namespace

void add_reference_command(CLI::App& app) {
    auto args = std::make_shared<ReferenceArgs>();
    CLI::App* cmd = app.add_subcommand(
        "reference", "Render a reference: a path-traced batch, or --kind visibility (EXR, PNG preview, JSON)");
    cmd->add_option("scene", args->scene, "Scene file (JSON)")->required();
    cmd->add_option("--spp", args->spp, "Samples per pixel (default 64; --benchmark: 4)");
    cmd->add_option("--seed", args->seed, "Seed; batches with different seeds merge exactly")->capture_default_str();
    cmd->add_option("--out", args->out, "Output folder: reference.exr, reference.png, reference.json");
    cmd->add_option("--kind", args->kind,
                    "path: path-traced; visibility: the pipeline's frame with exactly traced light visibility "
                    "(one frame, spp 1)")
        ->check(CLI::IsMember({"path", "visibility"}))
        ->capture_default_str();
    cmd->add_option("--set", args->overrides, "Scene override key.path=value (repeat --set for each)")
        ->allow_extra_args(false);
    cmd->add_option("--max-depth", args->max_depth, "Maximum scattering events per path (>= 32)")
        ->capture_default_str();
    cmd->add_option("--frame", args->frame, "Frame of an animated scene")->capture_default_str();
    cmd->add_option("--threads", args->threads, "Threads (0: all)")->capture_default_str();
    cmd->add_option("--device", args->device, "--kind visibility: Vulkan device for the frame (default lavapipe)");
    cmd->add_flag("--benchmark", args->benchmark,
                  "Print the path tracer's rays/s against raw Embree queries on the same scene; writes nothing");
    cmd->callback([args, cmd] {
        ReferenceArgs a = *args;
        if (a.benchmark && cmd->count("--spp") == 0) a.spp = 4;
        run_reference(a);
    });
}

}  // namespace strandlab
