// Loading a scene's assets, and the shipped scenes: counts, placement, camera framing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"
#include "pipeline/io/groom_io.h"

using namespace strandlab;

namespace {

std::filesystem::path scene_file(const std::string& name) {
    return std::filesystem::path(STRANDLAB_SOURCE_DIR) / "experiments" / "scenes" / (name + ".json");
}

// Fraction of points inside the view (in front of the camera, |ndc.xy| <= 1), and the
// NDC height they span.
struct Framing {
    double inside = 0.0;
    float ndc_height = 0.f;
};
Framing framing(const Scene& s, const std::vector<glm::vec3>& points) {
    CameraMatrices cm = camera_matrices(s, 0.f);
    size_t in = 0;
    float lo = 1e9f, hi = -1e9f;
    for (const glm::vec3& p : points) {
        glm::vec4 c = cm.view_proj * glm::vec4(p, 1.f);
        if (c.w <= 0.f) continue;
        glm::vec3 n = glm::vec3(c) / c.w;
        if (std::abs(n.x) <= 1.f && std::abs(n.y) <= 1.f && n.z >= 0.f && n.z <= 1.f) ++in;
        lo = std::min(lo, n.y);
        hi = std::max(hi, n.y);
    }
    return {double(in) / double(points.size()), hi - lo};
}

}  // namespace

TEST(Assets, SmallScene) {
    Scene s = load_scene(scene_file("small"));
    EXPECT_EQ(s.resolution, glm::ivec2(256, 256));
    SceneAssets a = load_assets(s);
    ASSERT_EQ(a.meshes.size(), 1u);
    ASSERT_EQ(a.grooms.size(), 1u);
    EXPECT_EQ(a.grooms[0].name, "hair");
    EXPECT_EQ(a.grooms[0].strand_count(), 2048u);
    EXPECT_EQ(a.grooms[0].vertex_count(), 2048u * 17u);
    // World space: the head sits at its translate, the hair on it and outside it.
    HeadShape h;
    glm::vec3 centre = s.meshes[0].transform.translate;
    EXPECT_NEAR(a.meshes[0].bounds().hi.y, centre.y + h.radii.y, 1e-5f);
    for (size_t v = 0; v < a.grooms[0].vertex_count(); ++v)
        ASSERT_GT(glm::length((a.grooms[0].positions[v] - centre) / h.radii), 0.999f);
}

TEST(Assets, ProceduralGroomFollowsItsHeadAndItsOwnTransform) {
    nlohmann::json doc = nlohmann::json::parse(R"({
      "meshes": [{"name": "head", "procedural": "head", "transform": {"translate": [1, 2, 3], "scale": 2}}],
      "grooms": [{"name": "a", "attach_to": "head", "procedural": {"strands": 50, "segments": 4, "seed": 9},
                  "transform": {"translate": [0, 0.1, 0]}},
                 {"name": "b", "procedural": {"strands": 50, "segments": 4, "seed": 9}}]})");
    SceneAssets a = load_assets(parse_scene(doc, "mem/test.json"));
    ProceduralGroom p;
    p.strands = 50;
    p.segments = 4;
    p.seed = 9;
    Groom local = make_procedural_groom(p);
    Bounds lb = local.bounds(), ab = a.grooms[0].bounds(), bb = a.grooms[1].bounds();
    // world = head (scale 2, translate) * own (translate 0.1) * head space
    glm::vec3 expect_lo = glm::vec3(1, 2, 3) + 2.f * (lb.lo + glm::vec3(0, 0.1f, 0));
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(ab.lo[k], expect_lo[k], 1e-5f);
        EXPECT_NEAR(ab.extent()[k], 2.f * lb.extent()[k], 1e-5f);
        EXPECT_NEAR(bb.lo[k], lb.lo[k], 1e-6f);  // not attached: head space
    }
}

TEST(Assets, ProceduralGroomsTakeFollowersToo) {
    nlohmann::json doc = nlohmann::json::parse(R"({
      "grooms": [{"procedural": {"strands": 50, "segments": 4}, "followers": {"per_guide": 2, "radius": 0.003}}]})");
    SceneAssets a = load_assets(parse_scene(doc, "mem/test.json"));
    EXPECT_EQ(a.grooms[0].strand_count(), 150u);
    EXPECT_EQ(a.grooms[0].vertex_count(), 150u * 5u);
}

