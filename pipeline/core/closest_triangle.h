// Closest point on a triangle mesh (CPU): a uniform grid of triangle references searched in
// rings of cells around the query. Used at import to bind strand roots to their parent
// triangle and by the runtime's CPU fallback for the head SDF (no Embree/OpenVDB here).
#pragma once
#include <cstdint>
#include <vector>

#include "pipeline/core/mesh.h"

namespace strandlab {

struct ClosestHit {
    int64_t triangle = -1;  // -1: nothing within the search radius
    glm::vec3 point{0.f};
    glm::vec3 bary{0.f};    // weights of the triangle's vertices 0, 1, 2
    float distance = 0.f;
};

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
ClosestHit closest_on_triangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

class TriangleGrid {
public:
    explicit TriangleGrid(const Mesh& mesh, uint32_t target_per_cell = 4);
    // The closest triangle within max_distance (infinite by default) of p.
    ClosestHit closest(const glm::vec3& p, float max_distance = 3.0e38f) const;

private:
    const Mesh& mesh_;
    glm::vec3 origin_{0.f};
    float cell_ = 1.f;
    glm::ivec3 dims_{1};
    std::vector<uint32_t> cell_start_, refs_;
};

}  // namespace strandlab
