// What the compose pass draws and in which order (the talk, "Composition"): every hair model
// as a screen-space quad (its atlas rectangle) among the other transparent objects, back to
// front, with the talk's sorting heuristics (hair biased by half a metre, facial hair before
// the head hair of the same character).
#pragma once
#include <string>
#include <vector>

#include "pipeline/core/scene.h"
#include "shared/transparent_math.h"

namespace strandlab {

// One transparent object of a frame: a glass pane (one quad) or a particle system (its
// quads, far to near), with the distance it sorts by (centre to eye, plus its sort_bias).
struct TransparentObject {
    uint32_t first = 0, count = 0;
    float distance = 0.f;
};

struct FrameTransparents {
    std::vector<shader::TransparentGpu> quads;
    std::vector<TransparentObject> objects;  // scene order
};

// The scene's transparents at the camera: particles become billboards facing the eye; each
// quad gets its pixel bounds for early reject (the whole screen when it reaches behind the
// camera, an empty rectangle when it is off screen).
FrameTransparents frame_transparents(const Scene& scene, const CameraMatrices& cam, glm::uvec2 resolution);

struct HairSortKey {
    float distance = 0.f;   // groom bounds centre to eye
    bool facial = false;
    std::string character;  // the mesh it is attached to ("" : none)
};

struct ComposeEntry {
    bool hair = false;
    uint32_t index = 0;  // groom (hair) or transparent object
    float key = 0.f;     // the distance it was sorted by
    bool operator==(const ComposeEntry& o) const { return hair == o.hair && index == o.index; }
};

// Back to front: descending key, ties in input order (hair first). A hair model's key is its
// distance plus hair_bias; with facial_first a facial groom's key is raised just above every
// non-facial groom of its character, so it is drawn before them.
std::vector<ComposeEntry> composition_order(const std::vector<HairSortKey>& hair,
                                            const std::vector<TransparentObject>& objects,
                                            const CompositionSettings& settings);

}  // namespace strandlab
