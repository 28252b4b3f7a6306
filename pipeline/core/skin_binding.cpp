#include "pipeline/core/skin_binding.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/closest_triangle.h"
#include "pipeline/core/error.h"

namespace strandlab {

namespace {
int16_t to_snorm16(float v) { return int16_t(std::lround(std::clamp(v, -1.f, 1.f) * 32767.f)); }
float from_snorm16(uint32_t bits) { return std::max(float(int16_t(uint16_t(bits))) / 32767.f, -1.f); }
float sign_not_zero(float v) { return v >= 0.f ? 1.f : -1.f; }
}  // namespace

uint32_t encode_octahedral(const glm::vec3& n) {
    glm::vec3 v = n / (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
    glm::vec2 e(v.x, v.y);
    if (v.z < 0.f) e = glm::vec2((1.f - std::abs(v.y)) * sign_not_zero(v.x), (1.f - std::abs(v.x)) * sign_not_zero(v.y));
    return uint32_t(uint16_t(to_snorm16(e.x))) | (uint32_t(uint16_t(to_snorm16(e.y))) << 16);
}

glm::vec3 decode_octahedral(uint32_t p) {
    glm::vec2 e(from_snorm16(p & 0xFFFFu), from_snorm16(p >> 16));
    glm::vec3 v(e.x, e.y, 1.f - std::abs(e.x) - std::abs(e.y));
    if (v.z < 0.f) {
        float x = (1.f - std::abs(e.y)) * sign_not_zero(e.x), y = (1.f - std::abs(e.x)) * sign_not_zero(e.y);
        v.x = x;
        v.y = y;
    }
    return glm::normalize(v);
}

uint32_t pack_unorm2x16(glm::vec2 v) {
    auto q = [](float x) { return uint32_t(std::lround(std::clamp(x, 0.f, 1.f) * 65535.f)); };
    return q(v.x) | (q(v.y) << 16);
}
glm::vec2 unpack_unorm2x16(uint32_t p) { return glm::vec2(float(p & 0xFFFFu), float(p >> 16)) / 65535.f; }

glm::mat3 triangle_frame(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    glm::vec3 t = glm::normalize(b - a);
    return glm::mat3(t, glm::cross(n, t), n);
}

namespace {
glm::mat3 stored_frame(const RootBinding& r) {
    glm::vec3 n = decode_octahedral(r.normal), t = decode_octahedral(r.tangent);
    t = glm::normalize(t - n * glm::dot(n, t));
    return glm::mat3(t, glm::cross(n, t), n);
}
glm::vec3 bary_point(const RootBinding& r, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    glm::vec2 uv = unpack_unorm2x16(r.bary);
    return a + uv.x * (b - a) + uv.y * (c - a);
}
}  // namespace

RootFrame root_frame(const RootBinding& r, const Mesh& rest, const std::vector<glm::vec3>& cur) {
    const uint32_t* i = &rest.indices[3 * size_t(r.triangle)];
    glm::mat3 fr = triangle_frame(rest.positions[i[0]], rest.positions[i[1]], rest.positions[i[2]]);
    glm::mat3 fc = triangle_frame(cur[i[0]], cur[i[1]], cur[i[2]]);
    RootFrame out;
    out.frame = fc * glm::transpose(fr) * stored_frame(r);
    out.origin = bary_point(r, cur[i[0]], cur[i[1]], cur[i[2]]);
    return out;
}

SkinBinding bind_groom(const Groom& groom, const Mesh& mesh) {
    if (mesh.triangle_count() == 0) fail("skinning: mesh '{}' has no triangles to bind groom '{}' to", mesh.name, groom.name);
    TriangleGrid grid(mesh);
    SkinLod lod;
    lod.roots.resize(groom.strand_count());
    lod.local.resize(groom.vertex_count());
    for (size_t s = 0; s < groom.strand_count(); ++s) {
        uint32_t first = groom.strand_offsets[s];
        ClosestHit h = grid.closest(groom.positions[first]);
        const uint32_t* i = &mesh.indices[3 * size_t(h.triangle)];
        const glm::vec3 &a = mesh.positions[i[0]], &b = mesh.positions[i[1]], &c = mesh.positions[i[2]];
        RootBinding& r = lod.roots[s];
        r.triangle = uint32_t(h.triangle);
        r.bary = pack_unorm2x16({h.bary.y, h.bary.z});
        glm::mat3 f = triangle_frame(a, b, c);
        r.normal = encode_octahedral(f[2]);
        r.tangent = encode_octahedral(f[0]);
        // Local coordinates against exactly what the runtime decodes, so the rest pose is reproduced.
        RootFrame rf = root_frame(r, mesh, mesh.positions);
        glm::mat3 inv = glm::transpose(rf.frame);
        for (uint32_t v = first; v < groom.strand_offsets[s + 1]; ++v) lod.local[v] = inv * (groom.positions[v] - rf.origin);
    }
    SkinBinding b;
    b.lods.push_back(std::move(lod));
    return b;
}

std::vector<glm::vec3> skin_positions(const SkinLod& lod, const Groom& groom, const Mesh& rest,
                                      const std::vector<glm::vec3>& current) {
    std::vector<glm::vec3> out(groom.vertex_count());
    for (size_t s = 0; s < groom.strand_count(); ++s) {
        RootFrame rf = root_frame(lod.roots[s], rest, current);
        for (uint32_t v = groom.strand_offsets[s]; v < groom.strand_offsets[s + 1]; ++v)
            out[v] = rf.origin + rf.frame * lod.local[v];
    }
    return out;
}

}  // namespace strandlab
