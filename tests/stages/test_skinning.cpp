// Skinning: import-time root binding (closest triangle, barycentrics, octahedral frame,
// strands in the root frame) and the `skin` pass following the animated head.
#include <cmath>
#include <cstdio>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "effects_fixture.h"
#include "pipeline/core/error.h"
#include "pipeline/core/skin_binding.h"

using namespace strandlab;
using namespace strandlab::test;

namespace {
float max_rel_error(const std::vector<glm::vec3>& got, const std::vector<glm::vec3>& want) {
    float e = 0.f;
    for (size_t i = 0; i < want.size(); ++i) e = std::max(e, glm::length(got[i] - want[i]) / std::max(glm::length(want[i]), 1.f));
    return e;
}
std::string animated_small(const std::string& tag, float blend_lo = -10.f) {
    return edited_scene("small.json", tag, [&](nlohmann::json& j) {
        j["grooms"][0]["procedural"]["strands"] = 256;
        j["meshes"][0]["animation"] = {{"pivot", {0, 1.32, 0}},
                                       {"blend", {blend_lo, blend_lo + 0.12}},
                                       {"rotate_deg", {{"keys", {{0, {0, 0, 0}}, {10, {10, 30, -5}}}}}}};
        j["effects"] = {"skinning"};
    });
}
glm::mat4 rigid_joint() {
    glm::vec3 r = glm::radians(glm::vec3(10, 30, -5));
    glm::mat4 rot = glm::rotate(glm::mat4(1.f), r.z, glm::vec3(0, 0, 1)) * glm::rotate(glm::mat4(1.f), r.y, glm::vec3(0, 1, 0)) *
                    glm::rotate(glm::mat4(1.f), r.x, glm::vec3(1, 0, 0));
    return glm::translate(glm::mat4(1.f), glm::vec3(0, 1.32f, 0)) * rot * glm::translate(glm::mat4(1.f), glm::vec3(0, -1.32f, 0));
}
}  // namespace

TEST(Skinning, OctahedralEncodingIsAccurate) {
    std::mt19937 rng(5);
    std::normal_distribution<float> n;
    for (int i = 0; i < 10000; ++i) {
        glm::vec3 v = glm::normalize(glm::vec3(n(rng), n(rng), n(rng)));
        glm::vec3 d = decode_octahedral(encode_octahedral(v));
        EXPECT_LT(glm::length(v - d), 1e-4f) << i;  // 2 x 16 bits: well under 0.1 mrad
    }
}

TEST(Skinning, RestPoseAndRigidRotationRoundTripOnTheCpu) {
    Scene s = load_scene(scene_path("small.json"), {"grooms[0].procedural.strands=512"});
    SceneAssets a = load_assets(s);
    const Groom& g = a.grooms[0];
    const Mesh& head = a.meshes[0];
    SkinBinding b = bind_groom(g, head);
    ASSERT_EQ(b.lods.size(), 1u);
    ASSERT_EQ(b.lods[0].roots.size(), g.strand_count());
    // Roots sit on the scalp: the bound point is the root (to the 16-bit barycentrics).
    for (size_t st = 0; st < g.strand_count(); ++st) {
        RootFrame rf = root_frame(b.lods[0].roots[st], head, head.positions);
        EXPECT_LT(glm::length(rf.origin - g.positions[g.strand_offsets[st]]), 2e-4f) << st;
    }
    EXPECT_LT(max_rel_error(skin_positions(b.lods[0], g, head, head.positions), g.positions), 1e-5f);

    glm::mat4 xf = glm::translate(glm::mat4(1.f), glm::vec3(0.1f, -0.2f, 0.3f)) *
                   glm::rotate(glm::mat4(1.f), 0.7f, glm::normalize(glm::vec3(0.3f, 1.f, -0.2f)));
    std::vector<glm::vec3> moved, want;
    for (auto& p : head.positions) moved.push_back(glm::vec3(xf * glm::vec4(p, 1.f)));
    for (auto& p : g.positions) want.push_back(glm::vec3(xf * glm::vec4(p, 1.f)));
    // Float rounding of the moved mesh vertices (1 ulp at 1.5 m over 1 cm edges) tilts the
    // triangle frames by ~1e-5 rad: rigid motion is reproduced to that, not bit-exactly.
    float e = max_rel_error(skin_positions(b.lods[0], g, head, moved), want);
    std::printf("rigid motion on the CPU: max error %.2e relative\n", e);
    EXPECT_LT(e, 2e-5f);
}

TEST(Skinning, GpuPassReproducesRestPoseAndFollowsTheHeadJoint) {
    FrameRun run(animated_small("skin_rigid"), {"resolution=64,64"});
    const auto& names = run.renderer->graph().pass_names();
    ASSERT_NE(std::find(names.begin(), names.end(), "skin"), names.end());
    const Groom& g = run.assets.grooms[0];
    auto to3 = [](const std::vector<glm::vec4>& v, size_t n) {
        std::vector<glm::vec3> out;
        for (size_t i = 0; i < n; ++i) out.push_back(glm::vec3(v[i]));
        return out;
    };
    EXPECT_LT(max_rel_error(to3(run.get<glm::vec4>("positions"), g.vertex_count()), g.positions), 1e-5f);

    run.renderer->run_frame(10.f);
    // Every vertex of the head is above blend: the whole mesh turns rigidly about the pivot.
    glm::mat4 xf = rigid_joint();
    std::vector<glm::vec3> want;
    for (auto& p : g.positions) want.push_back(glm::vec3(xf * glm::vec4(p, 1.f)));
    EXPECT_LT(max_rel_error(to3(run.get<glm::vec4>("positions"), g.vertex_count()), want), 1e-5f);
}

TEST(Skinning, NeckBendMovesRootsLessThanTheJoint) {
    // Blend band across the skull: lower roots get a partial rotation, so they differ from
    // the rigid joint, yet every root stays on its (deformed) triangle.
    FrameRun run(animated_small("skin_bend", 1.40f), {"resolution=64,64"});
    run.renderer->run_frame(10.f);
    auto pos = run.get<glm::vec4>("positions");
    const Groom& g = run.assets.grooms[0];
    int partial = 0, rigid = 0;
    glm::mat4 xf = rigid_joint();
    for (size_t st = 0; st < g.strand_count(); ++st) {
        glm::vec3 p0 = g.positions[g.strand_offsets[st]], p = glm::vec3(pos[g.strand_offsets[st]]);
        float off_rigid = glm::length(p - glm::vec3(xf * glm::vec4(p0, 1.f)));
        ASSERT_TRUE(finite(p));
        if (p0.y < 1.48f && off_rigid > 1e-3f) ++partial;        // in the bend: less than the joint
        if (p0.y > 1.53f) EXPECT_LT(off_rigid, 2e-5f) << st;      // above it: exactly rigid
        if (p0.y > 1.53f) ++rigid;
    }
    EXPECT_GT(rigid, 10);
    EXPECT_GT(partial, 0);
}

TEST(Skinning, BadScenesAreRefused) {
    auto no_attach = edited_scene("small.json", "skin_noattach", [](nlohmann::json& j) {
        j["grooms"][0].erase("attach_to");
        j["effects"] = {"skinning"};
    });
    try {
        FrameRun run(no_attach, {"resolution=32,32"});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("skin_noattach.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("attach_to"), std::string::npos) << e.what();
    }
    auto anim_only = edited_scene("small.json", "skin_animonly", [](nlohmann::json& j) {
        j["meshes"][0]["animation"] = {{"pivot", {0, 1.3, 0}}};
    });
    EXPECT_THROW(load_scene(anim_only), Error);
}
