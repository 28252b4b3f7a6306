// `strandlab export-blender`: writes a scene, resolved (procedural grooms generated,
// followers added, transforms applied), as plain files that a Blender script
// (experiments/blender/render_cycles.py) turns into a Cycles scene. Layout of DIR:
//   blender_scene.json          camera, lights, environment, materials, file names
//   groom_<k>_points.f32        float32 x,y,z per vertex, strand after strand (little endian)
//   groom_<k>_offsets.u32       uint32 strand_count+1 vertex offsets
//   groom_<k>_radius.f32        float32 fibre radius per vertex (scene units)
//   mesh_<k>.obj                triangles with per-vertex normals, in world space
#pragma once
#include <filesystem>

#include <CLI/CLI.hpp>

#include "pipeline/core/assets.h"
#include "pipeline/core/scene.h"

namespace strandlab {

// Writes the export of `scene` at `frame` to `dir` (created if missing). Returns the path
// of blender_scene.json. Throws strandlab::Error naming the file on any write failure.
std::filesystem::path write_blender_export(const Scene& scene, const SceneAssets& assets, float frame,
                                           const std::filesystem::path& dir);

void add_export_command(CLI::App& app);  // strandlab export-blender SCENE --out DIR [--frame F] [--set k=v]

}  // namespace strandlab
