// Head animation on the CPU (the "pre-skinned" head mesh of the talk): a rigid head-joint
// rotation about a pivot plus a skinned neck bend weighted by rest height. The simulation
// sees only the rigid joint (it runs in head space); the skinning pass follows the
// deformed triangles.
#pragma once
#include <vector>

#include "pipeline/core/mesh.h"
#include "pipeline/core/scene.h"

namespace strandlab {

// The rigid head joint at a frame: world-from-head-space (identity at rest / without animation).
glm::mat4 head_joint(const MeshDesc& mesh, float frame);

// The mesh's vertex positions at a frame (rest positions if it has no animation): each vertex
// is moved by the joint rotation scaled by its weight (a slerp from identity), so vertices
// above blend.y move rigidly and the neck bends smoothly.
// Normals (if given) turn with their vertex.
std::vector<glm::vec3> animate_mesh(const MeshDesc& desc, const Mesh& rest, float frame,
                                    std::vector<glm::vec3>* normals = nullptr);

// The joint weight of a rest-pose vertex at height y.
float joint_weight(const MeshAnimation& a, float y);

}  // namespace strandlab
