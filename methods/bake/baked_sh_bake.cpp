#include "methods/bake/baked_sh_bake.h"

#include <algorithm>
#include <atomic>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <chrono>
#include <cmath>

#include <glm/gtc/packing.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "methods/bake/baked_basis_fit.h"
#include "methods/reference/sampling.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/core/progress.h"

namespace strandlab {

namespace {

// The query's context: EmbreeScene's (own-strand skip, run by the curves' geometry
// filter) plus the crossing counter. Embree runs the context filter after the geometry
// filter on every hit that survived it (Embree 3 API, rtcInitIntersectContext), so a
// hair hit is counted and rejected and the ray goes on; a mesh hit is accepted and ends it.
struct CountContext {
    EmbreeScene::FilterContext base;  // first member: Embree passes &base.rtc
    float mesh_clearance = 0.f;       // mesh hits closer than this are ignored (see count_crossings)
    struct Entry {
        uint32_t geom, prim, strand;
        float t;
    };
    Entry entries[512];  // fibre entries (capped: a ray through a dense groom crosses far fewer)
    uint32_t count = 0;
};

void count_filter(const RTCFilterFunctionNArguments* args) {
    auto* ctx = reinterpret_cast<CountContext*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] == 0) continue;
        // Only curve geometries carry user data (CurveUserData, embree_scene.h).
        if (args->geometryUserPtr == nullptr) {  // mesh: accept (ends the ray) unless too close
            if (RTCRayN_tfar(args->ray, args->N, i) <= ctx->mesh_clearance) args->valid[i] = 0;
            continue;
        }
        args->valid[i] = 0;
        // Embree's round-curve normal points out of the tube: entering hits face the ray.
        float dn = RTCHitN_Ng_x(args->hit, args->N, i) * RTCRayN_dir_x(args->ray, args->N, i) +
                   RTCHitN_Ng_y(args->hit, args->N, i) * RTCRayN_dir_y(args->ray, args->N, i) +
                   RTCHitN_Ng_z(args->hit, args->N, i) * RTCRayN_dir_z(args->ray, args->N, i);
        if (dn < 0.f && ctx->count < std::size(ctx->entries)) {
            const uint32_t prim = RTCHitN_primID(args->hit, args->N, i);
            ctx->entries[ctx->count++] = {RTCHitN_geomID(args->hit, args->N, i), prim,
                                          static_cast<const CurveUserData*>(args->geometryUserPtr)->segment_strand[prim],
                                          RTCRayN_tfar(args->ray, args->N, i)};
        }
    }
}

