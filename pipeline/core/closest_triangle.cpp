#include "pipeline/core/closest_triangle.h"

#include <algorithm>
#include <cmath>

namespace strandlab {

ClosestHit closest_on_triangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    // Voronoi regions of the vertices, edges and face, in that order.
    ClosestHit h;
    auto done = [&](float u, float v, float w) {
        h.bary = {u, v, w};
        h.point = u * a + v * b + w * c;
        h.distance = glm::length(p - h.point);
        return h;
    };
    glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.f && d2 <= 0.f) return done(1, 0, 0);
    glm::vec3 bp = p - b;
    float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.f && d4 <= d3) return done(0, 1, 0);
    float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.f && d1 >= 0.f && d3 <= 0.f) {
        float v = d1 / (d1 - d3);
        return done(1 - v, v, 0);
    }
    glm::vec3 cp = p - c;
    float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.f && d5 <= d6) return done(0, 0, 1);
    float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.f && d2 >= 0.f && d6 <= 0.f) {
        float w = d2 / (d2 - d6);
        return done(1 - w, 0, w);
    }
    float va = d3 * d6 - d5 * d4;
    if (va <= 0.f && (d4 - d3) >= 0.f && (d5 - d6) >= 0.f) {
        float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return done(0, 1 - w, w);
    }
    float denom = 1.f / (va + vb + vc);
    float v = vb * denom, w = vc * denom;
    return done(1 - v - w, v, w);
}

TriangleGrid::TriangleGrid(const Mesh& mesh, uint32_t target_per_cell) : mesh_(mesh) {
    Bounds b = mesh.bounds();
    size_t nt = mesh.triangle_count();
    if (b.empty() || nt == 0) return;
    glm::vec3 ext = glm::max(b.extent(), glm::vec3(1e-6f));
    // About target_per_cell triangles per cell for a surface-like mesh (cells ~ n^(1/2) per axis).
    float cells_wanted = std::max(1.f, float(nt) / float(std::max(target_per_cell, 1u)));
    float area = 2.f * (ext.x * ext.y + ext.y * ext.z + ext.x * ext.z);
    cell_ = std::max(std::sqrt(area / cells_wanted), 1e-6f);
    origin_ = b.lo;
    dims_ = glm::clamp(glm::ivec3(glm::ceil(ext / cell_)), glm::ivec3(1), glm::ivec3(256));
    cell_ = std::max({ext.x / dims_.x, ext.y / dims_.y, ext.z / dims_.z}) * 1.0001f;
    auto cell_of = [&](const glm::vec3& p) {
        return glm::clamp(glm::ivec3(glm::floor((p - origin_) / cell_)), glm::ivec3(0), dims_ - 1);
    };
    size_t ncell = size_t(dims_.x) * dims_.y * dims_.z;
    std::vector<uint32_t> count(ncell + 1, 0);
    auto for_cells = [&](size_t t, auto&& f) {
        const glm::vec3 &p0 = mesh.positions[mesh.indices[3 * t]], &p1 = mesh.positions[mesh.indices[3 * t + 1]],
                        &p2 = mesh.positions[mesh.indices[3 * t + 2]];
        glm::ivec3 lo = cell_of(glm::min(p0, glm::min(p1, p2))), hi = cell_of(glm::max(p0, glm::max(p1, p2)));
        for (int z = lo.z; z <= hi.z; ++z)
            for (int y = lo.y; y <= hi.y; ++y)
                for (int x = lo.x; x <= hi.x; ++x) f(size_t(x) + dims_.x * (size_t(y) + size_t(dims_.y) * z));
    };
    for (size_t t = 0; t < nt; ++t) for_cells(t, [&](size_t c) { ++count[c + 1]; });
    for (size_t c = 0; c < ncell; ++c) count[c + 1] += count[c];
    cell_start_ = count;
    refs_.resize(count[ncell]);
    for (size_t t = 0; t < nt; ++t) for_cells(t, [&](size_t c) { refs_[count[c]++] = uint32_t(t); });
}

ClosestHit TriangleGrid::closest(const glm::vec3& p, float max_distance) const {
    ClosestHit best;
    best.distance = max_distance;
    if (refs_.empty()) return best;
    glm::vec3 q = (p - origin_) / cell_;
    glm::ivec3 c = glm::clamp(glm::ivec3(glm::floor(q)), glm::ivec3(0), dims_ - 1);
    // Distance from p to the grid box (0 inside): rings closer than that hold nothing.
    glm::vec3 outside = glm::max(glm::max(-q, q - glm::vec3(dims_)), glm::vec3(0.f)) * cell_;
    float base = glm::length(outside);
    int max_ring = std::max({dims_.x, dims_.y, dims_.z});
    for (int r = 0; r <= max_ring; ++r) {
        // Every cell of ring r+1 is at least base + r * cell away from p.
        if (best.triangle >= 0 && base + float(r - 1) * cell_ > best.distance) break;
        if (base + float(r - 1) * cell_ > max_distance) break;
        glm::ivec3 lo = c - r, hi = c + r;
        for (int z = std::max(lo.z, 0); z <= std::min(hi.z, dims_.z - 1); ++z)
            for (int y = std::max(lo.y, 0); y <= std::min(hi.y, dims_.y - 1); ++y)
                for (int x = std::max(lo.x, 0); x <= std::min(hi.x, dims_.x - 1); ++x) {
                    bool shell = x == lo.x || x == hi.x || y == lo.y || y == hi.y || z == lo.z || z == hi.z;
                    if (!shell) continue;
                    size_t cell = size_t(x) + dims_.x * (size_t(y) + size_t(dims_.y) * z);
                    for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
                        uint32_t t = refs_[k];
                        ClosestHit h = closest_on_triangle(p, mesh_.positions[mesh_.indices[3 * t]],
                                                           mesh_.positions[mesh_.indices[3 * t + 1]],
                                                           mesh_.positions[mesh_.indices[3 * t + 2]]);
                        // Ties go to the lower index, so the result does not depend on the visiting order.
                        if (h.distance < best.distance || (h.distance == best.distance && best.triangle >= 0 &&
                                                           int64_t(t) < best.triangle)) {
                            best = h;
                            best.triangle = t;
                        }
                    }
                }
    }
    return best;
}

}  // namespace strandlab
