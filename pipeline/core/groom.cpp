#include "pipeline/core/groom.h"

#include <cmath>
#include <random>

#include "pipeline/core/error.h"

namespace strandlab {

Bounds Groom::bounds() const {
    Bounds b;
    for (const glm::vec3& p : positions) b.add(p);
    return b;
}

void Groom::validate(const std::string& where) const {
    if (strand_offsets.size() < 2) fail_file(where, "groom has no strands");
    if (strand_offsets.front() != 0)
        fail_file(where, "strand offsets are inconsistent: the first offset is {}, not 0", strand_offsets.front());
    if (strand_offsets.back() != positions.size())
        fail_file(where, "strand offsets are inconsistent: they end at {} but there are {} vertices",
                  strand_offsets.back(), positions.size());
    for (size_t s = 0; s + 1 < strand_offsets.size(); ++s) {
        if (strand_offsets[s + 1] < strand_offsets[s])
            fail_file(where, "strand offsets are inconsistent: offset {} decreases", s + 1);
        const uint32_t n = strand_offsets[s + 1] - strand_offsets[s];
        if (n < 2) fail_file(where, "strand {} has {} vertex(es); a strand needs at least 2", s, n);
    }
    for (size_t v = 0; v < positions.size(); ++v)
        if (!finite(positions[v])) fail_file(where, "vertex {} has a non-finite position", v);
    if (!thickness.empty()) {
        if (thickness.size() != positions.size())
            fail_file(where, "thickness has {} entries for {} vertices", thickness.size(), positions.size());
        for (size_t v = 0; v < thickness.size(); ++v) {
            if (!std::isfinite(thickness[v])) fail_file(where, "vertex {} has a non-finite thickness", v);
            if (thickness[v] < 0) fail_file(where, "vertex {} has a negative thickness ({})", v, thickness[v]);
        }
    }
}

void Groom::add_strand(const std::vector<glm::vec3>& points) {
    if (strand_offsets.empty()) strand_offsets.push_back(0);
    positions.insert(positions.end(), points.begin(), points.end());
    strand_offsets.push_back(static_cast<uint32_t>(positions.size()));
}

void transform_groom(Groom& g, const glm::mat4& m, float thickness_scale) {
    for (glm::vec3& p : g.positions) p = glm::vec3(m * glm::vec4(p, 1.0f));
    for (float& t : g.thickness) t *= thickness_scale;
}

namespace {
// Uniform integer in [0, n] by rejection, so the permutation is the same on every standard
// library (std::uniform_int_distribution's algorithm is implementation-defined).
uint64_t uniform_index(std::mt19937_64& rng, uint64_t n) {
    const uint64_t range = n + 1;
    if (range == 0) return rng();
    const uint64_t limit = std::numeric_limits<uint64_t>::max() - std::numeric_limits<uint64_t>::max() % range;
    uint64_t x;
    do x = rng();
    while (x >= limit);
    return x % range;
}
}  // namespace

void shuffle_strands(Groom& g, uint64_t seed) {
    const size_t n = g.strand_count();
    if (n < 2) return;
    std::vector<uint32_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = static_cast<uint32_t>(i);
    std::mt19937_64 rng(seed);
    for (size_t i = n - 1; i > 0; --i) std::swap(order[i], order[uniform_index(rng, i)]);  // Fisher-Yates

    const bool has_thickness = !g.thickness.empty();
    std::vector<glm::vec3> positions;
    std::vector<float> thickness;
    std::vector<uint32_t> offsets{0};
    positions.reserve(g.positions.size());
    thickness.reserve(g.thickness.size());
    offsets.reserve(n + 1);
    for (uint32_t s : order) {
        const uint32_t a = g.strand_offsets[s], b = g.strand_offsets[s + 1];
        positions.insert(positions.end(), g.positions.begin() + a, g.positions.begin() + b);
        if (has_thickness) thickness.insert(thickness.end(), g.thickness.begin() + a, g.thickness.begin() + b);
        offsets.push_back(static_cast<uint32_t>(positions.size()));
    }
    g.positions = std::move(positions);
    g.thickness = std::move(thickness);
    g.strand_offsets = std::move(offsets);
}

}  // namespace strandlab
