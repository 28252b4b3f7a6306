// A triangle mesh (heads, bodies): the occluder and the background of the hair.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/math.h"

namespace strandlab {

struct Mesh {
    std::string name;
    std::string source;
    std::string format;                // "obj", "ply", "procedural"
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;    // per vertex, same count as positions (computed if absent)
    std::vector<uint32_t> indices;     // 3 per triangle

    size_t triangle_count() const { return indices.size() / 3; }
    Bounds bounds() const;
    // Throws strandlab::Error naming `where` on empty meshes, out-of-range indices, NaNs.
    void validate(const std::string& where) const;
    // Area-weighted vertex normals from the triangles.
    void compute_normals();
};

void transform_mesh(Mesh& m, const glm::mat4& xf);

}  // namespace strandlab
