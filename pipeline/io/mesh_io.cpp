// load_mesh() and the PLY loader registry: PLY parsing (assimp) lives on the offline side,
// which registers itself, so the runtime-only binary stays free of offline libraries.
#include "pipeline/io/byte_reader.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

namespace {
MeshLoader& ply_loader() {
    static MeshLoader loader;
    return loader;
}
}  // namespace

void register_ply_loader(MeshLoader loader) { ply_loader() = std::move(loader); }

Mesh load_mesh(const std::filesystem::path& file) {
    const std::string ext = io_detail::lower_extension(file);
    if (ext == ".obj") return load_obj(file);
    if (ext == ".ply") {
        if (!ply_loader()) fail_file(file.string(), "PLY meshes need the full strandlab binary (offline side)");
        return ply_loader()(file);
    }
    fail_file(file.string(), "unknown mesh format '{}' (expected .obj or .ply)", ext);
}

}  // namespace strandlab
