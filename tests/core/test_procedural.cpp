// The procedural head, procedural grooms and follower interpolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"

using namespace strandlab;

namespace {

float skull_f(const glm::vec3& p, const HeadShape& h) { return glm::length(p / h.radii); }

ProceduralGroom spec(const std::string& style, uint32_t strands = 600, uint32_t segments = 24, float length = 0.22f,
                     uint64_t seed = 7) {
    ProceduralGroom p;
    p.style = style;
    p.strands = strands;
    p.segments = segments;
    p.length = length;
    p.seed = seed;
    return p;
}

float strand_length(const Groom& g, size_t s) {
    float len = 0.f;
    for (uint32_t v = g.strand_offsets[s] + 1; v < g.strand_offsets[s + 1]; ++v)
        len += glm::length(g.positions[v] - g.positions[v - 1]);
    return len;
}

}  // namespace

TEST(ProceduralHead, ClosedOrientedAndOutwardFacing) {
    HeadShape h;
    Mesh m = make_procedural_head(h);
    m.validate("procedural head");
    EXPECT_GT(m.triangle_count(), 2000u);
    EXPECT_LT(m.triangle_count(), 20000u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (const auto& p : m.positions) ASSERT_TRUE(finite(p));

    // Closed and consistently oriented: every directed edge appears once, its reverse once.
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    double volume = 0.0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        uint32_t i[3] = {m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]};
        ASSERT_TRUE(i[0] != i[1] && i[1] != i[2] && i[0] != i[2]) << "degenerate triangle " << t;
        for (int k = 0; k < 3; ++k) edges[{i[k], i[(k + 1) % 3]}]++;
        glm::vec3 a = m.positions[i[0]], b = m.positions[i[1]], c = m.positions[i[2]];
        glm::vec3 fn = glm::cross(b - a, c - a);
        ASSERT_GT(glm::length(fn), 0.f) << "zero-area triangle " << t;
        volume += glm::dot(a, glm::cross(b, c)) / 6.0;
        // Vertex normals agree with the face's orientation.
        for (int k = 0; k < 3; ++k) EXPECT_GT(glm::dot(m.normals[i[k]], fn), 0.f) << "triangle " << t;
    }
    for (const auto& [e, n] : edges) {
        ASSERT_EQ(n, 1) << "edge used twice in one direction";
        ASSERT_EQ(edges.count({e.second, e.first}), 1u) << "open edge";
    }
    // Positive volume (outward orientation), close to skull + neck cylinder below it.
    const float pi = 3.14159265f;
    double skull = 4.0 / 3.0 * pi * h.radii.x * h.radii.y * h.radii.z;
    EXPECT_GT(volume, 0.9 * skull);
    EXPECT_LT(volume, skull + pi * h.neck_radius * h.neck_radius * (h.neck_length + h.radii.y));
    Bounds b = m.bounds();
    EXPECT_NEAR(b.hi.y, h.radii.y, 1e-6f);
    EXPECT_NEAR(b.lo.y, -h.radii.y - h.neck_length, 1e-6f);
    EXPECT_NEAR(b.hi.z, h.radii.z, 1e-3f);
    EXPECT_THROW(make_procedural_head(h, 2, 64), Error);
}

TEST(ProceduralGroom, CountsAndDeterminism) {
    for (const char* style : {"straight", "wavy", "curly", "fur"}) {
        Groom a = make_procedural_groom(spec(style, 300, 20));
        Groom b = make_procedural_groom(spec(style, 300, 20));
        Groom c = make_procedural_groom(spec(style, 300, 20, 0.22f, 8));
        EXPECT_EQ(a.strand_count(), 300u) << style;
        EXPECT_EQ(a.vertex_count(), 300u * 21u) << style;
        EXPECT_FALSE(a.guides);
        EXPECT_EQ(a.positions, b.positions) << style << ": same seed, same groom";
        EXPECT_NE(a.positions, c.positions) << style << ": another seed, another groom";
        a.validate(style);
    }
    Groom one = make_procedural_groom(spec("straight", 1, 1));
    EXPECT_EQ(one.strand_count(), 1u);
    EXPECT_EQ(one.vertex_count(), 2u);
    EXPECT_THROW(make_procedural_groom(spec("dreadlocks")), Error);
    EXPECT_THROW(make_procedural_groom(spec("straight", 0)), Error);
    EXPECT_THROW(make_procedural_groom(spec("straight", 10, 0)), Error);
    EXPECT_THROW(make_procedural_groom(spec("straight", 10, 256)), Error);
    EXPECT_THROW(make_procedural_groom(spec("straight", 10, 8, 0.f)), Error);
}

