// Import-time binding of strand roots to the parent mesh (the talk, "skinning"): per strand
// root the closest triangle, its barycentrics and the triangle's tangent frame (normal and
// tangent, octahedral-encoded), and the strand's vertices in that root frame (rest pose).
// Stored per mesh LOD: the runtime meshes have one LOD, so `lods` holds one entry, but a
// mesh with LODs binds each LOD's triangles separately (indices differ between LODs).
#pragma once
#include <cstdint>
#include <vector>

#include "pipeline/core/groom.h"
#include "pipeline/core/mesh.h"

namespace strandlab {

// One root record, 16 bytes (the GPU layout of `skin_roots`): triangle index; barycentrics
// (weights of vertices 1 and 2) as 2 x unorm16; normal and tangent as octahedral 2 x snorm16.
struct RootBinding {
    uint32_t triangle = 0;
    uint32_t bary = 0;
    uint32_t normal = 0;
    uint32_t tangent = 0;
};

struct SkinLod {
    std::vector<RootBinding> roots;       // one per strand
    std::vector<glm::vec3> local;         // per vertex: rest position in its root's frame
};

struct SkinBinding {
    std::vector<SkinLod> lods;            // per mesh LOD (one here)
};

// Octahedral unit-vector encoding (Meyer et al. 2010) packed as two snorm16.
uint32_t encode_octahedral(const glm::vec3& n);
glm::vec3 decode_octahedral(uint32_t packed);
uint32_t pack_unorm2x16(glm::vec2 v);
glm::vec2 unpack_unorm2x16(uint32_t p);

// The orthonormal frame of a triangle (columns: tangent along edge 0-1, bitangent, normal).
glm::mat3 triangle_frame(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// A root's frame and origin on the given mesh positions, exactly as the skin shader computes
// them: the stored (decoded, re-orthonormalized) rest frame rotated by the triangle's
// rotation from rest to `current`. With current == rest the rotation is the identity.
struct RootFrame {
    glm::mat3 frame;
    glm::vec3 origin;
};
RootFrame root_frame(const RootBinding& r, const Mesh& rest, const std::vector<glm::vec3>& current);

// Binds every strand root of `groom` to the closest triangle of `mesh` (both world space at rest).
SkinBinding bind_groom(const Groom& groom, const Mesh& mesh);

// CPU twin of the skin pass: world positions of every vertex for the mesh's current positions.
std::vector<glm::vec3> skin_positions(const SkinLod& lod, const Groom& groom, const Mesh& rest,
                                      const std::vector<glm::vec3>& current);

}  // namespace strandlab
