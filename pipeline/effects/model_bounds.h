// Effects that move the hair (simulation, skinning) widen a model's world bounds each frame,
// and with them its depth range (the 10-bit depth is renormalized to it) - as the renderer
// computes them for the static groom.
#pragma once
#include <algorithm>

#include "pipeline/core/math.h"
#include "shared/gpu_types.h"

namespace strandlab {

inline Bounds model_bounds(const shader::ModelGpu& m) {
    Bounds b;
    b.add(glm::vec3(m.bounds_lo));
    b.add(glm::vec3(m.bounds_hi));
    return b;
}

inline void set_model_bounds(shader::ModelGpu& m, const Bounds& b, const glm::mat4& view, float near) {
    float zmin = 1e30f, zmax = -1e30f;
    for (int c = 0; c < 8; ++c) {
        glm::vec3 p((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z);
        float z = -(view * glm::vec4(p, 1.f)).z;
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
    }
    zmin = std::max(zmin, near);
    zmax = std::max(zmax, zmin * 1.0001f + 1e-6f);
    m.depth_range = glm::vec4(zmin, zmax, m.depth_range.z, m.depth_range.w);
    m.bounds_lo = glm::vec4(b.lo, 0.f);
    m.bounds_hi = glm::vec4(b.hi, 0.f);
}

// The bounds of a box's corners under an affine transform.
inline Bounds transform_bounds(const Bounds& b, const glm::mat4& xf) {
    Bounds out;
    for (int c = 0; c < 8; ++c)
        out.add(glm::vec3(xf * glm::vec4((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z, 1.f)));
    return out;
}

}  // namespace strandlab