TEST(ProceduralGroom, RootsOnScalpAndStrandsOutsideTheHead) {
    HeadShape h;
    for (const char* style : {"straight", "wavy", "curly", "fur"}) {
        float length = std::string(style) == "fur" ? 0.015f : 0.22f;
        Groom g = make_procedural_groom(spec(style, 800, 32, length));
        size_t face = 0;
        for (size_t s = 0; s < g.strand_count(); ++s) {
            const uint32_t b = g.strand_offsets[s], e = g.strand_offsets[s + 1];
            glm::vec3 root = g.positions[b];
            ASSERT_NEAR(skull_f(root, h), 1.f, 1e-4f) << style << ": root off the skull";
            glm::vec3 u = root / h.radii;
            // The face stays bare: no root below the forehead line; the nape line is lower.
            ASSERT_FALSE(u.z > 0.9f && u.y < 0.15f) << style << ": root on the face";
            ASSERT_GT(u.y, -0.55f) << style << ": root below the nape";
            float arc = 0.f;
            for (uint32_t v = b + 1; v < e; ++v) {
                const glm::vec3& p = g.positions[v];
                ASSERT_TRUE(finite(p));
                arc += glm::length(p - g.positions[v - 1]);
                // Clear of the skull everywhere, by about a millimetre once off the root.
                ASSERT_GT(skull_f(p, h), arc < 0.01f ? 1.0005f : 1.01f)
                    << style << ": strand " << s << " vertex " << v - b << " inside the skull";
                if (p.y < -0.5f * h.radii.y && p.y > -h.radii.y - h.neck_length) {
                    ASSERT_GT(std::hypot(p.x, p.z), h.neck_radius) << style << ": inside the neck";
                }
                // Hair in front of the face (eyes to chin) would hide it.
                if (p.z > 0.7f * h.radii.z && std::abs(p.x) < 0.5f * h.radii.x && p.y < 0.f) ++face;
            }
        }
        EXPECT_LT(face, g.vertex_count() / 200) << style << ": hair falls over the face";
    }
}

TEST(ProceduralGroom, EqualSegmentsSummingToTheLength) {
    for (const char* style : {"straight", "wavy", "curly", "fur"}) {
        float length = std::string(style) == "fur" ? 0.015f : 0.22f;
        Groom g = make_procedural_groom(spec(style, 300, 32, length));
        float lo = 1e9f, hi = 0.f;
        for (size_t s = 0; s < g.strand_count(); ++s) {
            float total = strand_length(g, s);
            // Per-strand jitter of +-10%.
            ASSERT_GT(total, 0.89f * length) << style;
            ASSERT_LT(total, 1.11f * length) << style;
            lo = std::min(lo, total);
            hi = std::max(hi, total);
            for (uint32_t v = g.strand_offsets[s] + 1; v < g.strand_offsets[s + 1]; ++v) {
                float seg = glm::length(g.positions[v] - g.positions[v - 1]);
                ASSERT_NEAR(seg, total / 32.f, 0.01f * total / 32.f) << style << ": unequal segments";
            }
        }
        EXPECT_GT(hi - lo, 0.1f * length) << style << ": lengths are not jittered";
    }
}

