// `strandlab bench raster SCENE`: the raster pass of one frame, timed in one run for the
// talk's rasterizer (64-bit per-fragment rule, flattened loop, bucket-sorted list, Morton
// order per workgroup; the first row, the raster pass's default until the H200 measurement
// chose the 32-bit rule in the naive loop, pipeline/stages/raster.h) and every variant of rule (64-bit, 32-bit incremental), loop (naive 2D,
// flattened, flattened with pixel-request stacks) and order (sorted, cull order), against a
// speed-of-light kernel doing the same atomic writes to the same atlas addresses without the
// geometry (DESIGN.md, "Performance measurement"). Ratios side by side, and whether each
// variant's atlas equals the first row's bit for bit.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "pipeline/app/pipeline_stats_report.h"
#include "pipeline/app/commands.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/gpu/timer.h"
#include "pipeline/renderer.h"
#include "pipeline/stages/raster.h"
#include "pipeline/stages/raster_work.h"
#include "shared/push_constants.h"

namespace strandlab {

namespace {

struct BenchRequest {
    std::filesystem::path scene;
    std::string device;
    std::vector<std::string> sets;
    int repeat = 7;
    float frame = 0.f;
    uint32_t atlas_tiles = 0;
    std::vector<std::string> only;  // keep the variants whose label contains one of these
    bool pipeline_stats = false;    // print every program's compiler statistics after the table
};

struct Variant {
    std::string label;
    RasterVariant v;
    const char* list;  // buffer of segments, or nullptr: every segment
};

void clear_atlas(VkCommandBuffer cmd, Resources& res, uint32_t atlas_pixels) {
    auto& atlas = res.get("atlas");
    VkDeviceSize layers = VkDeviceSize(atlas_pixels) * 4 * shader::ATLAS_LAYERS;
    vkCmdFillBuffer(cmd, atlas.buffer, 0, layers, shader::PAYLOAD_EMPTY);
    vkCmdFillBuffer(cmd, atlas.buffer, layers, VkDeviceSize(atlas_pixels) * 4, 0u);
    gpu::compute_barrier(cmd);
}

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

void run_raster_bench(const BenchRequest& req) {
    Scene scene = load_scene(req.scene, req.sets);
    // The variants draw the cull pass's lists: culling is on whatever the scene says.
    if (!scene.traits().culls()) scene.effects.push_back("occlusion-culling");
    SceneAssets assets = load_assets(scene);
    gpu::Context ctx({req.device, false, req.pipeline_stats});
    auto method = create_method("unshadowed");
    RenderOptions opt;
    opt.alias_transients = false;  // the raster variants re-read the frame's segment lists after it
    opt.atlas_tiles = req.atlas_tiles;
    opt.frame = req.frame;
    Renderer renderer(ctx, scene, assets, *method, opt);
    renderer.run_frame(req.frame);
    Resources& res = renderer.resources();
    const FrameSetup& setup = renderer.setup();

    uint64_t visible = 0, total = 0;
    {
        auto state = gpu::download<uint32_t>(ctx, res.get("cull_state"));
        for (size_t m = 0; m < setup.models.size(); ++m) {
            visible += state[cull_visible_index(uint32_t(m))];
            total += setup.models[m].segment_count;
        }
    }
    // Fragment captures for the speed-of-light kernel (8 bytes per fragment), one per order.
    uint64_t cap_bytes = std::min<uint64_t>(ctx.props.limits.maxStorageBufferRange, 1ull << 30);
    cap_bytes = std::min<uint64_t>(cap_bytes, 16 + (uint64_t(64) << 20) * 8) & ~uint64_t(15);
    uint32_t capacity = uint32_t((cap_bytes - 16) / 8);
    // The lane orders a row can draw in, each replayed in its own order: the list, and the
    // workgroups' Morton sort of it. A capture buffer is made for each order a row uses.
    struct Order {
        const char* name;
        const char* list;
        uint32_t morton;
    };
    const Order orders[] = {{"sorted order", "raster_list", kMortonWorkgroup},
                            {"cull order", "cull_list", 0},
                            {"bucket order", "raster_list", 0},
                            {"subgroup Morton order", "raster_list", kMortonSubgroup},
                            {"segment order", nullptr, 0}};
    constexpr size_t kOrders = std::size(orders);
    std::vector<gpu::Buffer*> captures(kOrders, nullptr);
    gpu::Program sol = gpu::create_program(ctx, "raster_sol");

    // Every run of a variant goes into one submission, back to back (at most kRunsPerSubmit a
    // command buffer): a host wait between runs leaves the GPU idle, and an idle H100 lowers its
    // clock part-way through a process (results/perf/h100-2026-12-24g/). That alone did not keep
    // the clock up (it still fell late in a process, between variants, where the host compiles
    // and compares: results/perf/h100-2026-12-25/), so the replays below still judge each row.
    // A barrier before each run's clear and the timer's bottom-of-pipe stamps keep the runs apart.
    constexpr int kRunsPerSubmit = 64;
    gpu::Timer timer(ctx, kRunsPerSubmit);
    auto time_it = [&](const std::function<void(VkCommandBuffer)>& rec) {
        std::vector<double> ms;
        for (int first = 0; first < req.repeat + 1; first += kRunsPerSubmit) {
            int runs = std::min(kRunsPerSubmit, req.repeat + 1 - first);
            VkCommandBuffer cmd = gpu::begin_commands(ctx);
            timer.reset(cmd);
            for (int i = 0; i < runs; ++i) {
                gpu::compute_barrier(cmd);  // the last run's atlas writes before this run's clear
                clear_atlas(cmd, res, setup.atlas_pixels);
                timer.begin(cmd, "run");
                rec(cmd);
                timer.end(cmd);
            }
            gpu::end_submit_wait(ctx, cmd);
            auto t = timer.results();
            for (int i = 0; i < runs; ++i)
                if (first + i > 0) ms.push_back(t[i].ms);  // the first run warms up
        }
        return median(ms);
    };
    auto run_raster = [&](const Variant& v, VkCommandBuffer cmd, gpu::Program& prog, gpu::Buffer* capture) {
        PassContext pc{ctx, cmd, res, setup};
        record_raster(pc, prog, v.list ? &res.get(v.list) : nullptr, capture);
    };
    // Captures a variant's fragments (their atomic targets, in the order the raster issued them).
    auto capture_fragments = [&](const Variant& v, gpu::Buffer& capture) {
        std::vector<uint32_t> header{0, capacity, 0, 0};
        gpu::upload(ctx, capture, header.data(), 16);
        RasterVariant cv = v.v;
        cv.capture = 1;
        gpu::Program prog = create_raster_program(ctx, cv);
        VkCommandBuffer cmd = gpu::begin_commands(ctx);
        clear_atlas(cmd, res, setup.atlas_pixels);
        run_raster(v, cmd, prog, &capture);
        gpu::end_submit_wait(ctx, cmd);
        gpu::destroy_program(ctx, prog);
        gpu::download(ctx, capture, header.data(), 16);
        if (header[0] > capacity)
            spdlog::warn("{} fragments, the capture holds {}: speed of light covers that share", header[0], capacity);
        return header[0];
    };
    std::vector<uint32_t> captured(kOrders, 0);
    // Times the same atomics as a capture without geometry, after every row: a process can run
    // at a low SM clock or drop to one part-way (a fresh H100's first: results/perf/h100-2026-12-24g/),
    // where the raster and the replay slow down unalike, so a spread of the replays marks a run
    // whose ratios are not the GPU's.
    auto speed_of_light = [&](int order) {
        uint32_t n = std::min(captured[order], capacity);
        shader::RasterSolPush push{setup.atlas_pixels, n};
        return time_it([&](VkCommandBuffer c) {
            PassContext pc{ctx, c, res, setup};
            dispatch_named(pc, sol, push, gpu::groups_for(n, sol.local_size[0]), 1, 1, {{"raster_capture", captures[order]}});
        });
    };

    // Rule x loop x order. The talk's pass is the first row, its unsorted twin the second
    // (the speed of light replays both orders). Every row draws the same fragments, so each
    // atlas is compared bit for bit with the first row's.
    enum Loop { kFlattened, kNaive, kGroupStack, kWaveStack };
    const char* loop_names[] = {"flattened", "naive 2D loop", "flattened + workgroup stack", "flattened + subgroup stack"};
    std::vector<Variant> variants;
    for (bool rule32 : {false, true})
        for (Loop loop : {kFlattened, kNaive, kGroupStack, kWaveStack})
            for (bool sorted : {true, false}) {
                Variant v;
                uint32_t stack = loop == kGroupStack ? kStackWorkgroup : loop == kWaveStack ? kStackSubgroup : 0;
                v.v = {true, sorted, loop == kNaive, 0, rule32, stack};
                v.list = sorted ? "raster_list" : "cull_list";
                v.label = fmt::format("{}, {}, {}", rule32 ? "rule32" : "rule64", loop_names[loop],
                                      sorted ? "sorted + Morton" : "unsorted (cull order)");
                variants.push_back(v);
            }
    // The shipped loop with two hits in flight at each stage instead of one (the raster's next lead).
    for (bool sorted : {true, false}) {
        Variant v;
        v.v = {true, sorted, true, 0, true, 0, 2};
        v.list = sorted ? "raster_list" : "cull_list";
        v.label = fmt::format("rule32, naive, 2-hit pipeline, {}", sorted ? "sorted + Morton" : "unsorted (cull order)");
        variants.push_back(v);
    }
    // The flattened loop leaving a column at its first miss after a hit (and starting each column
    // below the rows it cannot hit).
    for (uint32_t exit : {1u, 2u})
        for (bool sorted : {true, false}) {
            Variant v;
            v.v = {true, sorted, false, 0, true, 0, 1, exit};
            v.list = sorted ? "raster_list" : "cull_list";
            v.label = fmt::format("rule32, flattened, column exit{}, {}", exit == 2 ? " + lead skip" : "",
                                  sorted ? "sorted + Morton" : "unsorted (cull order)");
            variants.push_back(v);
        }
    // The default over the sorted list with the Morton sort inside each subgroup (shuffles) or
    // none: what the workgroup sort's barriers cost and what its order earns.
    for (uint32_t exit : {1u, 2u})
        for (uint32_t morton : {kMortonSubgroup, 0u}) {
            Variant v;
            v.v = {true, morton, false, 0, true, 0, 1, exit};
            v.list = "raster_list";
            v.label = fmt::format("rule32, flattened, column exit{}, {}", exit == 2 ? " + lead skip" : "",
                                  morton ? "sorted + subgroup Morton" : "bucket-sorted only");
            variants.push_back(v);
        }
    // Each column's exact run of hits (rule32_span_rows): a lane steps its hits only.
    for (const char* list : {"raster_list", "cull_list"}) {
        Variant v;
        v.v = {true, 0, false, 0, true, 0, 1, 3};
        v.list = list;
        v.label = fmt::format("rule32, flattened, exact column spans, {}",
                              std::string(list) == "cull_list" ? "unsorted (cull order)" : "bucket-sorted only");
        variants.push_back(v);
    }
    // The talk's divergence work whole: the spans (flattened, lanes step hits only) and the
    // request stack, the memory traffic drained on full subgroups; and the naive loop in the same
    // orders, the target's baseline (issue 9: 1.5x faster than it).
    for (const char* list : {"raster_list", "cull_list"}) {
        const char* order = std::string(list) == "cull_list" ? "unsorted (cull order)" : "bucket-sorted only";
        Variant v;
        v.v = {true, 0, false, 0, true, kStackSubgroup, 1, 3};
        v.list = list;
        v.label = fmt::format("rule32, exact column spans + subgroup stack, {}", order);
        variants.push_back(v);
        if (std::string(list) == "raster_list") {
            Variant n;
            n.v = {true, 0, true, 0, true, 0};
            n.list = list;
            n.label = fmt::format("rule32, naive 2D loop, {}", order);
            variants.push_back(n);
        }
    }
    variants.push_back({"rule64, flattened, bucket-sorted only", {true, false, false, 0}, "raster_list"});
    // Where the default's time goes: the same program without the fragments' loads and atomics
    // (every pixel test still made), and with the segments' setup alone (list, sort, setup).
    for (uint32_t diag : {kDiagnosticTests, kDiagnosticSetup}) {
        Variant v;
        v.v = shipped_raster_variant(true);
        v.v.capture = diag;
        v.list = "raster_list";
        v.label = diag == kDiagnosticTests ? "diagnostic: the default's pixel tests, no fragment traffic"
                                           : "diagnostic: the default's setup alone";
        variants.push_back(v);
    }
    variants.push_back({"rule64, flattened, no culling (all segments)", {false, false, false, 0}, nullptr});
    if (!req.only.empty()) {
        // The first two rows stay: the reference atlas and both speed-of-light orders.
        auto keep = [&](const Variant& v) {
            for (const auto& o : req.only)
                if (v.label.find(o) != std::string::npos) return true;
            return false;
        };
        if (std::none_of(variants.begin(), variants.end(), keep))
            fail("bench raster: --only {} matches no variant (labels look like 'rule32, flattened + subgroup stack, "
                 "sorted + Morton')", fmt::join(req.only, ", "));
        variants.erase(std::remove_if(variants.begin() + 2, variants.end(), [&](const Variant& v) { return !keep(v); }),
                       variants.end());
    }
    // Each row replays its own lane order, captured from the first row that draws it (the first
    // two rows draw the sorted and the cull order).
    auto order_of = [&](const Variant& v) {
        for (size_t o = 0; o < kOrders; ++o)
            if ((v.list == nullptr) == (orders[o].list == nullptr) && (!v.list || std::string(v.list) == orders[o].list) &&
                (v.list ? v.v.morton : 0u) == orders[o].morton)
                return o;
        fail("internal: bench raster: row '{}' draws in no known order", v.label);
    };
    for (const Variant& v : variants) {
        size_t o = order_of(v);
        if (captures[o]) continue;
        captures[o] = &res.create(fmt::format("bench_capture_{}", o), cap_bytes);
        captured[o] = capture_fragments(v, *captures[o]);
    }
    std::vector<double> ms, sol_ms;
    // Every variant's program is made, and every atlas's copy allocated, before the first is
    // timed, and the atlases are compared after the last: the timed rows then follow each other
    // with no compile and no download between them (the host work between rows during which an
    // H100 lowered its clock, results/perf/h100-2026-12-25/). Each row's atlas is copied before
    // its speed-of-light replay, which rewrites the atlas with a capture's fragments.
    const VkDeviceSize atlas_bytes = VkDeviceSize(setup.atlas_pixels) * (shader::ATLAS_LAYERS + 1) * 4;
    if (res.get("atlas").size < atlas_bytes) fail("internal: bench raster: the atlas is smaller than its pixels");
    std::vector<gpu::Program> progs;
    std::vector<gpu::Buffer> kept;  // each row's atlas after its last timed run
    for (size_t i = 0; i < variants.size(); ++i) {
        progs.push_back(create_raster_program(ctx, variants[i].v));
        kept.push_back(gpu::create_buffer(ctx, atlas_bytes, fmt::format("bench_atlas_{}", i)));
    }
    // Warm-up: the first row ran at a fraction of the clock in a fresh machine's first process
    // (results/perf/h100-2026-12-25/bench-order/), so the first variant runs untimed for at
    // least half a second first.
    const auto warm_start = std::chrono::steady_clock::now();
    do time_it([&](VkCommandBuffer cmd) { run_raster(variants[0], cmd, progs[0], nullptr); });
    while (std::chrono::steady_clock::now() - warm_start < std::chrono::milliseconds(500));
    for (size_t i = 0; i < variants.size(); ++i) {
        gpu::Buffer* diag = variants[i].v.capture ? captures[0] : nullptr;  // a diagnostic's checksum word
        ms.push_back(time_it([&](VkCommandBuffer cmd) { run_raster(variants[i], cmd, progs[i], diag); }));
        gpu::submit_and_wait(ctx, [&](VkCommandBuffer cmd) {  // the atlas holds the last timed run's fragments
            VkBufferCopy c{0, 0, atlas_bytes};
            vkCmdCopyBuffer(cmd, res.get("atlas").buffer, kept[i].buffer, 1, &c);
        });
        sol_ms.push_back(speed_of_light(order_of(variants[i])));
    }
    std::vector<uint32_t> reference;
    std::vector<std::pair<size_t, size_t>> mismatches;  // differing words: payload layers, coverage
    for (size_t v = 0; v < variants.size(); ++v) {
        auto atlas = gpu::download<uint32_t>(ctx, kept[v]);
        if (reference.empty()) reference = atlas;
        size_t layer_words = size_t(setup.atlas_pixels) * shader::ATLAS_LAYERS, diff_layers = 0, diff_coverage = 0;
        for (size_t i = 0; i < atlas.size(); ++i) (i < layer_words ? diff_layers : diff_coverage) += atlas[i] != reference[i];
        mismatches.push_back({diff_layers, diff_coverage});
        gpu::destroy_program(ctx, progs[v]);
        gpu::destroy_buffer(ctx, kept[v]);
    }
    // The kernel's rows: the fastest replay of each order.
    std::vector<double> sol_best(kOrders, 1e30), sol_worst(kOrders, 0.0);
    for (size_t i = 0; i < variants.size(); ++i) {
        size_t o = order_of(variants[i]);
        sol_best[o] = std::min(sol_best[o], sol_ms[i]);
        sol_worst[o] = std::max(sol_worst[o], sol_ms[i]);
    }
    gpu::destroy_program(ctx, sol);
    const uint64_t frags_sorted = captured[0];
    std::cout << fmt::format("raster benchmark: {} on {} ({}x{}), {} models, {} of {} segments visible, "
                             "{} fragments, median of {} runs\n",
                             scene.name, ctx.device_name(), setup.resolution.x, setup.resolution.y, setup.models.size(),
                             visible, total, frags_sorted, req.repeat);
    std::cout << fmt::format("{:<58} {:>10} {:>12} {:>18}  {}\n", "variant", "ms", "vs first row", "vs speed of light",
                             "atlas vs first row");
    for (size_t i = 0; i < variants.size(); ++i) {
        auto [dl, dc] = mismatches[i];
        std::string same = variants[i].v.capture ? "none (a diagnostic)"
                           : dl + dc == 0    ? "identical"
                                             : fmt::format("differs: {} layer, {} coverage words", dl, dc);
        std::cout << fmt::format("{:<58} {:>10.3f} {:>11.2f}x {:>17.2f}x  {}  (speed of light {:.4f} ms)\n",
                                 variants[i].label, ms[i], ms[i] / ms[0], ms[i] / sol_ms[i], same, sol_ms[i]);
    }
    std::vector<std::string> spans;
    for (size_t o = 0; o < kOrders; ++o) {
        if (!captures[o]) continue;
        std::cout << fmt::format("{:<58} {:>10.3f} {:>11.2f}x {:>17.2f}x\n", fmt::format("speed of light ({})", orders[o].name),
                                 sol_best[o], sol_best[o] / ms[0], 1.0);
        spans.push_back(fmt::format("{:.3f}-{:.3f} ms ({})", sol_best[o], sol_worst[o], orders[o].name));
    }
    std::cout << fmt::format("speed of light: replayed after every row, each row's ratio against its own replay; the "
                             "replays took {}\n",
                             fmt::join(spans, ", "));
    for (size_t o = 0; o < kOrders; ++o)
        if (captures[o] && sol_worst[o] > 1.25 * sol_best[o])
            spdlog::warn("bench raster: the speed-of-light replays of one order spread {:.2f}x: the GPU's speed changed during "
                         "the run (a low clock?), so its ratios are not the GPU's: run it again",
                         sol_worst[o] / sol_best[o]);
    // The loops' steps behind the times, counted on the CPU (pipeline/stages/raster_work.h) in
    // the bucket and cull orders: the default's and the column exit's, and how busy a warp's
    // lanes are (a warp steps until its busiest lane is done), in the device's subgroups and
    // in warps of 32.
    {
        const CpuRasterFrame frame = read_cpu_raster_frame(ctx, res, setup);
        const auto& models = frame.models;
        auto state = gpu::download<uint32_t>(ctx, res.get("cull_state"));
        const CpuRasterInput in = frame.input(true);
        const uint32_t def_exit = shipped_raster_variant(true).column_exit;
        std::vector<uint32_t> warps{std::max(ctx.subgroup_size, 1u)};
        if (warps[0] != 32) warps.push_back(32);
        for (const char* list : {"raster_list", "cull_list"}) {
            auto all = gpu::download<uint32_t>(ctx, res.get(list));
            std::vector<std::vector<uint32_t>> lists(models.size());
            for (size_t m = 0; m < models.size(); ++m) {
                const uint32_t n = state[cull_visible_index(uint32_t(m))], first = models[m].render.x;
                if (size_t(first) + n > all.size()) fail("internal: bench raster: {} is shorter than its lists", list);
                lists[m].assign(all.begin() + first, all.begin() + first + n);
            }
            for (uint32_t warp : warps) {
                const RasterWork d = raster_work(in, lists, def_exit, warp), e = raster_work(in, lists, 1, warp),
                                 l = raster_work(in, lists, 2, warp);
                const double segs = double(std::max<uint64_t>(d.segments, 1));
                std::cout << fmt::format(
                    "loop steps (CPU count), {} order, warps of {}: the default's {:.2f} a segment, lanes {:.0f}% busy; "
                    "the column exit's {:.2f}, {:.0f}%; with the lead skip {:.2f}, {:.0f}%; {:.2f} hits a segment\n",
                    std::string(list) == "cull_list" ? "cull" : "bucket", warp, double(d.tests) / segs, 100.0 * d.busy(),
                    double(e.tests) / segs, 100.0 * e.busy(), double(l.tests) / segs, 100.0 * l.busy(),
                    double(d.hits) / segs);
            }
        }
    }
    if (req.pipeline_stats) std::cout << pipeline_statistics_text(ctx);
}

}  // namespace

void add_bench_command(CLI::App& app) {
    auto* bench = app.add_subcommand("bench", "Benchmarks: a pass against its naive variant and its speed of light");
    bench->require_subcommand(1);
    auto req = std::make_shared<BenchRequest>();
    auto* raster = bench->add_subcommand("raster", "Raster pass variants (rule, loop, request stacks, sorting) vs a speed-of-light kernel");
    raster->add_option("scene", req->scene, "Scene file (JSON)")->required()->check(CLI::ExistingFile);
    raster->add_option("--device", req->device, "Vulkan device name (substring; default lavapipe)");
    raster->add_option("--set", req->sets, "Scene key path overrides (resolution=256,256)");
    raster->add_option("--repeat", req->repeat, "Timed runs per variant (median)")->capture_default_str()->check(CLI::Range(1, 1000));
    raster->add_option("--frame", req->frame, "Scene frame")->capture_default_str();
    raster->add_option("--atlas-tiles", req->atlas_tiles, "Atlas capacity in tiles (0: the whole screen)");
    raster->add_option("--only", req->only,
                       "Time only the variants whose label contains one of these (e.g. rule32 'subgroup stack'); "
                       "the first row (the talk's pass) and its unsorted twin always run");
    raster->add_flag("--pipeline-stats", req->pipeline_stats,
                     "Print every program's compiler statistics (register count, ...; the raster variants by their "
                     "specialization) where the driver has VK_KHR_pipeline_executable_properties");
    raster->callback([req] { run_raster_bench(*req); });
}

}  // namespace strandlab
