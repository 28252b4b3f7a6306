#include "methods/reference/visibility_reference.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "pipeline/core/animation.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/core/progress.h"
#include "pipeline/renderer.h"

namespace strandlab {

namespace {

// A ray re-queried past each hit cannot loop forever (t grows every query), but a
// corrupt scene could make it very long: past this many queries it is an error.
constexpr uint32_t kMaxQueriesPerRay = 1u << 20;

struct FibreHit {
    uint32_t groom, strand, prim;
    float t;        // distance along the ray (scene units)
    float chord;    // length of the ray's passage through this segment's tube: 2r / sin(angle)
    bool entering;  // the ray enters the tube here (geometric normal against the ray)
};

// A crossing is one passage of the ray through a fibre: one entering hit. Two refinements
// make that exact on Embree's round curves. A passage through a joint may report an entry
// on both segments at almost the same t: an entry on the same or an adjacent segment of a
// strand within the chord of an earlier entry continues that passage. A strand that turns
// back across the ray enters again further than a chord away: a second crossing. And a ray
// that starts inside another strand's tube first leaves it: that strand's first hit is an
// exit and counts as a crossing. Hits arrive in increasing t (one closest-hit query each),
// so whether the newest hit counts depends only on the hits before it.
bool counts_as_crossing(const std::vector<FibreHit>& hits) {
    const FibreHit& h = hits.back();
    for (size_t j = 0; j + 1 < hits.size(); ++j) {
        const FibreHit& e = hits[j];
        if (e.groom != h.groom || e.strand != h.strand) continue;
        if (!h.entering) return false;  // an exit after other hits of its strand
        if (e.entering && std::max(e.prim, h.prim) - std::min(e.prim, h.prim) <= 1 &&
            h.t - e.t < std::max(e.chord, h.chord))
            return false;
    }
    return true;
}

}  // namespace

ShadowRayResult trace_shadow_ray(const EmbreeScene& es, const Scene& scene, const SceneAssets& assets,
                                 const glm::vec3& origin, const shader::LightGpu& light, SkipStrand skip,
                                 float mesh_clearance, float stop_below, const std::vector<float>* fibre_t) {
    ShadowRayResult out;
    out.crossings_per_groom.assign(assets.grooms.size(), 0);
    if (stop_below > 0.f && (!fibre_t || fibre_t->size() != assets.grooms.size()))
        fail("trace_shadow_ray: stop_below needs one fibre transmittance per groom");
    float t_so_far = 1.f;  // transmittance of the crossings counted so far
    const uint32_t type = uint32_t(light.direction_type.w) & 0xffu;
    glm::vec3 d;
    float tfar;
    if (type == shader::LIGHT_DIRECTIONAL) {
        d = -glm::vec3(light.direction_type);  // light travels along direction: trace against it
        tfar = std::numeric_limits<float>::infinity();
    } else {
        d = glm::vec3(light.position_cos) - origin;  // up to the light, t in [0, 1]
        tfar = 1.f;
    }
    const float len = glm::length(d);
    if (!(len > 0.f)) return out;  // at the light itself: nothing in between
    thread_local std::vector<FibreHit> hits;
    hits.clear();
    float tnear = 0.f;
    while (true) {
        if (++out.queries > kMaxQueriesPerRay)
            fail("exact visibility: a shadow ray from ({}, {}, {}) needed more than {} queries", origin.x, origin.y,
                 origin.z, kMaxQueriesPerRay);
        Hit h = es.intersect(origin, d, tnear, tfar, skip);
        if (!h.hit()) break;
        if (h.kind == Hit::Kind::Mesh) {
            if (h.t * len > mesh_clearance) {
                out.blocked = true;
                break;
            }
        } else {
            const Groom& g = assets.grooms[h.index];
            const float r = g.thickness.empty() ? scene.grooms[h.index].material.radius
                                                : std::max(g.thickness[h.prim_id], g.thickness[h.prim_id + 1]);
            // A ray running inside a tube almost along its axis meets the same segment again
            // one float step further on each query (seen on a real groom: over a million
            // queries for one ray). Such a repeat adds no crossing under the rule above (a
            // re-entry or exit of the same segment within its chord), so step one fibre
            // radius past it instead of one ulp.
            if (!hits.empty() && hits.back().groom == h.index && hits.back().strand == h.strand &&
                hits.back().prim == h.prim_id && (h.t * len - hits.back().t) < 1e-3f * r) {
                ++out.repeats;
                tnear = h.t + r / len;
                continue;
            }
            const float sin_a = std::max(glm::length(glm::cross(h.x, d / len)), 1e-3f);
            // 10% slack: Embree's hits on a tube are exact to far better than that.
            hits.push_back({h.index, h.strand, h.prim_id, h.t * len, 2.2f * r / sin_a, glm::dot(h.ng, d) < 0.f});
            if (counts_as_crossing(hits)) {
                ++out.crossings_per_groom[h.index];
                if (stop_below > 0.f) {
                    t_so_far *= (*fibre_t)[h.index];
                    if (t_so_far < stop_below) {
                        out.stopped = true;
                        break;
                    }
                }
            }
        }
        tnear = std::nextafter(h.t, std::numeric_limits<float>::infinity());
    }
    if (out.blocked) std::fill(out.crossings_per_groom.begin(), out.crossings_per_groom.end(), 0u);
    return out;
}

float shadow_transmittance(const ShadowRayResult& r, const std::vector<float>& fibre_t) {
    if (r.blocked) return 0.f;  // a mesh blocks completely
    float t = 1.f;
    for (size_t g = 0; g < r.crossings_per_groom.size(); ++g)
        if (const uint32_t n = r.crossings_per_groom[g]; n > 0) t *= transmittance_from_crossings(float(n), fibre_t[g]);
    return t;
}

VisibilityTable compute_exact_visibility(const Scene& scene, const SceneAssets& assets, const VisibilityOptions& opt,
                                         VisibilityStats* stats) {
    auto t0 = std::chrono::steady_clock::now();
    EmbreeScene es(scene, assets);
    double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    VisibilityTable t = compute_exact_visibility(es, scene, assets, opt, stats);
    if (stats) stats->build_s = build_s;
    return t;
}

VisibilityTable compute_exact_visibility(const EmbreeScene& es, const Scene& scene, const SceneAssets& assets,
                                         const VisibilityOptions& opt, VisibilityStats* stats) {
    const std::string where = scene.path.empty() ? std::string("scene") : scene.path.string();
    if (assets.grooms.size() != scene.grooms.size())
        fail_file(where, "assets do not match the scene ({} grooms loaded, {} described)", assets.grooms.size(),
                  scene.grooms.size());
    const std::vector<shader::LightGpu> lights = frame_lights(scene, opt.frame);

    // Global vertex order = grooms concatenated in scene order (Renderer::upload_static).
    // EmbreeScene attaches the grooms that have segments first, in scene order, so a
    // groom's Embree geometry id counts the non-empty grooms before it.
    std::vector<uint32_t> first_vertex, geom_id;
    std::vector<float> fibre_t;
    uint64_t nv = 0;
    uint32_t next_geom = 0;
    for (size_t g = 0; g < assets.grooms.size(); ++g) {
        first_vertex.push_back(uint32_t(nv));
        nv += assets.grooms[g].vertex_count();
        geom_id.push_back(assets.grooms[g].segment_count() > 0 ? next_geom++ : kNoId);
        fibre_t.push_back(fibre_transmittance(scene.grooms[g].material));
    }
    if (nv * std::max<size_t>(lights.size(), 1) > uint64_t(std::numeric_limits<uint32_t>::max()))
        fail_file(where, "{} vertices x {} lights is too large a visibility table", nv, lights.size());

    VisibilityTable table;
    table.vertex_count = uint32_t(nv);
    table.light_count = uint32_t(lights.size());
    table.transmittance.assign(size_t(nv) * lights.size(), 1.f);
    size_t shadow_lights = 0;
    for (auto& l : lights) shadow_lights += l.radiance_shadows.w != 0.f;

    std::atomic<uint64_t> queries{0}, crossings{0}, stopped{0};
    Progress progress("exact visibility", nv, opt.progress);
    auto t0 = std::chrono::steady_clock::now();
    tbb::task_arena arena(opt.threads ? int(opt.threads) : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<uint64_t>(0, nv, 256), [&](const tbb::blocked_range<uint64_t>& r) {
            enable_ftz_daz();
            uint64_t q = 0, c = 0, st = 0;
            for (uint64_t v = r.begin(); v < r.end(); ++v) {
                const size_t g = size_t(std::upper_bound(first_vertex.begin(), first_vertex.end(), uint32_t(v)) -
                                        first_vertex.begin()) - 1;
                const Groom& gr = assets.grooms[g];
                const uint32_t local = uint32_t(v) - first_vertex[g];
                const uint32_t strand = uint32_t(std::upper_bound(gr.strand_offsets.begin(), gr.strand_offsets.end(),
                                                                  local) - gr.strand_offsets.begin()) - 1;
                const SkipStrand skip{geom_id[g], strand};
                const float radius = gr.thickness.empty() ? scene.grooms[g].material.radius : gr.thickness[local];
                for (size_t l = 0; l < lights.size(); ++l) {
                    if (lights[l].radiance_shadows.w == 0.f) continue;  // shade ignores it: stays 1
                    ShadowRayResult s = trace_shadow_ray(es, scene, assets, gr.positions[local], lights[l], skip,
                                                         radius, opt.stop_below, &fibre_t);
                    q += s.queries;
                    st += s.stopped;
                    for (uint32_t n : s.crossings_per_groom) c += n;
                    table.transmittance[size_t(v) * lights.size() + l] = shadow_transmittance(s, fibre_t);
                }
            }
            queries += q;
            crossings += c;
            stopped += st;
            progress.advance(r.size());
        });
    });
    progress.finish();
    if (stats) {
        stats->rays = nv * shadow_lights;
        stats->queries = queries;
        stats->crossings = crossings;
        stats->stopped = stopped;
        stats->time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return table;
}