TEST(ProceduralGroom, StylesHaveTheirShape) {
    HeadShape h;
    auto mean_reach = [](const Groom& g) {  // root-to-tip distance over length
        double sum = 0.0;
        for (size_t s = 0; s < g.strand_count(); ++s)
            sum += glm::length(g.positions[g.strand_offsets[s + 1] - 1] - g.positions[g.strand_offsets[s]]) /
                   strand_length(g, s);
        return sum / double(g.strand_count());
    };
    // Mean turning between consecutive segments, in radians.
    auto mean_turn = [](const Groom& g) {
        double sum = 0.0;
        size_t n = 0;
        for (size_t s = 0; s < g.strand_count(); ++s)
            for (uint32_t v = g.strand_offsets[s] + 2; v < g.strand_offsets[s + 1]; ++v) {
                glm::vec3 a = glm::normalize(g.positions[v - 1] - g.positions[v - 2]);
                glm::vec3 b = glm::normalize(g.positions[v] - g.positions[v - 1]);
                sum += std::acos(std::clamp(glm::dot(a, b), -1.f, 1.f));
                ++n;
            }
        return sum / double(n);
    };
    Groom straight = make_procedural_groom(spec("straight", 300, 64));
    Groom wavy = make_procedural_groom(spec("wavy", 300, 64));
    Groom curly = make_procedural_groom(spec("curly", 300, 64, 0.22f));
    EXPECT_GT(mean_turn(wavy), 1.5 * mean_turn(straight));
    EXPECT_GT(mean_turn(curly), 1.5 * mean_turn(wavy));
    EXPECT_LT(mean_reach(curly), mean_reach(straight) - 0.1);
    // Long hair ends below where it starts (gravity).
    double down = 0.0;
    for (size_t s = 0; s < straight.strand_count(); ++s)
        down += straight.positions[straight.strand_offsets[s]].y - straight.positions[straight.strand_offsets[s + 1] - 1].y;
    EXPECT_GT(down / double(straight.strand_count()), 0.08);
    // Fur stands out along the normal.
    Groom fur = make_procedural_groom(spec("fur", 300, 8, 0.015f));
    double along = 0.0;
    for (size_t s = 0; s < fur.strand_count(); ++s) {
        glm::vec3 root = fur.positions[fur.strand_offsets[s]];
        glm::vec3 n = glm::normalize(root / (h.radii * h.radii));
        glm::vec3 tip = fur.positions[fur.strand_offsets[s + 1] - 1];
        along += glm::dot(tip - root, n) / strand_length(fur, s);
    }
    EXPECT_GT(along / double(fur.strand_count()), 0.6);
}

TEST(ProceduralGroom, StrandOrderIsShuffled) {
    // A prefix of the strands (LOD) must cover the whole scalp, not one patch of it.
    Groom g = make_procedural_groom(spec("straight", 2000, 4));
    Bounds all, prefix;
    for (size_t s = 0; s < g.strand_count(); ++s) {
        all.add(g.positions[g.strand_offsets[s]]);
        if (s < 100) prefix.add(g.positions[g.strand_offsets[s]]);
    }
    for (int k = 0; k < 3; ++k) EXPECT_GT(prefix.extent()[k], 0.8f * all.extent()[k]);
}

TEST(Followers, CountsRadiusAndGuidesKept) {
    Groom guides = make_procedural_groom(spec("wavy", 40, 16));
    guides.guides = true;
    guides.thickness.assign(guides.vertex_count(), 5e-5f);
    Followers f;
    f.per_guide = 9;
    f.radius = 0.006f;
    f.seed = 5;
    Groom g = make_followers(guides, f);
    ASSERT_EQ(g.strand_count(), 40u * 10u);
    EXPECT_EQ(g.vertex_count(), guides.vertex_count() * 10u);
    EXPECT_FALSE(g.guides);
    ASSERT_EQ(g.thickness.size(), g.vertex_count());
    g.validate("followers");
    double tip_offset = 0.0;
    for (size_t s = 0; s < guides.strand_count(); ++s) {
        const uint32_t n = guides.strand_size(s);
        const glm::vec3* gv = &guides.positions[guides.strand_offsets[s]];
        for (size_t k = 0; k <= f.per_guide; ++k) {
            const size_t fs = s * (f.per_guide + 1) + k;
            ASSERT_EQ(g.strand_size(fs), n);
            const glm::vec3* fv = &g.positions[g.strand_offsets[fs]];
            for (uint32_t i = 0; i < n; ++i) {
                float d = glm::length(fv[i] - gv[i]);
                if (k == 0) {
                    ASSERT_EQ(d, 0.f) << "the guide is kept";
                }
                ASSERT_LE(d, f.radius * 1.0001f);
                if (i == 0) {
                    ASSERT_LE(d, 0.3f * f.radius * 1.0001f) << "roots stay close to the guide";
                }
            }
            // The offset is perpendicular to the root segment.
            glm::vec3 t = glm::normalize(gv[1] - gv[0]);
            EXPECT_NEAR(glm::dot(fv[0] - gv[0], t), 0.f, 1e-6f);
            if (k > 0) tip_offset += glm::length(fv[n - 1] - gv[n - 1]);
        }
    }
    // Uniform in the disc: the mean distance is 2/3 of the radius.
    EXPECT_NEAR(tip_offset / (40.0 * 9.0), 2.0 / 3.0 * f.radius, 0.1 * f.radius);

    Groom again = make_followers(guides, f);
    EXPECT_EQ(again.positions, g.positions);
    f.seed = 6;
    EXPECT_NE(make_followers(guides, f).positions, g.positions);
    f.per_guide = 0;
    Groom same = make_followers(guides, f);
    EXPECT_EQ(same.positions, guides.positions);
    EXPECT_FALSE(same.guides);
}