// Grooms with at least one segment become Embree geometries 0.. in scene order (embree_scene.h).
std::vector<uint32_t> groom_geom_ids(const SceneAssets& assets) {
    std::vector<uint32_t> ids;
    uint32_t next = 0;
    for (auto& g : assets.grooms) ids.push_back(g.segment_count() > 0 ? next++ : kNoId);
    return ids;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void enable_crossing_counts(EmbreeScene& scene) {
    RTCScene s = scene.handle();
    if (rtcGetSceneFlags(s) & RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION) return;
    rtcSetSceneFlags(s, RTCSceneFlags(rtcGetSceneFlags(s) | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION));
    rtcCommitScene(s);
}

RayCrossings count_crossings(const EmbreeScene& scene, const glm::vec3& o, const glm::vec3& d, float mesh_clearance,
                             SkipStrand skip) {
    if (!(rtcGetSceneFlags(scene.handle()) & RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION))
        fail("count_crossings: call enable_crossing_counts() on the Embree scene first");
    CountContext ctx;
    EmbreeScene::init_context(ctx.base, skip);
    ctx.base.rtc.filter = count_filter;
    ctx.mesh_clearance = mesh_clearance * scene.embree_scale();  // t is in Embree's units: d is a unit vector
    RTCRayHit rh = scene.embree_ray(o, d);
    rtcIntersect1(scene.handle(), &ctx.base.rtc, &rh);
    RayCrossings c;
    c.mesh = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    // Hair hits come in traversal order, not distance order: keep those before the mesh.
    // A ray entering a fibre at a joint enters both segments' tubes: as the exact-visibility
    // reference does, entries on consecutive segments of one strand are one crossing
    // (EmbreeScene adds a strand's segments in order, so their primIDs are consecutive).
    auto* e = ctx.entries;
    uint32_t n = 0;
    for (uint32_t k = 0; k < ctx.count; ++k)
        if (e[k].t < rh.ray.tfar) e[n++] = e[k];
    std::sort(e, e + n, [](const auto& a, const auto& b) { return a.geom != b.geom ? a.geom < b.geom : a.prim < b.prim; });
    for (uint32_t k = 0; k < n; ++k)
        c.hair += (k > 0 && e[k].geom == e[k - 1].geom && e[k].strand == e[k - 1].strand &&
                      e[k].prim - e[k - 1].prim <= 1) ? 0u : 1u;
    return c;
}

float saturation_cap(float floor, float t_fibre) {
    if (!(floor > 0.f) || t_fibre >= 1.f) return INFINITY;  // off, or a fibre that passes everything
    if (!(t_fibre > 0.f)) return 1.f;                        // an opaque fibre: one crossing blocks
    // At least one crossing: a fibre that already passes less than the floor still blocks.
    return std::max(1.f, std::log(floor) / std::log(t_fibre));
}

float ray_value(const RayCrossings& c, const BakedShSettings& s, float cap) {
    if (c.miss()) return -s.miss_bias;
    return std::min(float(c.hair) + (c.mesh ? s.mesh_crossings : 0.f), cap);
}

glm::vec3 stratified_direction(uint32_t i, uint32_t n, uint64_t vertex, uint64_t seed) {
    // Antithetic pairs: band n-1-i mirrors band i, and so does its direction, so odd
    // functions (the L1 band) of a constant sum to zero exactly.
    if (i >= n - n / 2) return -stratified_direction(n - 1 - i, n, vertex, seed);
    const float phase = Rng(vertex, 0xffffffffull, seed).uniform();
    const float jitter = Rng(vertex, i, seed).uniform();
    const float z = 1.f - 2.f * (float(i) + jitter) / float(n);
    const float r = std::sqrt(std::max(0.f, 1.f - z * z));
    const double spiral = double(i) * 0.6180339887498949 + double(phase);  // golden-ratio turns
    const float phi = float(2.0 * M_PI * (spiral - std::floor(spiral)));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

void sh_accumulate(uint32_t order, const glm::vec3& d, float f, float weight, float* c) {
    float y[kBakedShMaxOrder * kBakedShMaxOrder];
    sh_basis(order, d, y);
    for (uint32_t k = 0; k < order * order; ++k) c[k] += weight * f * y[k];
}

namespace {

// The rays of the last bake (per global vertex and ray, what the ray saw), for the next bake
// of the same rays in this process. One set is kept, and only up to kMaxTracedRays rays (a
// uint32 each), so memory stays bounded: an experiment's sweep bakes one scene after another.
struct TracedRays {
    std::string key;
    std::vector<uint32_t> seen;
    BakeStats stats;
};
constexpr uint64_t kMaxTracedRays = uint64_t(1) << 26;  // 256 MiB

std::mutex& traced_mutex() {
    static std::mutex m;
    return m;
}
std::shared_ptr<const TracedRays>& traced_slot() {
    static std::shared_ptr<const TracedRays> t;
    return t;
}

std::shared_ptr<const TracedRays> reuse_traced_rays(const std::string& key) {
    std::lock_guard<std::mutex> lock(traced_mutex());
    auto& t = traced_slot();
    return t && t->key == key ? t : nullptr;
}

void keep_traced_rays(std::shared_ptr<const TracedRays> t) {
    std::lock_guard<std::mutex> lock(traced_mutex());
    traced_slot() = t->seen.size() <= kMaxTracedRays ? std::move(t) : nullptr;
}

uint64_t hash_frames(const std::vector<glm::vec4>& frames) {
    uint64_t h = 14695981039346656037ull;
    auto* p = reinterpret_cast<const unsigned char*>(frames.data());
    for (size_t i = 0; i < frames.size() * sizeof(glm::vec4); ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

// Hair crossings in the low 31 bits, the mesh hit in the top bit.
uint32_t encode_crossings(const RayCrossings& c) { return std::min(c.hair, 0x7fffffffu) | (c.mesh ? 0x80000000u : 0u); }
RayCrossings decode_crossings(uint32_t e) { return {e & 0x7fffffffu, (e >> 31) != 0}; }

// Ray i of a vertex: the stratified set lies in the vertex's frame; the ray goes out along its
// world image. So a bake of the same hair in another pose, whose frames turned with it, traces
// the same rays relative to the hair (world frame: the two are the same direction). `local`:
// the frame's direction (what the coefficients of a frame != 0 are of), else the world one.
glm::vec3 ray_direction(const std::vector<glm::vec4>& frames, uint32_t i, const BakedShSettings& s, uint64_t vertex,
                        bool local) {
    const glm::vec3 d = stratified_direction(i, s.rays, vertex, s.seed);
    return local || frames.empty() ? d : shader::quat_rotate(frames[vertex], d);
}

// The bake of `rest`'s vertices (its hashes and counts) traced in `assets` (the same topology,
// possibly posed), each vertex's stratified rays turned by frames[v] (empty: world). The
// coefficients are of the vertex's frame, recorded as `frame`; with frame 0 and frames given,
// they are projected on the turned (world) directions instead: a world-space bake whose rays
// are the turned set.
BakedSh bake_in_frames(const Scene& scene, const SceneAssets& rest, const SceneAssets& assets, uint32_t frame,
                       const std::vector<glm::vec4>& frames, const BakedShSettings& s, BakeStats* stats,
                       uint32_t threads, bool progress) {
    if (s.rays == 0) fail("baked-sh bake: rays must be at least 1");
    if (s.basis == shader::BAKED_BASIS_ZONAL && frame != 0)
        fail("baked-sh bake: the zonal basis follows the tangent and is baked in the world frame (frame flags {})", frame);
    auto t0 = std::chrono::steady_clock::now();
    BakeStats st;
    BakedSh b;
    set_baked_basis(b, s);
    if (const std::string problem = baked_basis_problem(b); !problem.empty()) fail("baked-sh bake: {}", problem);
    const BakedBasisFit fitter(s);
    b.rays = s.rays;
    b.miss_bias = s.miss_bias;
    b.mesh_crossings = s.mesh_crossings;
    b.saturate = s.saturate;
    b.seed = s.seed;
    b.frame = frame;
    b.scene_hash = baked_sh_scene_hash(scene);
    b.geometry_hash = baked_sh_geometry_hash(scene, rest);
    for (auto& g : assets.grooms) b.groom_vertices.push_back(uint32_t(g.vertex_count()));
    const uint32_t K = b.coefficient_count();
    const uint64_t total = b.vertex_count();
    b.coeffs.assign(total * K, 0);

    tbb::task_arena arena(threads ? int(threads) : tbb::task_arena::automatic);
    // What every ray saw depends on the traced geometry, the ray set (rays, seed, frames) and
    // nothing else: bakes that differ only in the fit (basis, window, order, lobes) or in the
    // values (miss_bias, mesh_crossings) reuse the previous bake's rays (traced_rays).
    const std::string key = fmt::format("{:016x}|rays={}|seed={}|frame={}|frames={:016x}",
                                        baked_sh_geometry_hash(scene, assets), s.rays, s.seed, frame,
                                        hash_frames(frames));
    std::shared_ptr<const TracedRays> traced = reuse_traced_rays(key);
    const bool reused = bool(traced);
    if (reused) {
        st = traced->stats;
        spdlog::debug("baked-sh bake: reusing the rays of the previous bake ({} rays)", st.rays);
    } else {
        auto fresh = std::make_shared<TracedRays>();
        fresh->key = key;
        fresh->seen.resize(total * s.rays);
        std::unique_ptr<EmbreeScene> embree;
        arena.execute([&] {
            embree = std::make_unique<EmbreeScene>(scene, assets);
            enable_crossing_counts(*embree);
        });
        st.build_s = seconds_since(t0);
        const std::vector<uint32_t> geom_ids = groom_geom_ids(assets);

        auto t1 = std::chrono::steady_clock::now();
        Progress bar("baked-sh bake", total * s.rays, progress);
        std::atomic<uint64_t> misses{0}, meshes{0}, crossings{0};
        uint64_t first = 0;
        for (size_t gi = 0; gi < assets.grooms.size(); ++gi) {
            const Groom& g = assets.grooms[gi];
            const float radius = scene.grooms[gi].material.radius;
            arena.execute([&] {
                tbb::parallel_for(tbb::blocked_range<size_t>(0, g.strand_count(), 16), [&](const tbb::blocked_range<size_t>& r) {
                    enable_ftz_daz();
                    uint64_t miss = 0, mesh = 0, cross = 0, rays = 0;
                    for (size_t strand = r.begin(); strand < r.end(); ++strand) {
                        const SkipStrand skip{geom_ids[gi], uint32_t(strand)};
                        for (uint32_t v = g.strand_offsets[strand]; v < g.strand_offsets[strand + 1]; ++v) {
                            const uint64_t global = first + v;
                            // A root sits within its fibre's radius of the scalp: ignore mesh hits
                            // that close (as the exact-visibility reference does).
                            const float clearance = g.thickness.empty() ? radius : g.thickness[v];
                            for (uint32_t i = 0; i < s.rays; ++i) {
                                const RayCrossings rc = count_crossings(*embree, g.positions[v],
                                                                        ray_direction(frames, i, s, global, false),
                                                                        clearance, skip);
                                miss += rc.miss();
                                mesh += rc.mesh;
                                cross += rc.hair;
                                fresh->seen[global * s.rays + i] = encode_crossings(rc);
                            }
                        }
                        rays += uint64_t(g.strand_size(strand)) * s.rays;
                    }
                    misses += miss, meshes += mesh, crossings += cross;
                    bar.advance(rays);
                });
            });
            first += g.vertex_count();
        }
        bar.finish();
        st.trace_s = seconds_since(t1);
        st.rays = total * s.rays;
        st.miss_rays = misses, st.mesh_rays = meshes, st.crossings = crossings;
        fresh->stats = st;
        traced = fresh;
        keep_traced_rays(traced);
    }

    // The fit of every vertex, in the frame the coefficients are of (the vertex's for frame
    // != 0, else the world image of the stratified set).
    uint64_t first = 0;
    for (size_t gi = 0; gi < assets.grooms.size(); ++gi) {
        const Groom& g = assets.grooms[gi];
        // The lookup applies this groom's t_fibre to the crossings, so the cap is its own.
        const float cap = saturation_cap(s.saturate, fibre_transmittance(scene.grooms[gi].material));
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, g.strand_count(), 16), [&](const tbb::blocked_range<size_t>& r) {
                std::vector<glm::vec3> dirs(s.rays);
                std::vector<float> values(s.rays);
                for (size_t strand = r.begin(); strand < r.end(); ++strand) {
                    const uint32_t root = g.strand_offsets[strand], end = g.strand_offsets[strand + 1];
                    for (uint32_t v = root; v < end; ++v) {
                        const uint64_t global = first + v;
                        for (uint32_t i = 0; i < s.rays; ++i) {
                            dirs[i] = ray_direction(frames, i, s, global, frame != 0);
                            values[i] = ray_value(decode_crossings(traced->seen[global * s.rays + i]), s, cap);
                        }
                        // Zonal: the tangent of this pose, as the lookup computes it (baked_tangent).
                        const glm::vec3 t = shader::baked_tangent(g.positions[v > root ? v - 1 : v],
                                                                  g.positions[v + 1 < end ? v + 1 : v]);
                        float c[shader::BAKED_MAX_COEFFS];
                        fitter.fit(dirs.data(), values.data(), s.rays, t, c);
                        for (uint32_t k = 0; k < K; ++k) b.coeffs[global * K + k] = glm::packHalf1x16(c[k]);
                    }
                }
            });
        });
        first += g.vertex_count();
    }
    // With reused rays, the recorded time is still that of a bake from scratch: the trace it
    // reused plus this fit.
    b.bake_s = seconds_since(t0) + (reused ? st.build_s + st.trace_s : 0.0);
    if (stats) *stats = st;
    return b;
}

}  // namespace

