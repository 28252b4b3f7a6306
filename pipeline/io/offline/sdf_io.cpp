// The OpenVDB half of the SDF bake (methods/bake/sdf_bake.h): only this file includes
// OpenVDB for it (OpenVDB headers compile slowly).
#include "pipeline/io/offline/sdf_io.h"

#include <algorithm>

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

namespace strandlab {

DenseSdf mesh_to_sdf_openvdb(const Mesh& mesh, const SdfLayout& l) {
    openvdb::initialize();
    // VDB index space: voxel centres at integer coordinates, so our voxel (i,j,k) centre
    // origin + (ijk + 0.5) voxel maps to index ijk.
    auto xf = openvdb::math::Transform::createLinearTransform(double(l.voxel));
    xf->postTranslate(openvdb::Vec3d(l.origin.x + 0.5 * l.voxel, l.origin.y + 0.5 * l.voxel, l.origin.z + 0.5 * l.voxel));
    std::vector<openvdb::Vec3s> pts;
    std::vector<openvdb::Vec3I> tris;
    for (auto& p : mesh.positions) pts.push_back(openvdb::Vec3s(p.x, p.y, p.z));  // world space: xf maps to voxels
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
        tris.push_back({mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]});
    std::vector<openvdb::Vec4I> quads;
    float band_vox = l.band / l.voxel + 1.f;
    auto grid = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(*xf, pts, tris, quads, band_vox, band_vox);
    DenseSdf s;
    s.origin = l.origin;
    s.voxel = l.voxel;
    s.dims = l.dims;
    s.band = l.band;
    s.source = "openvdb";
    s.values.resize(size_t(l.dims.x) * l.dims.y * l.dims.z);
    auto acc = grid->getConstAccessor();
    for (uint32_t k = 0; k < l.dims.z; ++k)
        for (uint32_t j = 0; j < l.dims.y; ++j)
            for (uint32_t i = 0; i < l.dims.x; ++i) {
                float v = acc.getValue(openvdb::Coord(int(i), int(j), int(k)));  // background: +-band outside the band
                s.values[i + l.dims.x * (j + size_t(l.dims.y) * k)] = std::clamp(v, -l.band, l.band);
            }
    return s;
}

}  // namespace strandlab
