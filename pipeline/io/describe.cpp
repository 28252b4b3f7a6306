#include "pipeline/io/describe.h"

#include <algorithm>

namespace strandlab {

namespace {
nlohmann::json describe_bounds(const Bounds& b) {
    if (b.empty()) return nullptr;
    return {{"lo", {b.lo.x, b.lo.y, b.lo.z}}, {"hi", {b.hi.x, b.hi.y, b.hi.z}}};
}
}  // namespace

nlohmann::json describe_groom(const Groom& g) {
    nlohmann::json j;
    j["kind"] = "groom";
    j["name"] = g.name;
    j["format"] = g.format;
    j["source"] = g.source;
    j["strands"] = g.strand_count();
    j["vertices"] = g.vertex_count();
    j["segments"] = g.strand_count() ? g.segment_count() : 0;
    j["guides"] = g.guides;
    uint32_t lo = 0, hi = 0;
    double mean = 0;
    if (g.strand_count() > 0) {
        lo = std::numeric_limits<uint32_t>::max();
        for (size_t s = 0; s < g.strand_count(); ++s) {
            lo = std::min(lo, g.strand_size(s));
            hi = std::max(hi, g.strand_size(s));
        }
        mean = double(g.vertex_count()) / double(g.strand_count());
    }
    j["vertices_per_strand"] = {{"min", lo}, {"max", hi}, {"mean", mean}};
    j["bounds"] = describe_bounds(g.bounds());
    j["thickness"] = !g.thickness.empty();
    if (!g.thickness.empty()) {
        const auto [a, b] = std::minmax_element(g.thickness.begin(), g.thickness.end());
        j["thickness_range"] = {*a, *b};
    }
    if (g.follow_per_guide > 0 || g.follow_radius > 0) {
        j["follow_per_guide"] = g.follow_per_guide;
        j["follow_radius"] = g.follow_radius;
    }
    return j;
}

nlohmann::json describe_mesh(const Mesh& m) {
    nlohmann::json j;
    j["kind"] = "mesh";
    j["name"] = m.name;
    j["format"] = m.format;
    j["source"] = m.source;
    j["triangles"] = m.triangle_count();
    j["vertices"] = m.positions.size();
    j["bounds"] = describe_bounds(m.bounds());
    return j;
}

}  // namespace strandlab
