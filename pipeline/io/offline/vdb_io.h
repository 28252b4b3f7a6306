// OpenVDB volumes (offline side): dense float grids written as sparse FloatGrids (zero is
// the background) with their voxel size and world transform, for inspection in Blender or
// Houdini. Only vdb_io.cpp includes OpenVDB (it compiles slowly); this header is plain.
#pragma once
#include <filesystem>
#include <vector>

#include "pipeline/core/voxel_grid.h"

namespace strandlab {

// One FloatGrid per entry, named after it. Throws strandlab::Error naming the file on
// failure (bad grid, unwritable file).
void write_vdb(const std::filesystem::path& file, const std::vector<VoxelGrid>& grids);
// Reads back every FloatGrid as a dense VoxelGrid (the dims stored by write_vdb, else the
// active voxels' bounding box). Throws strandlab::Error naming the file.
std::vector<VoxelGrid> read_vdb(const std::filesystem::path& file);

}  // namespace strandlab
