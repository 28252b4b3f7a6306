// The Embree scene: the offset h across a round fibre, and the filter that keeps rays
// from re-hitting the strand they leave.
#include <gtest/gtest.h>

#include <cmath>

#include "methods/bake/baked_sh_bake.h"
#include "methods/reference/embree_scene.h"
#include "methods/reference/sampling.h"
#include "pipeline/core/error.h"

namespace strandlab {
namespace {

// A scene of straight strands (each given by two end points, split into `segments`),
// uniform radius r, in one groom per entry of `grooms`.
struct StrandSpec {
    glm::vec3 a, b;
};
void build(Scene& scene, SceneAssets& assets, const std::vector<std::vector<StrandSpec>>& grooms, float r,
           int segments = 2) {
    for (size_t gi = 0; gi < grooms.size(); ++gi) {
        GroomDesc desc;
        desc.name = "g" + std::to_string(gi);
        desc.material.radius = r;
        scene.grooms.push_back(desc);
        Groom g;
        g.name = desc.name;
        g.strand_offsets.push_back(0);
        for (const StrandSpec& s : grooms[gi]) {
            for (int i = 0; i <= segments; ++i) g.positions.push_back(glm::mix(s.a, s.b, float(i) / segments));
            g.strand_offsets.push_back(uint32_t(g.positions.size()));
        }
        assets.grooms.push_back(std::move(g));
    }
}

TEST(EmbreeScene, OffsetAcrossFibreFromPerpendicularRays) {
    const float r = 0.01f;
    Scene scene;
    SceneAssets assets;
    build(scene, assets, {{{{-1, 0, 0}, {1, 0, 0}}}}, r);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    // Looking down -z at a fibre along +x: z = +z, y = z cross x = +y, so h = y / r.
    for (float h = -0.95f; h <= 0.951f; h += 0.05f) {
        Hit hit = es.intersect({0.3f, h * r, 1.f}, {0, 0, -1});
        ASSERT_EQ(hit.kind, Hit::Kind::Hair) << "h " << h;
        EXPECT_NEAR(hit.h, h, 1e-3f) << "h " << h;
        EXPECT_NEAR(hit.t, 1.f - r * std::sqrt(1.f - h * h), 1e-4f);
        EXPECT_NEAR(glm::dot(hit.x, glm::vec3(1, 0, 0)), 1.f, 1e-5f);
        EXPECT_NEAR(glm::dot(hit.z, glm::vec3(0, 0, 1)), 1.f, 1e-5f);
        EXPECT_EQ(hit.strand, 0u);
    }
    // Just outside the tube: a miss.
    EXPECT_FALSE(es.intersect({0.3f, 1.02f * r, 1.f}, {0, 0, -1}).hit());
}

TEST(EmbreeScene, OffsetAcrossFibreFromOblique) {
    // Random fibre orientations and ray directions (not perpendicular to the fibre): a ray
    // whose projection onto the fibre's normal plane passes at signed distance h r from the
    // axis along y = z cross x must report h.
    const float r = 0.004f;
    Rng rng(7, 0, 1);
    for (int trial = 0; trial < 200; ++trial) {
        glm::vec3 t = sample_uniform_sphere(rng.uniform2());
        glm::vec3 wo = sample_uniform_sphere(rng.uniform2());
        if (std::abs(glm::dot(t, wo)) > 0.9f) continue;  // keep away from grazing along the fibre
        glm::vec3 c(0.2f, 1.5f, -0.1f);
        Scene scene;
        SceneAssets assets;
        build(scene, assets, {{{c - 0.5f * t, c + 0.5f * t}}}, r, 3);
        EmbreeScene es(scene, assets);
        enable_ftz_daz();
        glm::vec3 z = glm::normalize(wo - glm::dot(wo, t) * t);
        glm::vec3 y = glm::cross(z, t);
        float h = 1.9f * rng.uniform() - 0.95f;
        glm::vec3 along = (rng.uniform() - 0.5f) * 0.6f * t;  // anywhere along the fibre
        Hit hit = es.intersect(c + along + h * r * y + 0.5f * wo, -wo);
        ASSERT_EQ(hit.kind, Hit::Kind::Hair) << "trial " << trial;
        EXPECT_NEAR(hit.h, h, 1e-3f) << "trial " << trial;
        EXPECT_NEAR(std::abs(glm::dot(hit.x, t)), 1.f, 1e-4f);
        // The frame is orthonormal and right-handed, and wo has no y component in it.
        EXPECT_NEAR(glm::dot(glm::cross(hit.x, hit.y), hit.z), 1.f, 1e-4f);
        EXPECT_NEAR(glm::dot(wo, hit.y), 0.f, 1e-4f);
        EXPECT_GT(glm::dot(wo, hit.z), 0.f);
    }
}

TEST(EmbreeScene, RaysLeavingAStrandSkipIt) {
    // Strand 0 along x at the origin; strand 1 parallel, 3r behind it (at z = -3r).
    const float r = 0.01f;
    Scene scene;
    SceneAssets assets;
    build(scene, assets, {{{{-1, 0, 0}, {1, 0, 0}}, {{-1, 0, -3 * r}, {1, 0, -3 * r}}}}, r);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    const Hit top = es.intersect({0.1f, 0, 1}, {0, 0, -1});
    ASSERT_EQ(top.strand, 0u);
    const SkipStrand skip0 = top.skip();

    // Inward from the top surface: through strand 0 to strand 1's near side at z = -2r.
    Hit in = es.intersect(top.p, {0, 0, -1}, 0.f, INFINITY, skip0);
    ASSERT_EQ(in.kind, Hit::Kind::Hair);
    EXPECT_EQ(in.strand, 1u);
    EXPECT_NEAR(in.t, 3 * r, 1e-4f);
    // Without the filter the same ray hits strand 0 itself.
    EXPECT_EQ(es.intersect(top.p, {0, 0, -1}).strand, 0u);

    // Outward from the bottom surface: straight to strand 1 at distance r.
    Hit out = es.intersect({0.1f, 0, -r}, {0, 0, -1}, 0.f, INFINITY, skip0);
    ASSERT_EQ(out.kind, Hit::Kind::Hair);
    EXPECT_EQ(out.strand, 1u);
    EXPECT_NEAR(out.t, r, 1e-4f);
    EXPECT_TRUE(es.occluded({0.1f, 0, -r}, {0, 0, -1}, 0.f, INFINITY, skip0));

    // Rays from strand 0's surface in random directions never hit strand 0: each one hits
    // strand 1 exactly when its line passes within r of strand 1's axis, otherwise nothing.
    Rng rng(3, 0, 9);
    int hits1 = 0;
    for (int i = 0; i < 2000; ++i) {
        float phi = 2 * kPi * rng.uniform();
        glm::vec3 n(0, std::cos(phi), std::sin(phi));
        glm::vec3 o = glm::vec3(0.5f * (rng.uniform() - 0.5f), 0, 0) + r * n;
        glm::vec3 d = sample_uniform_sphere(rng.uniform2());
        if (std::abs(d.x) > 0.9f) continue;  // would run off the strands' ends
        // Closest approach (t >= 0) of the ray to strand 1's axis, in the y-z plane.
        glm::vec2 o2(o.y, o.z + 3 * r), d2(d.y, d.z);
        float t = std::max(0.f, -glm::dot(o2, d2) / glm::dot(d2, d2));
        float miss_by = glm::length(o2 + t * d2);
        if (std::abs(miss_by - r) < 0.01f * r) continue;  // too close to call
        Hit h = es.intersect(o, d, 0.f, INFINITY, skip0);
        bool blocked = es.occluded(o, d, 0.f, INFINITY, skip0);
        EXPECT_EQ(h.hit(), blocked);
        EXPECT_EQ(h.hit(), miss_by < r) << "ray " << i;
        if (!h.hit()) continue;
        EXPECT_EQ(h.strand, 1u) << "ray " << i << " re-hit its own strand";
        ++hits1;
    }
    EXPECT_GT(hits1, 20);  // some rays do reach the neighbour
}

TEST(EmbreeScene, HitsPastTheFirstStrandCarryTheirOwnSegment) {
    // Embree's primID counts segments, not vertices: with two segments per strand, strand k's
    // first segment is primID 2k but starts at vertex 3k. Hit::prim_id is the first vertex and
    // the BSDF frame's tangent comes from that segment; reading vertices[primID] instead gave
    // every strand past the first another strand's tangent (and the exact reference a wrong
    // chord, its per-vertex thickness the wrong vertex).
    const float r = 0.01f;
    Scene scene;
    SceneAssets assets;
    // Strand 0 along x, strands 1..3 along y, z and a diagonal, each away from the others.
    const std::vector<StrandSpec> strands = {
        {{-1, 0, 0}, {1, 0, 0}}, {{3, -1, 0}, {3, 1, 0}}, {{6, 0, -1}, {6, 0, 1}}, {{8, -1, -1}, {10, 1, 1}}};
    build(scene, assets, {strands}, r);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    for (uint32_t k = 0; k < strands.size(); ++k)
        for (float f : {0.25f, 0.75f}) {  // one hit on each of the strand's two segments
            const glm::vec3 axis = glm::normalize(strands[k].b - strands[k].a);
            const glm::vec3 target = glm::mix(strands[k].a, strands[k].b, f);
            // Towards the axis, perpendicular to it.
            glm::vec3 d = glm::normalize(glm::cross(axis, glm::vec3(0.3f, 0.5f, 0.8f)));
            Hit hit = es.intersect(target - 0.5f * d, d);
            ASSERT_EQ(hit.kind, Hit::Kind::Hair) << "strand " << k;
            EXPECT_EQ(hit.strand, k);
            EXPECT_EQ(hit.prim_id, 3 * k + (f < 0.5f ? 0u : 1u)) << "strand " << k;
            EXPECT_NEAR(std::abs(glm::dot(hit.x, axis)), 1.f, 1e-5f) << "strand " << k;
        }
}

// One strand of the given vertices and radius.
void build_strand(Scene& scene, SceneAssets& assets, const std::vector<glm::vec3>& vertices, float r) {
    GroomDesc desc;
    desc.name = "g";
    desc.material.radius = r;
    scene.grooms.push_back(desc);
    Groom g;
    g.name = desc.name;
    g.positions = vertices;
    g.strand_offsets = {0, uint32_t(vertices.size())};
    assets.grooms.push_back(std::move(g));
}

TEST(EmbreeScene, ShortSegmentsGetNoHitsBeyondTheirEnds) {
    // Embree 3.13's round-line intersector accepts cone hits down to y > -ulp, y in units of
    // length^2: a 1e-4 m root segment (L^2 = 1e-8) took hits on its cone continued 12 L
    // behind the root. A ray 5 L behind it, 50 fibre radii from the strand, must miss.
    const float r = 1e-5f, L = 1e-4f;
    Scene scene;
    SceneAssets assets;
    build_strand(scene, assets, {{0, 0, 0}, {0, L, 0}, {0, 0.5f, 0}}, r);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    EXPECT_FALSE(es.intersect({0, -5 * L, 1}, {0, 0, -1}).hit());
    EXPECT_FALSE(es.occluded({0, -5 * L, 1}, {0, 0, -1}));
    // The baked-sh bake's counting filter runs after the geometry's: no crossing either.
    enable_crossing_counts(es);
    EXPECT_EQ(count_crossings(es, {0, -5 * L, 1}, {0, 0, -1}, 0.f, {}).hair, 0u);
    EXPECT_EQ(count_crossings(es, {0, 0.5f * L, 1}, {0, 0, -1}, 0.f, {}).hair, 1u);
    // Through the short segment itself: a hit on its surface.
    Hit h = es.intersect({0, 0.5f * L, 1}, {0, 0, -1});
    ASSERT_EQ(h.kind, Hit::Kind::Hair);
    EXPECT_NEAR(h.t, 1.f - r, 1e-6f);
}

TEST(EmbreeScene, TinyCurveNormalsStillTellEntryFromExit) {
    // Embree's curve normal is unnormalized and shrinks with the segment (|Ng|^2 = 1e-32 on
    // a 1e-5 m segment of a 1e-6 m fibre): the exit must still face along the ray, not fall
    // back to facing it (which made the exact reference count every exit as an entry).
    const float r = 1e-6f;
    Scene scene;
    SceneAssets assets;
    build_strand(scene, assets, {{-0.25f, 0, 0}, {0, 0, 0}, {1e-5f, 0, 0}, {0.25f, 0, 0}}, r);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    const glm::vec3 o(5e-6f, 0.3f * r, 1.f), d(0, 0, -1);
    Hit in = es.intersect(o, d);
    ASSERT_EQ(in.kind, Hit::Kind::Hair);
    EXPECT_EQ(in.prim_id, 1u);
    EXPECT_LT(glm::dot(in.ng, d), 0.f);  // entering
    Hit out = es.intersect(o, d, std::nextafter(in.t, INFINITY));
    ASSERT_EQ(out.kind, Hit::Kind::Hair);
    EXPECT_GT(out.t, in.t);
    EXPECT_GT(glm::dot(out.ng, d), 0.f);  // leaving
}

TEST(EmbreeScene, TinySceneIntersectsLikeItsUnitCopy) {
    // A fibre of radius 0.01 along x and a perpendicular ray, at scale 1 and scaled by 1e-6.
    // At 1e-6 Embree alone reported one hit on the axis instead of the two surface hits;
    // traced at a power-of-two larger scale it matches the unit scene.
    for (float k : {1.f, 1e-6f}) {
        Scene scene;
        SceneAssets assets;
        build(scene, assets, {{{{-k, 0, 0}, {k, 0, 0}}}}, 0.01f * k, 4);
        EmbreeScene es(scene, assets);
        enable_ftz_daz();
        const float s = es.embree_scale();
        EXPECT_EQ(std::exp2(std::round(std::log2(s))), s) << "a power of two";
        EXPECT_EQ(s == 1.f, k == 1.f);
        const glm::vec3 o(0.3f * k, 0.004f * k, k), d(0, 0, -1);
        Hit in = es.intersect(o, d);
        ASSERT_EQ(in.kind, Hit::Kind::Hair) << "scale " << k;
        Hit out = es.intersect(o, d, std::nextafter(in.t, INFINITY));
        ASSERT_EQ(out.kind, Hit::Kind::Hair) << "scale " << k;
        const float dz = 0.01f * std::sqrt(1.f - 0.4f * 0.4f);  // half chord / radius 0.01
        EXPECT_NEAR(in.t / k, 1.f - dz, 1e-5f);
        EXPECT_NEAR(out.t / k, 1.f + dz, 1e-5f);
        EXPECT_NEAR(in.p.z / k, dz, 1e-5f);  // hit points come back in scene units
        EXPECT_LT(glm::dot(in.ng, d), 0.f);
        EXPECT_GT(glm::dot(out.ng, d), 0.f);
        EXPECT_NEAR(in.h, 0.4f, 2e-3f);
    }
}

TEST(EmbreeScene, SkipAppliesToOneGroomOnly) {
    // Two grooms with one strand each at the same place in the strand list (strand 0):
    // skipping groom 0's strand 0 must still hit groom 1's strand 0 behind it.
    const float r = 0.01f;
    Scene scene;
    SceneAssets assets;
    build(scene, assets, {{{{-1, 0, 0}, {1, 0, 0}}}, {{{-1, 0, -3 * r}, {1, 0, -3 * r}}}}, r);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    Hit top = es.intersect({0, 0, 1}, {0, 0, -1});
    ASSERT_EQ(top.index, 0u);
    Hit next = es.intersect(top.p, {0, 0, -1}, 0.f, INFINITY, top.skip());
    ASSERT_EQ(next.kind, Hit::Kind::Hair);
    EXPECT_EQ(next.index, 1u);
    EXPECT_EQ(next.strand, 0u);
    EXPECT_NEAR(next.t, 3 * r, 1e-4f);
}

TEST(EmbreeScene, MeshHitsFaceTheRay) {
    Scene scene;
    scene.meshes.push_back(MeshDesc{"quad"});
    SceneAssets assets;
    Mesh m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 0, 2, 3};
    assets.meshes.push_back(m);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    Hit front = es.intersect({0.2f, 0.1f, 2}, {0, 0, -1});
    ASSERT_EQ(front.kind, Hit::Kind::Mesh);
    EXPECT_NEAR(front.t, 2.f, 1e-5f);
    EXPECT_NEAR(front.z.z, 1.f, 1e-6f);
    EXPECT_NEAR(front.ng.z, 1.f, 1e-6f);
    Hit back = es.intersect({0.2f, 0.1f, -2}, {0, 0, 1});
    ASSERT_EQ(back.kind, Hit::Kind::Mesh);
    EXPECT_NEAR(back.z.z, -1.f, 1e-6f);
    EXPECT_NEAR(back.ng.z, -1.f, 1e-6f);
    EXPECT_EQ(back.skip().geom_id, kNoId);  // meshes skip nothing
}

TEST(EmbreeScene, BadAssetsThrowNamingTheScene) {
    Scene scene;
    scene.path = "bad.json";
    SceneAssets assets;
    build(scene, assets, {{{{-1, 0, 0}, {1, 0, 0}}}}, 0.01f);
    assets.grooms[0].positions[1].y = NAN;
    try {
        EmbreeScene es(scene, assets);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("bad.json", 0), 0u) << e.what();
    }
    SceneAssets none;
    EXPECT_THROW(EmbreeScene(scene, none), Error);  // assets do not match the scene
}

}  // namespace
}  // namespace strandlab
