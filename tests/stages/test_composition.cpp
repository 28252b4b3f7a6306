// The composition's order and transparents (pipeline/composition.h, shared/transparent_math.h):
// the talk's sorting heuristics, the quads of glass and particles, and their per-pixel math.
#include <gtest/gtest.h>

#include "pipeline/composition.h"

using namespace strandlab;
using shader::TransparentGpu;

namespace {

std::vector<uint32_t> hair_order(const std::vector<ComposeEntry>& e) {
    std::vector<uint32_t> g;
    for (auto& x : e)
        if (x.hair) g.push_back(x.index);
    return g;
}

size_t position(const std::vector<ComposeEntry>& e, bool hair, uint32_t index) {
    for (size_t i = 0; i < e.size(); ++i)
        if (e[i].hair == hair && e[i].index == index) return i;
    return e.size();
}

Scene scene_with(const nlohmann::json& transparents) {
    nlohmann::json doc = {{"resolution", {200, 100}},
                          {"camera", {{"position", {0, 0, 2}}, {"target", {0, 0, 0}}, {"up", {0, 1, 0}}, {"fov_y_deg", 40}}},
                          {"transparents", transparents}};
    return parse_scene(doc, "test.json");
}

}  // namespace

TEST(CompositionOrder, HairAloneSortsFarToNearWhateverTheBias) {
    std::vector<HairSortKey> hair{{1.0f, false, "a"}, {3.0f, false, "b"}, {2.0f, false, "c"}};
    for (float bias : {0.f, 0.5f, -0.2f}) {
        CompositionSettings s;
        s.hair_bias = bias;
        EXPECT_EQ(hair_order(composition_order(hair, {}, s)), (std::vector<uint32_t>{1, 2, 0}));
    }
}

TEST(CompositionOrder, HalfAMetreBiasDrawsNearbyParticlesAfterTheHair) {
    // Particles whose centre is 0.3 m behind the hair's: sorted plainly they are drawn first
    // and the hair covers them; with the talk's 0.5 m bias the hair goes first and the
    // particles blend over it (fading against its depth).
    std::vector<HairSortKey> hair{{1.0f, false, "head"}};
    std::vector<TransparentObject> smoke{{0, 10, 1.3f}};
    CompositionSettings plain;
    plain.hair_bias = 0.f;
    auto e0 = composition_order(hair, smoke, plain);
    EXPECT_LT(position(e0, false, 0), position(e0, true, 0));
    auto e1 = composition_order(hair, smoke, CompositionSettings{});
    EXPECT_LT(position(e1, true, 0), position(e1, false, 0));
    // Far enough behind, they are still drawn first.
    std::vector<TransparentObject> far{{0, 10, 1.6f}};
    auto e2 = composition_order(hair, far, CompositionSettings{});
    EXPECT_LT(position(e2, false, 0), position(e2, true, 0));
}

TEST(CompositionOrder, FacialHairBeforeTheHeadHairOfItsCharacter) {
    // Eyebrows and beard sit in front of the head hair's centre, so plain sorting draws them
    // over the fringe; facial_first draws them first. Another character's beard is unaffected.
    std::vector<HairSortKey> hair{{1.0f, false, "indy"}, {0.9f, true, "indy"}, {0.92f, true, "indy"},
                                  {0.5f, true, "gina"}, {0.8f, false, "gina"}};
    CompositionSettings off;
    off.facial_first = false;
    EXPECT_EQ(hair_order(composition_order(hair, {}, off)), (std::vector<uint32_t>{0, 2, 1, 4, 3}));
    auto on = hair_order(composition_order(hair, {}, CompositionSettings{}));
    auto pos = [&](uint32_t g) { return std::find(on.begin(), on.end(), g) - on.begin(); };
    EXPECT_LT(pos(1), pos(0));
    EXPECT_LT(pos(2), pos(0));
    EXPECT_LT(pos(3), pos(4));
    // A facial groom never moves behind objects far behind its character.
    std::vector<TransparentObject> back_glass{{0, 1, 3.0f}};
    auto e = composition_order(hair, back_glass, CompositionSettings{});
    EXPECT_EQ(e.front().hair, false);
}