std::vector<uint32_t> pack_visibility(const VisibilityTable& table, uint32_t stride) {
    if (stride * 4 < table.light_count)
        fail("pack_visibility: stride {} holds {} lights, the table has {}", stride, stride * 4, table.light_count);
    std::vector<uint32_t> out(size_t(table.vertex_count) * stride, 0xffffffffu);
    for (uint32_t v = 0; v < table.vertex_count; ++v)
        for (uint32_t l = 0; l < table.light_count; ++l) {
            // 8-bit like every method (the shade pass reads unorm8): the exact reference is
            // itself exact only to 1/255.
            uint32_t byte = uint32_t(std::lround(std::clamp(table.at(v, l), 0.f, 1.f) * 255.f));
            uint32_t& word = out[size_t(v) * stride + l / 4];
            word = (word & ~(0xffu << (8 * (l % 4)))) | (byte << (8 * (l % 4)));
        }
    return out;
}

SceneAssets posed_assets(const Scene& scene, const SceneAssets& assets, const std::vector<glm::vec4>& positions,
                         float frame) {
    SceneAssets posed = assets;
    size_t v = 0;
    for (Groom& g : posed.grooms) {
        if (positions.size() < v + g.vertex_count())
            fail("posed_assets: {} positions, the grooms have more vertices", positions.size());
        for (glm::vec3& p : g.positions) p = glm::vec3(positions[v++]);
    }
    // `positions` may hold one padding entry (a buffer is never empty).
    if (v != positions.size() && !(v == 0 && positions.size() == 1))
        fail("posed_assets: {} positions for {} groom vertices", positions.size(), v);
    for (size_t m = 0; m < posed.meshes.size() && m < scene.meshes.size(); ++m)
        posed.meshes[m].positions = animate_mesh(scene.meshes[m], assets.meshes[m], frame, &posed.meshes[m].normals);
    return posed;
}

}  // namespace strandlab