BakedSh bake_baked_sh(const Scene& scene, const SceneAssets& assets, const BakedShSettings& s, BakeStats* stats,
                      uint32_t threads, bool progress) {
    const uint32_t frame = baked_sh_bake_frame(scene, s);
    // The rest frame of every vertex (not built for the world frame: the identity).
    std::vector<glm::vec4> frames;
    if (frame != 0) frames = strand_rest_frames(strand_frame_table(scene, assets, frame), assets);
    return bake_in_frames(scene, assets, assets, frame, frames, s, stats, threads, progress);
}

BakedSh bake_baked_sh_posed(const Scene& scene, const SceneAssets& rest, const SceneAssets& posed,
                            const BakedShSettings& s, BakeStats* stats, uint32_t threads) {
    if (posed.grooms.size() != rest.grooms.size() || posed.meshes.size() != rest.meshes.size())
        fail("baked-sh posed bake: the pose has {} grooms and {} meshes, the rest {} and {}", posed.grooms.size(),
             posed.meshes.size(), rest.grooms.size(), rest.meshes.size());
    std::vector<glm::vec3> positions;
    for (size_t g = 0; g < rest.grooms.size(); ++g) {
        if (posed.grooms[g].strand_offsets != rest.grooms[g].strand_offsets)
            fail("baked-sh posed bake: groom {} ('{}') has other strands in the pose", g, rest.grooms[g].name);
        positions.insert(positions.end(), posed.grooms[g].positions.begin(), posed.grooms[g].positions.end());
    }
    std::vector<std::vector<glm::vec3>> meshes;
    for (size_t m = 0; m < rest.meshes.size(); ++m) {
        if (posed.meshes[m].positions.size() != rest.meshes[m].positions.size() ||
            posed.meshes[m].indices != rest.meshes[m].indices)
            fail("baked-sh posed bake: mesh {} ('{}') has other vertices or triangles in the pose", m, rest.meshes[m].name);
        meshes.push_back(posed.meshes[m].positions);
    }
    const uint32_t frame = baked_sh_bake_frame(scene, s);
    std::vector<glm::vec4> frames;
    if (frame != 0) {
        // The frames of this pose (bound at rest, as the skinning binds), on the CPU: the
        // ground truth must not go through the GPU frame pass it checks.
        const StrandFrameTable table = strand_frame_table(scene, rest, frame);
        frames = strand_vertex_frames(table, strand_current_roots(table, rest, meshes), positions);
    }
    return bake_in_frames(scene, rest, posed, 0, frames, s, stats, threads, false);
}

