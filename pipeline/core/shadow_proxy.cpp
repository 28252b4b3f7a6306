#include "pipeline/core/shadow_proxy.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/core/error.h"

namespace strandlab {

Mesh make_shadow_proxy(const Groom& g, float voxel, uint32_t dilate, ShadowProxyInfo* info) {
    if (!(voxel > 0.f) || !std::isfinite(voxel)) fail("shadow proxy of '{}': voxel {} must be > 0", g.name, voxel);
    if (dilate > 8) fail("shadow proxy of '{}': dilate {} exceeds 8 voxels", g.name, dilate);
    if (g.vertex_count() == 0) fail("shadow proxy of '{}': the groom has no vertices", g.name);
    const Bounds b = g.bounds();
    // One empty voxel of padding beyond the dilation on every side, so the outside is connected.
    const uint32_t pad = dilate + 1;
    const float longest = std::max({b.extent().x, b.extent().y, b.extent().z});
    voxel = std::max(voxel, longest / float(kShadowProxyMaxAxis - 2 * pad - 2));
    const glm::vec3 origin = b.lo - float(pad) * voxel;
    glm::uvec3 n = glm::uvec3(glm::ceil(b.extent() / voxel)) + 1u + 2u * pad;
    auto at = [&](uint32_t x, uint32_t y, uint32_t z) { return (size_t(z) * n.y + y) * n.x + x; };
    std::vector<uint8_t> occ(size_t(n.x) * n.y * n.z, 0);
    // Clamped to the interior (float rounding near the bounds' high side), so the padding stays empty.
    auto mark = [&](const glm::vec3& p) {
        glm::uvec3 c = glm::uvec3(glm::clamp(glm::floor((p - origin) / voxel), glm::vec3(float(pad)), glm::vec3(n - 1u - pad)));
        occ[at(c.x, c.y, c.z)] = 1;
    };
    // Points along each segment at most half a voxel apart: no voxel a segment crosses is missed
    // except at corners, which the dilation covers.
    for (size_t s = 0; s < g.strand_count(); ++s)
        for (uint32_t v = g.strand_offsets[s]; v < g.strand_offsets[s + 1]; ++v) {
            mark(g.positions[v]);
            if (v + 1 == g.strand_offsets[s + 1]) continue;
            glm::vec3 a = g.positions[v], d = g.positions[v + 1] - a;
            int steps = int(std::ceil(glm::length(d) / (0.5f * voxel)));
            for (int k = 1; k < steps; ++k) mark(a + d * (float(k) / float(steps)));
        }
    // Dilation by a (2 dilate + 1)^3 cube, one axis at a time.
    for (int axis = 0; axis < 3 && dilate > 0; ++axis) {
        std::vector<uint8_t> out(occ.size(), 0);
        for (uint32_t z = 0; z < n.z; ++z)
            for (uint32_t y = 0; y < n.y; ++y)
                for (uint32_t x = 0; x < n.x; ++x) {
                    if (!occ[at(x, y, z)]) continue;
                    glm::ivec3 c(x, y, z);
                    for (int o = -int(dilate); o <= int(dilate); ++o) {
                        glm::ivec3 q = c;
                        q[axis] += o;
                        if (q[axis] >= 0 && q[axis] < int(n[axis])) out[at(q.x, q.y, q.z)] = 1;
                    }
                }
        occ.swap(out);
    }
    // The outside: every empty voxel 6-connected to the (empty) grid corner.
    std::vector<uint8_t> outside(occ.size(), 0);
    std::vector<glm::uvec3> stack{glm::uvec3(0)};
    outside[0] = 1;
    const glm::ivec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    while (!stack.empty()) {
        glm::ivec3 c(stack.back());
        stack.pop_back();
        for (auto& d : dirs) {
            glm::ivec3 q = c + d;
            if (glm::any(glm::lessThan(q, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(q, glm::ivec3(n)))) continue;
            size_t i = at(q.x, q.y, q.z);
            if (occ[i] || outside[i]) continue;
            outside[i] = 1;
            stack.push_back(glm::uvec3(q));
        }
    }
    Mesh m;
    m.name = g.name + ":shadow-proxy";
    m.source = "generated:strand-envelope";
    m.format = "procedural";
    uint64_t solid = 0;
    for (uint32_t z = 0; z < n.z; ++z)
        for (uint32_t y = 0; y < n.y; ++y)
            for (uint32_t x = 0; x < n.x; ++x) {
                if (outside[at(x, y, z)]) continue;
                ++solid;
                for (int f = 0; f < 6; ++f) {
                    glm::ivec3 q = glm::ivec3(x, y, z) + dirs[f];
                    // The padding keeps every solid voxel's neighbours inside the grid.
                    if (!outside[at(q.x, q.y, q.z)]) continue;
                    // The face on side dirs[f]: its two in-plane axes u, v with u x v = dirs[f],
                    // so corners 0, u, u+v, v run counter-clockwise seen from outside.
                    const int axis = f / 2;
                    const bool pos = dirs[f][axis] > 0;
                    glm::ivec3 u(0), v(0);
                    u[(axis + 1) % 3] = 1;
                    v[(axis + 2) % 3] = 1;
                    if (!pos) std::swap(u, v);
                    glm::ivec3 c0(x, y, z);
                    if (pos) c0[axis] += 1;
                    const uint32_t base = uint32_t(m.positions.size());
                    for (glm::ivec3 c : {c0, c0 + u, c0 + u + v, c0 + v}) {
                        m.positions.push_back(origin + glm::vec3(c) * voxel);
                        m.normals.push_back(glm::vec3(dirs[f]));
                    }
                    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
                }
            }
    if (info) *info = {voxel, n, solid};
    return m;
}

}  // namespace strandlab
