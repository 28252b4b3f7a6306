// The head SDF from OpenVDB (offline side): tools::meshToSignedDistanceField with the
// layout's band, sampled at the dense grid's voxel centres and clamped to +-band (plain
// header: no OpenVDB types).
#pragma once
#include "pipeline/core/sdf_grid.h"

namespace strandlab {

DenseSdf mesh_to_sdf_openvdb(const Mesh& mesh, const SdfLayout& layout);

}  // namespace strandlab