TEST(Assets, MissingFilesNameTheSceneKey) {
    nlohmann::json doc = nlohmann::json::parse(R"({"grooms": [{"file": "no_such_groom.tfx"}]})");
    try {
        load_assets(parse_scene(doc, "mem/test.json"));
        FAIL() << "a missing groom file must throw";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_EQ(m.rfind("mem/test.json: grooms[0].file", 0), 0u) << m;
    }
    doc = nlohmann::json::parse(R"({"meshes": [{"file": "no_such_head.obj"}]})");
    EXPECT_THROW(load_assets(parse_scene(doc, "mem/test.json")), Error);
}

TEST(Assets, SintelScene) {
    Scene s = load_scene(scene_file("sintel"));
    SceneAssets a = load_assets(s);
    ASSERT_EQ(a.grooms.size(), 1u);
    ASSERT_EQ(a.meshes.size(), 1u);
    const Groom& g = a.grooms[0];
    EXPECT_EQ(g.strand_count(), 228u * 65u);
    EXPECT_EQ(g.vertex_count(), 228u * 65u * 32u);
    EXPECT_FALSE(g.guides);
    EXPECT_GE(a.meshes[0].triangle_count(), 5952u);
    // Metres: the head (above the shoulders) is about a head tall, and the hair roots lie on
    // the scalp, so groom and mesh got the same scale and placement.
    Bounds hair = g.bounds();
    EXPECT_GT(hair.extent().y, 0.15f);
    EXPECT_LT(hair.extent().y, 0.45f);
    EXPECT_GT(hair.extent().x, 0.12f);
    EXPECT_LT(hair.extent().x, 0.35f);
    const Mesh& m = a.meshes[0];
    size_t near = 0, roots = 0;
    for (size_t st = 0; st < g.strand_count(); st += 37, ++roots) {
        glm::vec3 r = g.positions[g.strand_offsets[st]];
        float best = 1e9f;
        for (const glm::vec3& p : m.positions) best = std::min(best, glm::length(p - r));
        if (best < 0.02f) ++near;
    }
    EXPECT_GT(near, roots * 9 / 10) << "hair roots are not on the head";
}

TEST(Assets, FileGuidesGetFollowersUnlessTheSceneSaysOtherwise) {
    auto tfx = std::filesystem::path(STRANDLAB_SOURCE_DIR) / "experiments/assets/sintel/sintel_hair.tfx";
    const bool guides = load_groom(tfx).guides;
    nlohmann::json doc = {{"grooms", {{{"file", tfx.string()}, {"scale", 0.01}}}}};
    SceneAssets a = load_assets(parse_scene(doc, "mem/test.json"));
    EXPECT_EQ(a.grooms[0].strand_count(), guides ? 228u * 17u : 228u);
    doc["grooms"][0]["followers"] = {{"per_guide", 0}};
    a = load_assets(parse_scene(doc, "mem/test.json"));
    EXPECT_EQ(a.grooms[0].strand_count(), 228u);
    doc["grooms"][0]["followers"] = {{"per_guide", 3}, {"radius", 0.002}};
    a = load_assets(parse_scene(doc, "mem/test.json"));
    EXPECT_EQ(a.grooms[0].strand_count(), 228u * 4u);
}

TEST(Assets, ShippedScenesFrameTheHead) {
    // The hero groom is thinned for speed: the framing of 4096 strands is that of 65536.
    for (const char* name : {"small", "hero", "sintel"}) {
        std::vector<std::string> overrides;
        if (std::string(name) == "hero") overrides = {"grooms[0].procedural.strands=4096"};
        Scene s = load_scene(scene_file(name), overrides);
        SceneAssets a = load_assets(s);
        std::vector<glm::vec3> points;
        for (const Groom& g : a.grooms) points.insert(points.end(), g.positions.begin(), g.positions.end());
        Framing f = framing(s, points);
        EXPECT_GT(f.inside, 0.995) << name << ": hair outside the view";
        EXPECT_GT(f.ndc_height, 0.8f) << name << ": the head is small in the frame";
        // The head mesh's top is in view too.
        std::vector<glm::vec3> top;
        Bounds b = a.meshes[0].bounds();
        for (const glm::vec3& p : a.meshes[0].positions)
            if (p.y > b.hi.y - 0.25f * b.extent().y) top.push_back(p);
        EXPECT_GT(framing(s, top).inside, 0.999) << name;
    }
}
