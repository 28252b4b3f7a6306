#include "pipeline/io/offline/vdb_io.h"

#include <cmath>

#include <openvdb/openvdb.h>

#include "pipeline/core/error.h"

namespace strandlab {

namespace {
const char* kDimsKey = "strandlab_dims";  // the dense extent, so zero borders survive a round trip

size_t voxel_count(const glm::uvec3& d) { return size_t(d.x) * d.y * d.z; }
}  // namespace

void write_vdb(const std::filesystem::path& file, const std::vector<VoxelGrid>& grids) {
    openvdb::initialize();
    openvdb::GridPtrVec out;
    for (auto& g : grids) {
        if (g.name.empty()) fail_file(file.string(), "a grid without a name");
        if (!(g.voxel_size > 0.f) || !std::isfinite(g.voxel_size))
            fail_file(file.string(), "grid '{}': voxel size {} is not positive", g.name, g.voxel_size);
        if (g.values.size() != voxel_count(g.dims))
            fail_file(file.string(), "grid '{}': {} values for {}x{}x{} voxels", g.name, g.values.size(), g.dims.x,
                      g.dims.y, g.dims.z);
        auto grid = openvdb::FloatGrid::create(0.f);
        grid->setName(g.name);
        grid->setGridClass(openvdb::GRID_FOG_VOLUME);
        // OpenVDB puts voxel centres at integer index coordinates.
        auto xf = openvdb::math::Transform::createLinearTransform(double(g.voxel_size));
        glm::dvec3 centre0 = glm::dvec3(g.origin) + 0.5 * double(g.voxel_size);
        xf->postTranslate(openvdb::Vec3d(centre0.x, centre0.y, centre0.z));
        grid->setTransform(xf);
        grid->insertMeta(kDimsKey, openvdb::Vec3IMetadata(openvdb::Vec3i(int(g.dims.x), int(g.dims.y), int(g.dims.z))));
        auto acc = grid->getAccessor();
        for (uint32_t k = 0; k < g.dims.z; ++k)
            for (uint32_t j = 0; j < g.dims.y; ++j)
                for (uint32_t i = 0; i < g.dims.x; ++i) {
                    float v = g.values[i + size_t(g.dims.x) * (j + size_t(g.dims.y) * k)];
                    if (!std::isfinite(v))
                        fail_file(file.string(), "grid '{}': non-finite value at voxel ({}, {}, {})", g.name, i, j, k);
                    if (v != 0.f) acc.setValue(openvdb::Coord(int(i), int(j), int(k)), v);
                }
        out.push_back(grid);
    }
    try {
        openvdb::io::File f(file.string());
        f.write(out);
        f.close();
    } catch (const openvdb::Exception& e) {
        fail_file(file.string(), "cannot write OpenVDB file: {}", e.what());
    }
}

std::vector<VoxelGrid> read_vdb(const std::filesystem::path& file) {
    openvdb::initialize();
    if (!std::filesystem::exists(file)) fail_file(file.string(), "no such file");
    openvdb::GridPtrVecPtr grids;
    try {
        openvdb::io::File f(file.string());
        f.open();
        grids = f.getGrids();
        f.close();
    } catch (const openvdb::Exception& e) {
        fail_file(file.string(), "not a readable OpenVDB file: {}", e.what());
    }
    std::vector<VoxelGrid> out;
    for (auto& base : *grids) {
        auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
        if (!grid) continue;
        VoxelGrid g;
        g.name = grid->getName();
        openvdb::Vec3d vs = grid->transform().voxelSize();
        g.voxel_size = float(vs[0]);
        openvdb::Coord lo(0, 0, 0);
        if (auto dims = grid->getMetadata<openvdb::Vec3IMetadata>(kDimsKey)) {
            openvdb::Vec3i d = dims->value();
            g.dims = glm::uvec3(uint32_t(d[0]), uint32_t(d[1]), uint32_t(d[2]));
        } else {
            openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
            lo = box.min();
            openvdb::Coord d = box.dim();
            g.dims = box.empty() ? glm::uvec3(0) : glm::uvec3(uint32_t(d[0]), uint32_t(d[1]), uint32_t(d[2]));
        }
        openvdb::Vec3d c = grid->transform().indexToWorld(lo);
        g.origin = glm::vec3(glm::dvec3(c[0], c[1], c[2]) - 0.5 * vs[0]);
        g.values.assign(voxel_count(g.dims), 0.f);
        auto acc = grid->getConstAccessor();
        for (uint32_t k = 0; k < g.dims.z; ++k)
            for (uint32_t j = 0; j < g.dims.y; ++j)
                for (uint32_t i = 0; i < g.dims.x; ++i)
                    g.values[i + size_t(g.dims.x) * (j + size_t(g.dims.y) * k)] =
                        acc.getValue(lo.offsetBy(int(i), int(j), int(k)));
        out.push_back(std::move(g));
    }
    return out;
}

}  // namespace strandlab
