// The head's signed distance field as a dense grid (negative inside), for the hair
// simulation's collisions. Three sources, in this order of preference:
//   1. a baked file (`simulation.sdf_file`, written by `strandlab bake-sdf`, which builds it
//      with OpenVDB's meshToLevelSet): a plain binary grid the runtime reads without OpenVDB;
//   2. the offline side's builder (OfflineServices::sdf_builder in the full binary: OpenVDB);
//   3. the CPU fallback below (strandlab-rt): exact closest-triangle distances within a band,
//      sign by ray parity along x (the mesh must be closed).
// Values are clamped to +-band (the collision only needs the surface's neighbourhood).
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/core/mesh.h"

namespace strandlab {

// Voxel (i, j, k) holds the distance at the voxel centre origin + (ijk + 0.5) * voxel
// (index i + dims.x * (j + dims.y * k)).
struct DenseSdf {
    glm::vec3 origin{0.f};
    float voxel = 1.f;
    glm::uvec3 dims{0};
    float band = 0.f;              // |value| <= band
    std::vector<float> values;
    std::string source;            // "file", "openvdb", "cpu"

    // Trilinear sample at a world point (clamped to the grid).
    float sample(const glm::vec3& p) const;
    glm::vec3 gradient(const glm::vec3& p) const;  // central differences of sample()
    // Per voxel (distance, gradient() at its centre), in `values`' order: a grid whose trilinear
    // sample gives a collision step's distance and direction at once.
    std::vector<glm::vec4> with_gradient() const;
};

struct SdfLayout {
    glm::vec3 origin{0.f};
    float voxel = 1.f;
    glm::uvec3 dims{0};
    float band = 0.f;
};
// A grid covering `region` (padded by two voxels and `band`), `resolution` voxels along its
// longest axis; band = 4 voxels unless given.
SdfLayout sdf_layout(const Bounds& region, uint32_t resolution, float band = 0.f);

DenseSdf compute_sdf_cpu(const Mesh& mesh, const SdfLayout& layout);

// A builder of the offline side (OpenVDB).
using SdfBuilder = std::function<DenseSdf(const Mesh&, const SdfLayout&)>;
// `builder` if it is set, else the CPU fallback.
DenseSdf build_sdf(const Mesh& mesh, const SdfLayout& layout, const SdfBuilder& builder);

// File: "SLSDF001", dims (3 x u32), origin (3 x f32), voxel, band (f32), values (f32 each).
void write_sdf(const std::filesystem::path& file, const DenseSdf& sdf);
DenseSdf read_sdf(const std::filesystem::path& file);

}  // namespace strandlab
