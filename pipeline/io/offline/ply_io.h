#pragma once
#include <filesystem>

#include "pipeline/core/mesh.h"

namespace strandlab {
// PLY (binary or ASCII) through assimp.
Mesh load_ply(const std::filesystem::path& file);
// Makes load_mesh() accept .ply.
void enable_ply_loading();
}  // namespace strandlab
