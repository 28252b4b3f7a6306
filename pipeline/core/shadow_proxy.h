// A groom's shadow proxy generated from its strands' envelope (the talk's "very simple
// sculpted shadow proxy with inverted faces, that we draw into shadow maps", made
// automatically): the strands are voxelized, the occupied voxels grown by `dilate`, cavities
// the outside cannot reach are filled, and the boundary between the solid and the outside
// becomes a closed, outward-wound surface of voxel faces. The shadow-map pass draws only the
// faces turned away from the light (the "inverted faces"), so the map holds the depth where
// light leaves the proxy: receivers inside the proxy's extent along the light are not
// shadowed by its near side.
#pragma once
#include <string>

#include "pipeline/core/groom.h"
#include "pipeline/core/mesh.h"

namespace strandlab {

struct ShadowProxyInfo {
    float voxel = 0;                // voxel edge used (coarsened when the grid would be too large)
    glm::uvec3 grid{0};             // voxels per axis, padding included
    uint64_t solid_voxels = 0;
};

// Voxel grids are kept to at most this many voxels per axis: `voxel` is coarsened to fit.
constexpr uint32_t kShadowProxyMaxAxis = 256;

// Throws strandlab::Error on an empty groom, a non-positive voxel or dilate > 8.
Mesh make_shadow_proxy(const Groom& g, float voxel, uint32_t dilate, ShadowProxyInfo* info = nullptr);

}  // namespace strandlab