TEST(Transparents, GlassQuadFollowsSizeAndRotation) {
    Scene s = scene_with({{{"type", "glass"}, {"center", {0, 0, 0.5}}, {"size", {0.4, 0.2}}, {"rotate_deg", {0, 90, 0}},
                           {"color", {0.1, 0.2, 0.3}}, {"opacity", 0.25}}});
    CameraMatrices cam = camera_matrices(s, 0.f);
    FrameTransparents ft = frame_transparents(s, cam, {200, 100});
    ASSERT_EQ(ft.quads.size(), 1u);
    ASSERT_EQ(ft.objects.size(), 1u);
    const TransparentGpu& q = ft.quads[0];
    // Turned 90 degrees about y, the width runs along -z (edge-on to this camera).
    EXPECT_NEAR(q.axis_u.x, 0.f, 1e-6f);
    EXPECT_NEAR(std::abs(q.axis_u.z), 0.2f, 1e-6f);
    EXPECT_NEAR(q.axis_v.y, 0.1f, 1e-6f);
    EXPECT_FLOAT_EQ(q.color.w, 0.25f);
    EXPECT_FLOAT_EQ(ft.objects[0].distance, 1.5f);
}

TEST(Transparents, ParticlesFaceTheCameraFarToNearInsideTheirBox) {
    Scene s = scene_with({{{"type", "particles"}, {"center", {0, 0, 0}}, {"extent", {0.3, 0.2, 0.4}}, {"count", 50},
                           {"radius", 0.02}, {"softness", 0.04}, {"seed", 7}}});
    CameraMatrices cam = camera_matrices(s, 0.f);
    FrameTransparents ft = frame_transparents(s, cam, {200, 100});
    ASSERT_EQ(ft.quads.size(), 50u);
    float last = 1e9f;
    for (const TransparentGpu& q : ft.quads) {
        glm::vec3 c(q.center), f = glm::normalize(c - cam.eye);
        EXPECT_LE(std::abs(c.x), 0.3f);
        EXPECT_LE(std::abs(c.y), 0.2f);
        EXPECT_LE(std::abs(c.z), 0.4f);
        EXPECT_NEAR(glm::dot(glm::vec3(q.axis_u), f), 0.f, 1e-5f);
        EXPECT_NEAR(glm::dot(glm::vec3(q.axis_v), f), 0.f, 1e-5f);
        EXPECT_NEAR(glm::length(glm::vec3(q.axis_u)), 0.02f, 1e-6f);
        EXPECT_FLOAT_EQ(q.axis_u.w, 0.04f);
        float d = glm::length(c - cam.eye);
        EXPECT_LE(d, last);
        last = d;
        // Its screen bounds hold its centre's projection.
        glm::vec4 p = cam.view_proj * glm::vec4(c, 1.f);
        glm::vec2 px = (glm::vec2(p) / p.w * 0.5f + 0.5f) * glm::vec2(200, 100);
        EXPECT_GE(px.x, float(q.screen.x));
        EXPECT_LE(px.x, float(q.screen.z) + 1.f);
        EXPECT_GE(px.y, float(q.screen.y));
        EXPECT_LE(px.y, float(q.screen.w) + 1.f);
    }
    // Same seed, same particles; another seed, others.
    EXPECT_EQ(frame_transparents(s, cam, {200, 100}).quads[3].center, ft.quads[3].center);
    Scene s2 = scene_with({{{"type", "particles"}, {"center", {0, 0, 0}}, {"extent", {0.3, 0.2, 0.4}}, {"count", 50},
                            {"seed", 8}}});
    EXPECT_NE(frame_transparents(s2, cam, {200, 100}).quads[3].center, ft.quads[3].center);
}

