// Procedural scenery for shadow scenes: a subdivided floor plane and an ellipsoidal pair of
// shoulders that sits under the procedural head (pipeline/core/procedural.h).
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"

namespace strandlab {

Mesh make_procedural_plane(int cells) {
    if (cells < 1 || cells > 4096) fail("procedural plane: needs 1..4096 cells per side (got {})", cells);
    Mesh m;
    m.name = "plane";
    m.source = "procedural:plane";
    m.format = "procedural";
    const uint32_t n = uint32_t(cells) + 1;
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
            m.positions.push_back({float(i) / float(cells) - 0.5f, 0.f, float(j) / float(cells) - 0.5f});
            m.normals.push_back({0.f, 1.f, 0.f});
        }
    // Counter-clockwise seen from +Y (x right, z towards the viewer above it).
    for (uint32_t j = 0; j < uint32_t(cells); ++j)
        for (uint32_t i = 0; i < uint32_t(cells); ++i) {
            uint32_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
        }
    return m;
}

Mesh make_procedural_shoulders(int rings, int sectors) {
    if (rings < 4 || sectors < 8 || rings > 4096 || sectors > 4096)
        fail("procedural shoulders: needs 4..4096 rings and 8..4096 sectors (got {}, {})", rings, sectors);
    const glm::vec3 r(0.2f, 0.09f, 0.12f);
    const glm::vec3 centre(0.f, -0.27f, 0.f);  // top at y = -0.18: the head's neck ends at -0.22
    Mesh m;
    m.name = "shoulders";
    m.source = "procedural:shoulders";
    m.format = "procedural";
    const float pi = 3.14159265358979f;
    // Poles as single vertices; rings share vertices, so the surface is closed.
    m.positions.push_back(centre + glm::vec3(0, r.y, 0));
    m.normals.push_back({0, 1, 0});
    for (int i = 1; i < rings; ++i) {
        float theta = pi * float(i) / float(rings);
        for (int j = 0; j < sectors; ++j) {
            float phi = 2.f * pi * float(j) / float(sectors);
            glm::vec3 p(r.x * std::sin(theta) * std::cos(phi), r.y * std::cos(theta), r.z * std::sin(theta) * std::sin(phi));
            m.positions.push_back(centre + p);
            m.normals.push_back(glm::normalize(p / (r * r)));
        }
    }
    const uint32_t bottom = uint32_t(m.positions.size());
    m.positions.push_back(centre - glm::vec3(0, r.y, 0));
    m.normals.push_back({0, -1, 0});
    auto v = [&](int ring, int j) { return uint32_t(1 + (ring - 1) * sectors + j % sectors); };
    // Same winding as the procedural head: (i, j) -> (i, j+1) -> (i+1, j) faces outwards.
    for (int j = 0; j < sectors; ++j) m.indices.insert(m.indices.end(), {0u, v(1, j + 1), v(1, j)});
    for (int i = 1; i + 1 < rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            m.indices.insert(m.indices.end(), {v(i, j), v(i, j + 1), v(i + 1, j)});
            m.indices.insert(m.indices.end(), {v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)});
        }
    for (int j = 0; j < sectors; ++j) m.indices.insert(m.indices.end(), {v(rings - 1, j), v(rings - 1, j + 1), bottom});
    return m;
}

}  // namespace strandlab
