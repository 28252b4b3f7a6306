#include "pipeline/core/mesh.h"

#include <cmath>
#include <utility>

#include "pipeline/core/error.h"

namespace strandlab {

Bounds Mesh::bounds() const {
    Bounds b;
    for (const glm::vec3& p : positions) b.add(p);
    return b;
}

void Mesh::validate(const std::string& where) const {
    if (positions.empty()) fail_file(where, "mesh has no vertices");
    if (indices.empty()) fail_file(where, "mesh has no triangles");
    if (indices.size() % 3 != 0)
        fail_file(where, "mesh has {} indices, not a multiple of 3", indices.size());
    for (size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= positions.size())
            fail_file(where, "triangle {} references vertex {}, but there are only {} vertices", i / 3,
                      indices[i], positions.size());
    for (size_t v = 0; v < positions.size(); ++v)
        if (!finite(positions[v])) fail_file(where, "vertex {} has a non-finite position", v);
    // Normals may still be absent (computed later); if present they are per vertex.
    if (!normals.empty()) {
        if (normals.size() != positions.size())
            fail_file(where, "mesh has {} normals for {} vertices", normals.size(), positions.size());
        for (size_t v = 0; v < normals.size(); ++v)
            if (!finite(normals[v])) fail_file(where, "vertex {} has a non-finite normal", v);
    }
}

void Mesh::compute_normals() {
    std::vector<glm::vec3> n(positions.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
        // The unnormalized cross product is twice the area times the normal: area weighting.
        const glm::vec3 w = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
        n[a] += w;
        n[b] += w;
        n[c] += w;
    }
    for (glm::vec3& v : n) {
        const float len = glm::length(v);
        // A vertex on no (or only degenerate) triangles still gets a unit normal.
        v = len > 0.0f && std::isfinite(len) ? v / len : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    normals = std::move(n);
}

void transform_mesh(Mesh& m, const glm::mat4& xf) {
    for (glm::vec3& p : m.positions) p = glm::vec3(xf * glm::vec4(p, 1.0f));
    const glm::mat3 linear(xf);
    const glm::mat3 normal_xf = glm::transpose(glm::inverse(linear));
    for (glm::vec3& n : m.normals) {
        const glm::vec3 t = normal_xf * n;
        const float len = glm::length(t);
        n = len > 0.0f ? t / len : n;
    }
    // A mirroring transform flips the winding; swap two corners so the counter-clockwise
    // side stays the side the normals point to.
    if (glm::determinant(linear) < 0.0f)
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
}

}  // namespace strandlab