TEST(Transparents, OffScreenQuadHasAnEmptyRectangleAndOneBehindTheEyeTheWholeScreen) {
    Scene s = scene_with({{{"type", "glass"}, {"center", {30, 0, 0}}, {"size", {0.1, 0.1}}},
                          {{"type", "glass"}, {"center", {0, 0, 2}}, {"size", {1, 1}}, {"rotate_deg", {90, 0, 0}}}});
    CameraMatrices cam = camera_matrices(s, 0.f);
    FrameTransparents ft = frame_transparents(s, cam, {200, 100});
    EXPECT_GT(ft.quads[0].screen.x, ft.quads[0].screen.z);
    EXPECT_EQ(ft.quads[1].screen, glm::ivec4(0, 0, 199, 99));
}

TEST(TransparentMath, QuadHitIsAnalytic) {
    TransparentGpu glass{};
    glass.center = glm::vec4(0, 0, -2, float(shader::TRANSPARENT_GLASS));
    glass.axis_u = glm::vec4(0.5f, 0, 0, 0);
    glass.axis_v = glm::vec4(0, 0.25f, 0, 0);
    glass.color = glm::vec4(1, 1, 1, 0.4f);
    auto h = shader::quad_hit(glass, glm::vec3(0), glm::vec3(0, 0, -1));
    EXPECT_FLOAT_EQ(h.t, 2.f);
    EXPECT_FLOAT_EQ(h.alpha, 0.4f);
    // Just inside and just outside the rectangle's corner; from behind; parallel; behind the origin.
    EXPECT_GT(shader::quad_hit(glass, glm::vec3(0.49f, 0.24f, 0), glm::vec3(0, 0, -1)).t, 0.f);
    EXPECT_LT(shader::quad_hit(glass, glm::vec3(0.51f, 0.f, 0), glm::vec3(0, 0, -1)).t, 0.f);
    EXPECT_FLOAT_EQ(shader::quad_hit(glass, glm::vec3(0, 0, -5), glm::vec3(0, 0, 1)).t, 3.f);
    EXPECT_LT(shader::quad_hit(glass, glm::vec3(0), glm::vec3(1, 0, 0)).t, 0.f);
    EXPECT_LT(shader::quad_hit(glass, glm::vec3(0), glm::vec3(0, 0, 1)).t, 0.f);

    TransparentGpu p = glass;
    p.center.w = float(shader::TRANSPARENT_PARTICLE);
    p.axis_v = glm::vec4(0, 0.5f, 0, 0);
    EXPECT_FLOAT_EQ(shader::quad_hit(p, glm::vec3(0), glm::vec3(0, 0, -1)).alpha, 0.4f);  // centre: full opacity
    // Half way to the rim: (1 - 0.25)^2 of it; outside the disk but inside its square: missed.
    glm::vec3 o(0.25f, 0, 0);
    EXPECT_NEAR(shader::quad_hit(p, o, glm::vec3(0, 0, -1)).alpha, 0.4f * 0.5625f, 1e-6f);
    EXPECT_LT(shader::quad_hit(p, glm::vec3(0.45f, 0.45f, 0), glm::vec3(0, 0, -1)).t, 0.f);
}

TEST(TransparentMath, SoftFadeRampsOverTheSoftnessInFrontOfWhatIsBehind) {
    EXPECT_FLOAT_EQ(shader::soft_fade(1.0f, 0.9f, 0.2f), 0.5f);
    EXPECT_FLOAT_EQ(shader::soft_fade(1.0f, 0.5f, 0.2f), 1.0f);
    EXPECT_FLOAT_EQ(shader::soft_fade(1.0f, 1.1f, 0.2f), 0.0f);
    EXPECT_FLOAT_EQ(shader::soft_fade(1.0f, 0.99f, 0.f), 1.0f);  // hard: a depth test
    EXPECT_FLOAT_EQ(shader::soft_fade(1.0f, 1.01f, 0.f), 0.0f);
}
