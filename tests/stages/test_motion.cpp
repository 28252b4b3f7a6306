// Motion vectors from the previous frame's vertex cache, against the exact motion of the
// same (segment, t) computed on the CPU in double precision from both frames' cameras.
#include <cmath>
#include <cstdio>

#include "effects_fixture.h"

using namespace strandlab;
using namespace strandlab::test;

namespace {
struct MotionError {
    double rms = 0, max = 0;
    size_t pixels = 0;
    double mean_motion = 0;
};

glm::dvec2 screen(const glm::dmat4& vp, const glm::vec3& p, glm::dvec2 res) {
    glm::dvec4 c = vp * glm::dvec4(glm::dvec3(p), 1.0);
    return (glm::dvec2(c) / c.w * 0.5 + 0.5) * res;
}

MotionError measure(bool full) {
    auto file = edited_scene("small.json", full ? "mv_full" : "mv_16", [&](nlohmann::json& j) {
        j["grooms"][0]["procedural"]["strands"] = 512;
        j["camera"]["position"] = {{"keys", {{0, {0.0, 1.45, 1.0}}, {1, {0.06, 1.47, 0.97}}}}};
        j["effects"] = {"motion-vectors"};
        j["motion_vectors"] = {{"full_precision", full}};
    });
    FrameRun run(file, {"resolution=256,256"});
    run.renderer->run_frame(1.f);
    auto motion = run.get<glm::vec4>("motion");
    auto pos = run.get<glm::vec4>("positions");
    glm::dvec2 res(256, 256);
    glm::dmat4 vp0(camera_matrices(run.scene, 0.f).view_proj), vp1(camera_matrices(run.scene, 1.f).view_proj);
    MotionError e;
    double sq = 0;
    for (auto& m : motion) {
        if (m.w < 0.f) continue;
        uint32_t v = uint32_t(m.z);
        double t = m.w;
        glm::dvec2 a0 = screen(vp0, glm::vec3(pos[v]), res), b0 = screen(vp0, glm::vec3(pos[v + 1]), res);
        glm::dvec2 a1 = screen(vp1, glm::vec3(pos[v]), res), b1 = screen(vp1, glm::vec3(pos[v + 1]), res);
        // The 16-bit cache clamps to the screen: measure where both endpoints were on it.
        auto on = [&](glm::dvec2 s) { return s.x >= 0 && s.y >= 0 && s.x <= res.x && s.y <= res.y; };
        if (!on(a0) || !on(b0)) continue;
        glm::dvec2 exact = glm::mix(a1, b1, t) - glm::mix(a0, b0, t);
        double err = glm::length(glm::dvec2(m.x, m.y) - exact);
        sq += err * err;
        e.max = std::max(e.max, err);
        e.mean_motion += glm::length(exact);
        ++e.pixels;
    }
    e.rms = std::sqrt(sq / std::max<size_t>(e.pixels, 1));
    e.mean_motion /= std::max<size_t>(e.pixels, 1);
    return e;
}
}  // namespace

TEST(MotionVectors, FullPrecisionIsExact) {
    MotionError e = measure(true);
    std::printf("full precision: %zu hair pixels, mean motion %.3f px, RMS error %.2e px, max %.2e px\n", e.pixels,
                e.mean_motion, e.rms, e.max);
    ASSERT_GT(e.pixels, 500u);
    EXPECT_GT(e.mean_motion, 1.0);  // the camera did move the hair on screen
    EXPECT_LT(e.max, 1e-3);
}

TEST(MotionVectors, SixteenBitCacheStaysWithinItsQuantization) {
    MotionError e = measure(false);
    // Each cached coordinate is off by at most half a step of 256 px / 65535; t interpolates
    // between two such endpoints: |error| <= sqrt(2) * 0.5 * 256 / 65535 (+ float slack).
    double bound = std::sqrt(2.0) * 0.5 * 256.0 / 65535.0 + 2e-4;
    std::printf("16-bit cache: %zu hair pixels, RMS error %.2e px, max %.2e px (bound %.2e)\n", e.pixels, e.rms, e.max, bound);
    ASSERT_GT(e.pixels, 500u);
    EXPECT_LT(e.max, bound);
    EXPECT_GT(e.max, 1e-4);  // it is quantized: coarser than full precision
}

TEST(MotionVectors, FirstFrameAndRepeatedFramesHaveNoMotion) {
    auto file = edited_scene("small.json", "mv_static", [](nlohmann::json& j) {
        j["grooms"][0]["procedural"]["strands"] = 256;
        j["effects"] = {"motion-vectors"};
    });
    FrameRun run(file, {"resolution=64,64"});
    size_t hair = 0;
    for (auto& m : run.get<glm::vec4>("motion"))
        if (m.w >= 0.f) {
            ++hair;
            EXPECT_EQ(m.x, 0.f);
            EXPECT_EQ(m.y, 0.f);
        }
    EXPECT_GT(hair, 50u);
    run.renderer->run_frame(0.f);  // same frame again: still no motion
    for (auto& m : run.get<glm::vec4>("motion"))
        if (m.w >= 0.f) EXPECT_EQ(glm::vec2(m), glm::vec2(0.f));
}
