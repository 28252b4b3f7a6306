// The procedural head: one closed surface (genus 0) lofted from the top pole down an
// ellipsoidal skull, through a short flare onto a neck cylinder, closed by a bottom cap.
// Rings share vertices, so the mesh is watertight for ray tracing.
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"

namespace strandlab {

Mesh make_procedural_head(const HeadShape& shape, int rings, int sectors) {
    const glm::vec3 r = shape.radii;
    if (!(r.x > 0 && r.y > 0 && r.z > 0) || !finite(r)) fail("procedural head: radii must be positive and finite");
    if (!(shape.neck_radius > 0 && shape.neck_radius < std::min(r.x, r.z)))
        fail("procedural head: neck_radius must be in (0, min(radii.x, radii.z))");
    if (!(shape.neck_length > 0 && std::isfinite(shape.neck_length))) fail("procedural head: neck_length must be > 0");
    if (rings < 4 || sectors < 8 || rings > 4096 || sectors > 4096)
        fail("procedural head: needs 4..4096 rings and 8..4096 sectors (got {}, {})", rings, sectors);

    Mesh m;
    m.name = "head";
    m.source = "procedural:head";
    m.format = "procedural";
    const float pi = 3.14159265358979f;

    // The skull stops (polar angle theta_j below the equator) where its narrower horizontal
    // radius equals the neck radius; the neck continues from there.
    const float theta_j = pi - std::asin(shape.neck_radius / std::min(r.x, r.z));
    const float y_j = r.y * std::cos(theta_j);
    const float y_bottom = -r.y - shape.neck_length;
    const int neck_rings = std::max(2, rings / 6);

    auto ring_start = [&](int ring) { return uint32_t(1 + (ring - 1) * sectors); };  // ring >= 1

    m.positions.push_back({0, r.y, 0});
    m.normals.push_back({0, 1, 0});
    for (int i = 1; i <= rings; ++i) {
        float theta = theta_j * float(i) / float(rings);
        for (int j = 0; j < sectors; ++j) {
            float phi = 2.f * pi * float(j) / float(sectors);
            glm::vec3 p(r.x * std::sin(theta) * std::cos(phi), r.y * std::cos(theta), r.z * std::sin(theta) * std::sin(phi));
            m.positions.push_back(p);
            m.normals.push_back(glm::normalize(p / (r * r)));  // ellipsoid gradient
        }
    }
    for (int k = 1; k <= neck_rings; ++k) {
        float y = y_j + (y_bottom - y_j) * float(k) / float(neck_rings);
        for (int j = 0; j < sectors; ++j) {
            float phi = 2.f * pi * float(j) / float(sectors);
            glm::vec3 radial(std::cos(phi), 0, std::sin(phi));
            m.positions.push_back(glm::vec3(shape.neck_radius * radial.x, y, shape.neck_radius * radial.z));
            // The bottom ring is a crease shared with the cap: average the two normals.
            m.normals.push_back(k == neck_rings ? glm::normalize(radial + glm::vec3(0, -1, 0)) : radial);
        }
    }
    const uint32_t bottom = uint32_t(m.positions.size());
    m.positions.push_back({0, y_bottom, 0});
    m.normals.push_back({0, -1, 0});

    // Winding: (ring i, sector j) -> (i, j+1) -> (i+1, j) faces outwards, since the
    // parameterization runs downwards (i) and counter-clockwise seen from above (j).
    const int total_rings = rings + neck_rings;
    auto v = [&](int ring, int j) { return ring_start(ring) + uint32_t(j % sectors); };
    for (int j = 0; j < sectors; ++j) m.indices.insert(m.indices.end(), {0u, v(1, j + 1), v(1, j)});
    for (int i = 1; i < total_rings; ++i) {
        for (int j = 0; j < sectors; ++j) {
            m.indices.insert(m.indices.end(), {v(i, j), v(i, j + 1), v(i + 1, j)});
            m.indices.insert(m.indices.end(), {v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)});
        }
    }
    for (int j = 0; j < sectors; ++j) m.indices.insert(m.indices.end(), {v(total_rings, j), v(total_rings, j + 1), bottom});
    return m;
}

}  // namespace strandlab
