// A scene's assets in memory: grooms (after followers, transforms and shuffling) and
// meshes, loaded from files or generated procedurally.
#pragma once
#include <vector>

#include "pipeline/core/groom.h"
#include "pipeline/core/mesh.h"
#include "pipeline/core/scene.h"

namespace strandlab {

struct SceneAssets {
    std::vector<Mesh> meshes;    // same order as Scene::meshes, in world space
    std::vector<Groom> grooms;   // same order as Scene::grooms, in world space, strands shuffled
};

// Loads or generates everything the scene names. Errors name the asset file or the scene key.
SceneAssets load_assets(const Scene& scene);

}  // namespace strandlab
