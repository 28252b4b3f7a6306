#include "pipeline/core/animation.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace strandlab {

namespace {
glm::quat joint_rotation(const MeshAnimation& a, float frame) {
    glm::vec3 r = glm::radians(a.rotate_deg.at(frame));
    // Same convention as Transform::matrix(): X first, then Y, then Z.
    return glm::angleAxis(r.z, glm::vec3(0, 0, 1)) * glm::angleAxis(r.y, glm::vec3(0, 1, 0)) *
           glm::angleAxis(r.x, glm::vec3(1, 0, 0));
}
}  // namespace

float joint_weight(const MeshAnimation& a, float y) {
    if (a.blend.y <= a.blend.x) return y >= a.blend.x ? 1.f : 0.f;
    float t = glm::clamp((y - a.blend.x) / (a.blend.y - a.blend.x), 0.f, 1.f);
    return t * t * (3.f - 2.f * t);  // smoothstep: no kink where the bend starts or ends
}

glm::mat4 head_joint(const MeshDesc& mesh, float frame) {
    if (!mesh.animation) return glm::mat4(1.f);
    const MeshAnimation& a = *mesh.animation;
    glm::mat4 r = glm::mat4_cast(joint_rotation(a, frame));
    return glm::translate(glm::mat4(1.f), a.pivot) * r * glm::translate(glm::mat4(1.f), -a.pivot);
}

std::vector<glm::vec3> animate_mesh(const MeshDesc& desc, const Mesh& rest, float frame,
                                    std::vector<glm::vec3>* normals) {
    if (normals) *normals = rest.normals;
    if (!desc.animation) return rest.positions;
    const MeshAnimation& a = *desc.animation;
    glm::quat q = joint_rotation(a, frame), id(1.f, 0.f, 0.f, 0.f);
    std::vector<glm::vec3> out(rest.positions.size());
    for (size_t i = 0; i < out.size(); ++i) {
        const glm::vec3& p = rest.positions[i];
        float w = joint_weight(a, p.y);
        glm::quat qw = w >= 1.f ? q : glm::slerp(id, q, w);
        out[i] = a.pivot + qw * (p - a.pivot);
        if (normals && i < normals->size()) (*normals)[i] = qw * rest.normals[i];
    }
    return out;
}

}  // namespace strandlab
