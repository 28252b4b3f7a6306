// Groom and mesh loaders (formats in shared/reference/FORMATS.md). Every count and offset
// is checked against the file size before it is read; a malformed file throws
// strandlab::Error naming the file and what is wrong. Never a partial groom.
#pragma once
#include <filesystem>
#include <functional>

#include "pipeline/core/groom.h"
#include "pipeline/core/mesh.h"

namespace strandlab {

Groom load_hair(const std::filesystem::path& file);       // Cem Yuksel .hair
Groom load_tfx(const std::filesystem::path& file);        // TressFX 4.0 binary or 2.0 text
Groom load_hairsalon(const std::filesystem::path& file);  // USC-HairSalon .data
// Dispatches on the extension (.hair, .tfx, .data).
Groom load_groom(const std::filesystem::path& file);

Mesh load_obj(const std::filesystem::path& file);
// Dispatches on the extension (.obj, .ply). PLY parsing lives on the offline side
// (assimp); the runtime-only binary reports that it cannot read PLY.
Mesh load_mesh(const std::filesystem::path& file);

using MeshLoader = std::function<Mesh(const std::filesystem::path&)>;
void register_ply_loader(MeshLoader loader);

}  // namespace strandlab