BakedSh bake_baked_sh_prefix(const Scene& scene, const SceneAssets& assets, const BakedShSettings& s,
                             const std::vector<uint32_t>& kept, BakeStats* stats, uint32_t threads) {
    if (kept.size() != assets.grooms.size())
        fail("baked-sh prefix bake: {} strand counts for {} grooms", kept.size(), assets.grooms.size());
    SceneAssets prefix;
    prefix.meshes = assets.meshes;
    for (size_t gi = 0; gi < assets.grooms.size(); ++gi) {
        const Groom& g = assets.grooms[gi];
        if (kept[gi] < 1 || kept[gi] > g.strand_count())
            fail("baked-sh prefix bake: groom '{}' keeps {} of {} strands", g.name, kept[gi], g.strand_count());
        Groom p = g;
        const uint32_t nv = g.strand_offsets[kept[gi]];
        p.positions.resize(nv);
        p.strand_offsets.resize(kept[gi] + 1);
        // The LOD pass widens the kept strands by sqrt(total / kept) to keep the coverage.
        const float widen = std::sqrt(float(g.strand_count()) / float(kept[gi]));
        if (p.thickness.empty()) p.thickness.assign(nv, scene.grooms[gi].material.radius);
        p.thickness.resize(nv);
        for (float& t : p.thickness) t *= widen;
        prefix.grooms.push_back(std::move(p));
    }
    return bake_baked_sh(scene, prefix, s, stats, threads, false);
}

