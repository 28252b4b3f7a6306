// A groom: strands as polylines. Vertices of all strands are stored contiguously;
// strand s owns vertices [strand_offsets[s], strand_offsets[s+1]).
// The segment between vertex v and v+1 is identified by v (the GPU segment index);
// it exists iff v+1 belongs to the same strand.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/core/math.h"

namespace strandlab {

struct Groom {
    std::string name;
    std::string source;                   // file path or "procedural:<style>"
    std::string format;                   // "hair", "tfx4", "tfx2", "data", "procedural"
    std::vector<glm::vec3> positions;     // all vertices, strand after strand
    std::vector<uint32_t> strand_offsets; // strand_count()+1 entries, [0] == 0
    std::vector<float> thickness;         // optional per-vertex radius (scene units); empty = uniform
    bool guides = false;                  // true for TressFX guide strands (need followers)
    // Follower hints stated by a TressFX 2.0 text file (0 = not stated); informative only,
    // the scene's `followers` block decides what is generated.
    uint32_t follow_per_guide = 0;        // numFollowHairsPerGuideHair
    float follow_radius = 0;              // maxRadiusAroundGuideHair (file units)

    size_t strand_count() const { return strand_offsets.empty() ? 0 : strand_offsets.size() - 1; }
    size_t vertex_count() const { return positions.size(); }
    size_t segment_count() const { return vertex_count() - strand_count(); }
    uint32_t strand_size(size_t s) const { return strand_offsets[s + 1] - strand_offsets[s]; }
    // Vertex v's radius: its thickness, else the material's uniform radius.
    float radius(size_t v, float material_radius) const { return thickness.empty() ? material_radius : thickness[v]; }
    Bounds bounds() const;

    // Throws strandlab::Error (naming `where`) if the groom is not well formed:
    // no strands, a strand with fewer than 2 vertices, offsets out of order, non-finite data.
    void validate(const std::string& where) const;

    // Appends one strand.
    void add_strand(const std::vector<glm::vec3>& points);
};

// Applies scale then translation to every vertex (and scales thickness).
void transform_groom(Groom& g, const glm::mat4& m, float thickness_scale);

// Randomizes strand order deterministically (the LOD scheme takes a prefix of strands,
// so the order must be random; see the talk, "LOD").
void shuffle_strands(Groom& g, uint64_t seed);

}  // namespace strandlab
