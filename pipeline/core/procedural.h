// Procedural assets, so the default scene needs no external file. Deterministic from a seed.
#pragma once
#include "pipeline/core/groom.h"
#include "pipeline/core/mesh.h"
#include "pipeline/core/scene.h"

namespace strandlab {

// The procedural head, in head space (metres, origin at the head's centre, +Y up, the face
// towards +Z): an ellipsoidal skull with these radii on a neck.
struct HeadShape {
    glm::vec3 radii{0.078f, 0.1f, 0.092f};
    float neck_radius = 0.05f;
    float neck_length = 0.12f;
};

Mesh make_procedural_head(const HeadShape& shape = {}, int rings = 48, int sectors = 64);

// A floor: the unit square [-0.5, 0.5]^2 in the XZ plane (normal +Y), split into
// `cells` x `cells` quads so that the mesh rasterizer, which drops a triangle with a vertex
// behind the camera (no near clipping), loses only the cells there.
Mesh make_procedural_plane(int cells = 32);

// Shoulders for the procedural head: a flattened ellipsoid (radii 0.2, 0.09, 0.12 m) whose
// top lies at the head's neck bottom when placed at the head's transform (its centre is
// 0.27 m below the head centre), so hair hanging from the head falls onto it.
Mesh make_procedural_shoulders(int rings = 32, int sectors = 64);

// Strands rooted on the procedural head (head space). Styles: straight, wavy, curly, fur
// (short, dense, stiff) on the scalp; beard (short curls on the jaw, chin, lower cheeks and
// upper lip, falling down the face) and eyebrows (two mirrored arcs of very short hairs lying
// on the brow, pointing outward) on the face, never where the scalp styles grow. Strands
// come out in random order. Throws on an unknown style or impossible counts.
Groom make_procedural_groom(const ProceduralGroom& p, const HeadShape& shape = {});

// The styles make_procedural_groom knows, for the scene parser: whether `name` is one, and
// all of them as "straight, wavy, ...".
bool is_procedural_style(const std::string& name);
std::string procedural_style_names();

// Follower strands interpolated around guide strands (TressFX): per guide, `per_guide`
// followers whose offset from the guide grows from a small value at the root to `radius`
// at the tip. The guides are kept as strands too.
Groom make_followers(const Groom& guides, const Followers& f);

}  // namespace strandlab
