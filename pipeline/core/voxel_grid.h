// A dense float grid with its placement: what the density volume downloads and the offline
// side writes as OpenVDB (pipeline/io/offline/vdb_io.h). Plain data, so the runtime holds
// it without depending on the offline side.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace strandlab {

// Voxel (i, j, k) is values[i + dims.x * (j + dims.y * k)]; its centre is at
// origin + (ijk + 0.5) * voxel_size (origin: the corner of voxel (0,0,0)).
struct VoxelGrid {
    std::string name;
    glm::vec3 origin{0.f};
    float voxel_size = 1.f;
    glm::uvec3 dims{0};
    std::vector<float> values;
};

}  // namespace strandlab
