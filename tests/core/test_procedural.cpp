// The procedural head, procedural grooms (head hair, fur, beard, eyebrows) and follower
// interpolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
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

// Mean turning between consecutive segments, in radians.
double mean_turn(const Groom& g) {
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
}

// The scalp styles' hairline (on_scalp in procedural_groom.cpp), in unit-sphere coordinates.
bool on_scalp(const glm::vec3& u) { return u.y > -0.15f + 0.35f * u.z; }

// Distance from p out to the skull along the ray from the head's centre: at least the
// distance to the skin along its normal.
float above_skin(const glm::vec3& p, const HeadShape& h) { return glm::length(p) * (1.f - 1.f / skull_f(p, h)); }

// The facial styles at their typical lengths: a 4 cm beard, 1 cm eyebrows.
ProceduralGroom beard(uint32_t strands = 1000, uint64_t seed = 7) { return spec("beard", strands, 12, 0.04f, seed); }
ProceduralGroom eyebrows(uint32_t strands = 1000, uint64_t seed = 7, float length = 0.01f) {
    return spec("eyebrows", strands, 4, length, seed);
}

// FNV-1a over the bits of every position.
uint64_t checksum(const Groom& g) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (const glm::vec3& p : g.positions)
        for (int k = 0; k < 3; ++k) {
            uint32_t bits;
            std::memcpy(&bits, &p[k], 4);
            for (int i = 0; i < 4; ++i) h = (h ^ ((bits >> (8 * i)) & 0xffu)) * 0x100000001b3ull;
        }
    return h;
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
    for (const char* style : {"straight", "wavy", "curly", "fur", "beard", "eyebrows"}) {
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
    try {
        make_procedural_groom(spec("dreadlocks"));
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("(known: straight, wavy, curly, fur, beard, eyebrows)"), std::string::npos)
            << e.what();
    }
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
    for (auto [style, length] : {std::pair{"straight", 0.22f}, {"wavy", 0.22f}, {"curly", 0.22f}, {"fur", 0.015f},
                                 {"beard", 0.04f}, {"eyebrows", 0.01f}}) {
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

TEST(ProceduralGroom, HeadHairStylesUnchanged) {
    // The scalp styles' output, pinned before the beard and eyebrows were added (on main at
    // 966f248): scenes, baked files and cached references depend on it bit for bit. The
    // first is the straight style the brief pins, 3,000 strands (several threads) the second.
    // A compiler that contracts to FMA or another libm could change bits: then re-pin on main.
    struct Pin {
        const char* style;
        uint64_t small, large;
    };
    for (const Pin& pin : {Pin{"straight", 0x5916d840dce8d5e1ull, 0x9b9c09685c04307full},
                           Pin{"wavy", 0xdce0687267ad8342ull, 0x308b49e8d9f0a8d3ull},
                           Pin{"curly", 0xeffffbe90d2f8b97ull, 0x55db7bd974cb95a1ull},
                           Pin{"fur", 0xc2808ef69f3e7088ull, 0x5064280dd5f43741ull}}) {
        EXPECT_EQ(checksum(make_procedural_groom(spec(pin.style, 300, 12, 0.18f, 3))), pin.small) << pin.style;
        EXPECT_EQ(checksum(make_procedural_groom(spec(pin.style, 3000, 24, 0.3f, 11))), pin.large) << pin.style;
    }
}

TEST(ProceduralGroom, FacialRootsWhereTheyBelong) {
    HeadShape h;
    Groom b = make_procedural_groom(beard(1500));
    Groom e = make_procedural_groom(eyebrows(1500));
    float beard_top = -1.f, brow_bottom = 1.f;
    for (size_t s = 0; s < b.strand_count(); ++s) {
        glm::vec3 root = b.positions[b.strand_offsets[s]], u = root / h.radii;
        ASSERT_NEAR(skull_f(root, h), 1.f, 1e-4f) << "beard root off the skull";
        ASSERT_FALSE(on_scalp(u)) << "beard root on the scalp";
        ASSERT_GT(u.z, 0.2f) << "beard root not on the face";
        ASSERT_LT(u.y, -0.2f) << "beard root above the cheeks";
        ASSERT_GT(std::hypot(root.x, root.z), h.neck_radius) << "beard root inside the neck";
        beard_top = std::max(beard_top, root.y);
    }
    // Two arcs, mirrored: per side the count, mean position and the arch (the middle of the
    // brow higher than its ends).
    struct Side {
        int n = 0;
        glm::dvec3 sum{0.0};
        double y_end = 0.0, y_mid = 0.0;
        int n_end = 0, n_mid = 0;
    } side[2];
    for (size_t s = 0; s < e.strand_count(); ++s) {
        glm::vec3 root = e.positions[e.strand_offsets[s]], u = root / h.radii;
        ASSERT_NEAR(skull_f(root, h), 1.f, 1e-4f) << "eyebrow root off the skull";
        ASSERT_FALSE(on_scalp(u)) << "eyebrow root on the scalp";
        ASSERT_GT(u.z, 0.85f) << "eyebrow root not on the front";
        ASSERT_GE(std::abs(u.x), 0.12f);
        ASSERT_LE(std::abs(u.x), 0.5f);
        // A thin band: 1.2 cm from its lowest to its highest root, the arch included.
        ASSERT_GE(u.y, 0.f);
        ASSERT_LE(u.y, 0.12f);
        brow_bottom = std::min(brow_bottom, root.y);
        Side& sd = side[u.x > 0.f];
        sd.n++;
        sd.sum += glm::dvec3(std::abs(root.x), root.y, root.z);
        float t = (std::abs(u.x) - 0.12f) / 0.38f;
        if (t < 0.15f || t > 0.9f) sd.y_end += root.y, sd.n_end++;
        if (t > 0.45f && t < 0.75f) sd.y_mid += root.y, sd.n_mid++;
    }
    // The eyes lie between the brows and the beard.
    EXPECT_LT(beard_top, brow_bottom - 0.015f);
    EXPECT_NEAR(side[0].n, side[1].n, 0.15 * e.strand_count()) << "one brow thinner than the other";
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(side[0].sum[k] / side[0].n, side[1].sum[k] / side[1].n, 0.001) << "brows not mirrored, axis " << k;
    for (const Side& sd : side) EXPECT_GT(sd.y_mid / sd.n_mid, sd.y_end / sd.n_end + 0.002) << "brow not arched";
}

TEST(ProceduralGroom, FacialStrandsOutsideTheHead) {
    HeadShape h;
    for (const ProceduralGroom& p : {beard(), eyebrows(), eyebrows(1000, 7, 0.04f)}) {
        Groom g = make_procedural_groom(p);
        for (size_t s = 0; s < g.strand_count(); ++s)
            for (uint32_t v = g.strand_offsets[s]; v < g.strand_offsets[s + 1]; ++v) {
                const glm::vec3& q = g.positions[v];
                ASSERT_TRUE(finite(q));
                ASSERT_GE(skull_f(q, h), 1.f - 1e-4f) << p.style << ": strand " << s << " inside the skull";
                if (q.y < 0.f && q.y > -h.radii.y - h.neck_length) {
                    ASSERT_GT(std::hypot(q.x, q.z), h.neck_radius - 1e-4f) << p.style << ": inside the neck";
                }
            }
    }
}

TEST(ProceduralGroom, FacialStylesHaveTheirShape) {
    HeadShape h;
    // Eyebrows lie on the skin (within 3 mm at their typical 1 cm, and within 5 mm even at
    // 4 cm: they follow the brow's curve, where a straight strand would end 1.2 cm off it)
    // and point away from the centre line and a little up.
    for (float length : {0.01f, 0.04f}) {
        Groom e = make_procedural_groom(eyebrows(1000, 7, length));
        double out = 0.0, up = 0.0;
        for (size_t s = 0; s < e.strand_count(); ++s) {
            const uint32_t b = e.strand_offsets[s], end = e.strand_offsets[s + 1];
            for (uint32_t v = b; v < end; ++v)
                ASSERT_LT(above_skin(e.positions[v], h), length < 0.02f ? 0.003f : 0.005f) << "eyebrow off the skin";
            glm::vec3 d = (e.positions[end - 1] - e.positions[b]) / strand_length(e, s);
            out += e.positions[b].x < 0.f ? -d.x : d.x;
            up += d.y;
        }
        EXPECT_GT(out / double(e.strand_count()), 0.6) << "eyebrows not pointing outward";
        EXPECT_GT(up / double(e.strand_count()), 0.1) << "eyebrows not pointing up";
        EXPECT_LT(up / double(e.strand_count()), 0.6) << "eyebrows pointing steeply up";
    }

    // The beard falls down the face, near the skin above the chin, a little forward below it.
    Groom b = make_procedural_groom(beard(1000));
    double down = 0.0, near_n = 0.0, near_dist = 0.0, chin_n = 0.0, chin_fwd = 0.0;
    for (size_t s = 0; s < b.strand_count(); ++s) {
        const uint32_t first = b.strand_offsets[s], last = b.strand_offsets[s + 1] - 1;
        glm::vec3 root = b.positions[first], u = root / h.radii, tip = b.positions[last];
        down += (root.y - tip.y) / strand_length(b, s);
        if (u.y > -0.5f) near_dist += above_skin(b.positions[(first + last) / 2], h), near_n++;
        if (u.y < -0.65f && std::abs(u.x) < 0.3f) chin_fwd += tip.z > root.z, chin_n++;
    }
    EXPECT_GT(down / double(b.strand_count()), 0.5) << "the beard does not fall";
    ASSERT_GT(near_n, 100.0);
    EXPECT_LT(near_dist / near_n, 0.01) << "the beard stands off the cheeks";
    ASSERT_GT(chin_n, 50.0);
    EXPECT_GT(chin_fwd / chin_n, 0.6) << "the beard does not go forward at the chin";
    // Short curls: at the same length and resolution it turns far more than fur does.
    Groom curls = make_procedural_groom(spec("beard", 300, 32, 0.04f));
    Groom fur = make_procedural_groom(spec("fur", 300, 32, 0.04f));
    EXPECT_GT(mean_turn(curls), 2.0 * mean_turn(fur));
}