void forget_traced_rays() {
    std::lock_guard<std::mutex> lock(traced_mutex());
    traced_slot() = nullptr;
}

BakedSh bake_baked_sh_in_process(const Scene& scene, const SceneAssets& assets, const BakedShSettings& s) {
    BakeStats st;
    BakedSh b = bake_baked_sh(scene, assets, s, &st);
    spdlog::info("baked-sh: baked {} vertices x {} rays in {:.2f} s ({:.2f} M rays/s, build {:.2f} s)",
                 b.vertex_count(), s.rays, b.bake_s, st.rays_per_s() * 1e-6, st.build_s);
    return b;
}

nlohmann::json bake_baked_sh_file(const VisibilityMethod& method, const Scene& scene, const SceneAssets& assets,
                                  const std::filesystem::path& out, uint32_t threads) {
    const BakedShSettings settings = baked_sh_settings(method.params());
    uint64_t vertices = 0;
    for (auto& g : assets.grooms) vertices += g.vertex_count();
    BakedSh basis;
    set_baked_basis(basis, settings);
    spdlog::info("baking {} for '{}': {} vertices x {} rays, {}, miss_bias {}, mesh_crossings {}, saturate {}, {} frame",
                 method.name(), scene.name, vertices, settings.rays, baked_basis_description(basis), settings.miss_bias,
                 settings.mesh_crossings, settings.saturate,
                 baked_sh_frame_description(baked_sh_bake_frame(scene, settings)));
    for (size_t gi = 0; gi < scene.grooms.size() && settings.saturate > 0.f; ++gi) {
        const float t = fibre_transmittance(scene.grooms[gi].material);
        spdlog::info("  groom '{}': t_fibre {:.4f}, crossings capped at {:.2f}", scene.grooms[gi].name, t,
                     saturation_cap(settings.saturate, t));
    }
    BakeStats st;
    BakedSh b = bake_baked_sh(scene, assets, settings, &st, threads);
    write_baked_sh(out, b);
    const uint64_t bytes = std::filesystem::file_size(out);
    spdlog::info("{}: {} vertices in {:.2f} s (build {:.2f} s, trace {:.2f} s, {:.3f} M rays/s), {:.1f}% miss rays, "
                 "{:.2f} crossings per ray, {} B per vertex, {:.2f} MiB",
                 out.string(), b.vertex_count(), b.bake_s, st.build_s, st.trace_s, st.rays_per_s() * 1e-6,
                 100.0 * double(st.miss_rays) / double(std::max<uint64_t>(st.rays, 1)),
                 double(st.crossings) / double(std::max<uint64_t>(st.rays, 1)), b.bytes_per_vertex(),
                 double(bytes) / (1024.0 * 1024.0));
    nlohmann::json j;
    j["scene_hash"] = b.scene_hash;
    j["vertices"] = b.vertex_count();
    j["rays"] = st.rays;
    j["miss_rays"] = st.miss_rays;
    j["mesh_rays"] = st.mesh_rays;
    j["crossings"] = st.crossings;
    j["build_s"] = st.build_s;
    j["trace_s"] = st.trace_s;
    j["bake_s"] = b.bake_s;
    j["rays_per_s"] = st.rays_per_s();
    j["threads"] = threads ? int(threads) : tbb::this_task_arena::max_concurrency();
    j["basis"] = baked_basis_description(b);
    j["bytes_per_vertex"] = b.bytes_per_vertex();
    j["frame"] = baked_sh_frame_description(b.frame);
    j["frame_flags"] = b.frame;
    j["file_bytes"] = bytes;
    return j;
}

}  // namespace strandlab
