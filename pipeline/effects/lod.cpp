#include "pipeline/effects/lod.h"

#include <algorithm>
#include <cmath>

namespace strandlab {

namespace {

uint64_t prefix_segments(const std::vector<uint32_t>& off, uint32_t k) { return uint64_t(off[k]) - k; }

// The most strands whose prefix has at most `budget` segments (prefix segments grow with k).
uint32_t strands_within(const std::vector<uint32_t>& off, uint32_t max_k, double budget) {
    uint32_t lo = 0, hi = max_k;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo + 1) / 2;
        if (double(prefix_segments(off, mid)) <= budget) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

}  // namespace

std::vector<LodModelResult> compute_lod(const LodSettings& s, const std::vector<LodModelInput>& in) {
    std::vector<LodModelResult> out(in.size());
    std::vector<bool> reducible(in.size());
    uint64_t fixed = 0, flexible = 0;
    for (size_t i = 0; i < in.size(); ++i) {
        const auto& off = *in[i].strand_offsets;
        LodModelResult& r = out[i];
        r.strands_total = uint32_t(off.size() - 1);
        reducible[i] = r.strands_total > s.min_strands;
        if (!reducible[i]) {
            r.strands = r.strands_total;  // small models: not worth reducing, reduction shows most
        } else {
            // Phase 1: the quality cap. Phase 2: segments per 64x64 tile of screen area.
            uint32_t cap = std::min(r.strands_total, s.max_strands);
            double budget = double(s.tile_budget) * in[i].screen_area_px / (64.0 * 64.0);
            r.strands = strands_within(off, cap, budget);
        }
        r.segments = prefix_segments(off, r.strands);
        (reducible[i] ? flexible : fixed) += r.segments;
    }
    // Phase 3: the global cap, every reducible model by the same factor.
    if (fixed + flexible > s.global_cap && flexible > 0) {
        double f = s.global_cap > fixed ? double(s.global_cap - fixed) / double(flexible) : 0.0;
        for (size_t i = 0; i < in.size(); ++i) {
            if (!reducible[i]) continue;
            LodModelResult& r = out[i];
            r.strands = strands_within(*in[i].strand_offsets, r.strands, std::floor(double(r.segments) * f));
            r.segments = prefix_segments(*in[i].strand_offsets, r.strands);
            r.reduced_by_cap = true;
        }
    }
    for (size_t i = 0; i < in.size(); ++i) {
        const auto& off = *in[i].strand_offsets;
        LodModelResult& r = out[i];
        r.vertices = off[r.strands];
        r.radius_scale = r.strands > 0 ? std::sqrt(float(r.strands_total) / float(r.strands)) : 1.f;
        r.stride = (s.skip_distance > 0.f && in[i].distance > s.skip_distance) ? 2u : 1u;
        if (r.stride == 1) {
            r.drawn_segments = r.segments;
        } else {
            r.drawn_segments = 0;
            for (uint32_t k = 0; k < r.strands; ++k) r.drawn_segments += (off[k + 1] - off[k]) / 2;  // ceil(segs / 2)
        }
    }
    return out;
}

uint64_t lod_vertex_bound(const LodSettings& s, const std::vector<const std::vector<uint32_t>*>& strand_offsets) {
    uint64_t fixed_segments = 0, fixed_vertices = 0, flexible_vertices = 0;
    uint32_t min_segments = UINT32_MAX;  // of a reducible model's strand
    for (const auto* off : strand_offsets) {
        const uint32_t strands = uint32_t(off->size() - 1);
        const uint64_t vertices = off->back();
        if (strands <= s.min_strands) {
            fixed_segments += vertices - strands;
            fixed_vertices += vertices;
            continue;
        }
        flexible_vertices += vertices;
        for (uint32_t k = 0; k < strands; ++k) min_segments = std::min(min_segments, (*off)[k + 1] - (*off)[k] - 1);
    }
    if (flexible_vertices == 0) return fixed_vertices;
    // Phase 3 leaves the reducible models at most this many segments (compute_lod).
    const uint64_t segments = s.global_cap > fixed_segments ? s.global_cap - fixed_segments : 0;
    if (min_segments == 0) return fixed_vertices + flexible_vertices;  // a strand of one vertex: no bound
    const uint64_t bound = segments + segments / min_segments;         // strands <= segments / min_segments
    return fixed_vertices + std::min(flexible_vertices, bound);
}

uint64_t LodEffect::drawn_vertex_bound(const Scene& scene, const SceneAssets& assets) const {
    std::vector<const std::vector<uint32_t>*> offsets;
    for (const Groom& g : assets.grooms) offsets.push_back(&g.strand_offsets);
    return lod_vertex_bound(scene.lod, offsets);
}

double projected_area(const Bounds& b, const glm::mat4& view_proj, glm::uvec2 res) {
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (int c = 0; c < 8; ++c) {
        glm::vec3 p((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z);
        glm::vec4 h = view_proj * glm::vec4(p, 1.f);
        if (h.w <= 1e-6f) return double(res.x) * res.y;  // straddles the camera: assume it fills the screen
        glm::vec2 s = (glm::vec2(h) / h.w * 0.5f + 0.5f) * glm::vec2(res);
        lo = glm::min(lo, s);
        hi = glm::max(hi, s);
    }
    lo = glm::max(lo, glm::vec2(0.f));
    hi = glm::min(hi, glm::vec2(res));
    if (hi.x <= lo.x || hi.y <= lo.y) return 0.0;
    return double(hi.x - lo.x) * double(hi.y - lo.y);
}

void LodEffect::update_frame(FrameUpdate& fu) {
    CameraMatrices cam = camera_matrices(fu.scene, fu.frame);
    std::vector<LodModelInput> in;
    for (size_t slot = 0; slot < fu.models.size(); ++slot) {
        const Groom& g = fu.assets.grooms[fu.model_groom[slot]];
        Bounds b{glm::vec3(fu.models[slot].bounds_lo), glm::vec3(fu.models[slot].bounds_hi)};
        in.push_back({&g.strand_offsets, projected_area(b, cam.view_proj, fu.setup.resolution),
                      glm::length(b.center() - cam.eye)});
    }
    auto res = compute_lod(fu.scene.lod, in);
    nlohmann::json models = nlohmann::json::array();
    uint64_t total = 0, drawn = 0;
    for (size_t slot = 0; slot < res.size(); ++slot) {
        const LodModelResult& r = res[slot];
        shader::ModelGpu& m = fu.models[slot];
        m.vertices.y = r.vertices;
        m.lod.x = r.radius_scale;
        m.draw.x = r.stride;
        fu.setup.models[slot].vertex_count = r.vertices;
        fu.setup.models[slot].segment_count = uint32_t(r.drawn_segments);
        total += r.segments;
        drawn += r.drawn_segments;
        models.push_back({{"groom", fu.scene.grooms[fu.model_groom[slot]].name},
                          {"strands_total", r.strands_total},
                          {"strands", r.strands},
                          {"segments", r.segments},
                          {"drawn_segments", r.drawn_segments},
                          {"stride", r.stride},
                          {"radius_scale", r.radius_scale},
                          {"screen_area_px", in[slot].screen_area_px},
                          {"reduced_by_global_cap", r.reduced_by_cap}});
    }
    const LodSettings& s = fu.scene.lod;
    fu.report["lod"] = {{"settings",
                         {{"max_strands", s.max_strands},
                          {"min_strands", s.min_strands},
                          {"tile_budget", s.tile_budget},
                          {"global_cap", s.global_cap},
                          {"skip_distance", s.skip_distance}}},
                        {"segments", total},
                        {"drawn_segments", drawn},
                        {"models", models}};
}

}  // namespace strandlab
