// The path-traced reference: closed-form direct lighting, the white furnace, exact
// background, determinism, batch merging and 1/spp convergence, on tiny scenes.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "methods/reference/embree_scene.h"
#include "methods/reference/path_tracer.h"
#include "methods/reference/sampling.h"
#include "pipeline/core/error.h"

namespace strandlab {
namespace {

using nlohmann::json;

// A 32x32 shot of a few hundred thick procedural strands (no head unless asked).
json hair_scene(const json& lights, const json& material = json::object(), bool head = false) {
    json groom = {{"name", "hair"},
                  {"procedural", {{"style", "straight"}, {"strands", 300}, {"segments", 8}, {"length", 0.15}, {"seed", 3}}},
                  {"material", material}};
    groom["material"]["radius"] = 0.0015;
    json doc = {{"name", "tiny"},
                {"resolution", {32, 32}},
                {"camera", {{"position", {0, 0.02, 0.45}}, {"target", {0, 0.02, 0}}, {"fov_y_deg", 35}}},
                {"grooms", json::array({groom})},
                {"lights", lights}};
    if (head) {
        doc["meshes"] = json::array({{{"name", "head"}, {"procedural", "head"}}});
        doc["grooms"][0]["attach_to"] = "head";
    }
    return doc;
}

struct Shot {
    Scene scene;
    SceneAssets assets;
};
Shot load(const json& doc) {
    Shot s{parse_scene(doc, "tiny.json"), {}};
    s.assets = load_assets(s.scene);
    return s;
}

Image render(const Shot& s, uint32_t spp, uint64_t seed, uint32_t max_depth = 64, uint32_t threads = 0) {
    PathTracerOptions o;
    o.spp = spp, o.seed = seed, o.max_depth = max_depth, o.threads = threads;
    return render_path_traced(s.scene, s.assets, o);
}

double mse(const Image& a, const Image& b) {
    double sum = 0;
    for (size_t i = 0; i < a.data.size(); ++i) sum += double(a.data[i] - b.data[i]) * (a.data[i] - b.data[i]);
    return sum / double(a.data.size());
}

// Pixels whose centre ray hits hair.
std::vector<bool> hair_mask(const Shot& s) {
    EmbreeScene es(s.scene, s.assets);
    enable_ftz_daz();
    CameraMatrices cam = camera_matrices(s.scene, 0.f);
    glm::ivec2 res = s.scene.resolution;
    std::vector<bool> mask(size_t(res.x) * res.y);
    for (int y = 0; y < res.y; ++y)
        for (int x = 0; x < res.x; ++x) {
            CameraRay r = camera_ray(cam, res, {x + 0.5f, y + 0.5f});
            mask[size_t(y) * res.x + x] = es.intersect(r.origin, r.direction).kind == Hit::Kind::Hair;
        }
    return mask;
}

TEST(PathTracer, CameraRaysFollowTheCamera) {
    Shot s = load(hair_scene(json::array()));
    CameraMatrices cam = camera_matrices(s.scene, 0.f);
    glm::ivec2 res = s.scene.resolution;
    glm::vec3 forward = glm::normalize(glm::vec3(0, 0.02f, 0) - glm::vec3(0, 0.02f, 0.45f));
    CameraRay c = camera_ray(cam, res, glm::vec2(res) * 0.5f);
    EXPECT_NEAR(glm::dot(c.direction, forward), 1.f, 1e-6f);
    EXPECT_NEAR(glm::distance(c.origin, glm::vec3(0, 0.02f, 0.45f)), 0.f, 1e-6f);
    // The middle of the top edge is fov/2 above the axis; top-left is up and to the left.
    CameraRay top = camera_ray(cam, res, {res.x * 0.5f, 0.f});
    EXPECT_NEAR(std::acos(glm::dot(top.direction, forward)), glm::radians(35.f) * 0.5f, 1e-4f);
    EXPECT_GT(top.direction.y, 0.f);
    CameraRay tl = camera_ray(cam, res, {0.f, 0.f});
    EXPECT_LT(tl.direction.x, 0.f);
    EXPECT_GT(tl.direction.y, 0.f);
}

// A Lambertian quad in the z = 0 plane facing the camera at z = 1; one bounce.
struct PlaneShot {
    Shot s;
    explicit PlaneShot(const json& lights) {
        json doc = {{"name", "plane"},
                    {"resolution", {32, 32}},
                    {"camera", {{"position", {0, 0, 1}}, {"target", {0, 0, 0}}, {"fov_y_deg", 30}}},
                    {"lights", lights}};
        s.scene = parse_scene(doc, "plane.json");
        MeshDesc d;
        d.name = "plane";
        d.albedo = glm::vec3(0.5f);
        s.scene.meshes.push_back(d);
        Mesh m;
        m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
        m.normals.assign(4, glm::vec3(0, 0, 1));
        m.indices = {0, 1, 2, 0, 2, 3};
        s.assets.meshes.push_back(m);
    }
    // Where the ray through image position (px, py) meets the plane.
    glm::vec3 point(float px, float py) const {
        CameraRay r = camera_ray(camera_matrices(s.scene, 0.f), s.scene.resolution, {px, py});
        return r.origin + r.direction * (-r.origin.z / r.direction.z);
    }
};

TEST(PathTracer, DirectionalLightOnLambertianPlane) {
    PlaneShot p(json::array({{{"type", "directional"}, {"direction", {0, 0, -1}}, {"intensity", 2.0}}}));
    Image img = render(p.s, 2, 1, 1);
    for (float v : img.data) EXPECT_NEAR(v, 0.5f / kPi * 2.f, 1e-5f);
}

TEST(PathTracer, PointAndSpotLightsFallOffWithInverseSquare) {
    const float spot_tan = std::tan(glm::radians(10.f));  // 20 degree cone, from 0.5 above
    PlaneShot point(json::array({{{"type", "point"}, {"position", {0, 0, 0.5}}, {"intensity", 1.0}}}));
    PlaneShot spot(json::array({{{"type", "spot"}, {"position", {0, 0, 0.5}}, {"direction", {0, 0, -1}},
                                 {"angle_deg", 20.0}, {"intensity", 1.0}}}));
    Image ip = render(point.s, 64, 1, 1), is = render(spot.s, 64, 1, 1);
    int inside = 0, outside = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            // albedo/pi * cos / d^2, averaged over the pixel (8x8 points)
            float expected = 0;
            for (int i = 0; i < 64; ++i) {
                glm::vec3 q = point.point(x + (i % 8 + 0.5f) / 8, y + (i / 8 + 0.5f) / 8);
                float d2 = glm::dot(q - glm::vec3(0, 0, 0.5f), q - glm::vec3(0, 0, 0.5f));
                expected += 0.5f / kPi * (0.5f / std::sqrt(d2)) / d2 / 64;
            }
            glm::vec3 q = point.point(x + 0.5f, y + 0.5f);
            EXPECT_NEAR(ip.at(x, y, 1), expected, 1e-2f * expected) << x << "," << y;
            float rho = glm::length(glm::vec2(q)) / 0.5f;  // tan of the angle off the spot's axis
            if (rho < 0.9f * spot_tan) {
                EXPECT_NEAR(is.at(x, y, 1), expected, 1e-2f * expected);
                ++inside;
            } else if (rho > 1.1f * spot_tan) {
                EXPECT_EQ(is.at(x, y, 1), 0.f);
                ++outside;
            }
        }
    EXPECT_GT(inside, 4);
    EXPECT_GT(outside, 100);
}

TEST(PathTracer, EnvironmentMisOnLambertianPlane) {
    // A white environment over a plane of albedo 0.5: exactly 0.5 reflected. With one
    // bounce this needs both halves of the MIS (light sample and escaping BSDF sample).
    PlaneShot p(json::array({{{"type", "environment"}, {"color", {1, 1, 1}}, {"intensity", 1.0}}}));
    Image img = render(p.s, 16, 5, 1);
    double sum = 0;
    for (float v : img.data) sum += v;
    EXPECT_NEAR(sum / img.data.size(), 0.5, 0.005);
}

TEST(PathTracer, WhiteFurnace) {
    // Lossless fibres in a uniform white environment: every hair pixel is 1 (energy is
    // conserved through any number of scattering events), within noise.
    Shot s = load(hair_scene(json::array({{{"type", "environment"}, {"color", {1, 1, 1}}, {"intensity", 1.0}}}),
                             {{"sigma_a", {0, 0, 0}}}));
    const int batches = 8;
    std::vector<Image> imgs;
    for (int b = 0; b < batches; ++b) imgs.push_back(render(s, 4, 100 + b, 64));
    std::vector<bool> mask = hair_mask(s);
    int hair = 0;
    double total = 0;
    for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        ++hair;
        for (int c = 0; c < 3; ++c) {
            double m = 0, m2 = 0;
            for (const Image& im : imgs) {
                double v = im.data[p * 3 + c];
                m += v, m2 += v * v;
            }
            m /= batches;
            double se = std::sqrt(std::max(0.0, m2 / batches - m * m) / (batches - 1));
            EXPECT_NEAR(m, 1.0, 5 * se + 1e-3) << "pixel " << p << " channel " << c;
            total += m;
        }
    }
    ASSERT_GT(hair, 60);
    EXPECT_NEAR(total / (3 * hair), 1.0, 0.02);
}

TEST(PathTracer, BackgroundIsTheEnvironmentExactly) {
    json doc = hair_scene(json::array({{{"type", "environment"}, {"color", {0.4, 0.45, 0.5}}, {"intensity", 1.0}}}));
    doc["camera"]["position"] = {0, 0.02, 0.9};
    Shot s = load(doc);
    Image img = render(s, 4, 1);
    // Pixels wholly outside the groom's projected bounds see only the environment.
    Bounds b = s.assets.grooms[0].bounds();
    CameraMatrices cam = camera_matrices(s.scene, 0.f);
    glm::vec2 lo(1e9f), hi(-1e9f);
    for (int i = 0; i < 8; ++i) {
        glm::vec3 c((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
        glm::vec4 q = cam.view_proj * glm::vec4(c, 1.f);
        glm::vec2 px = (glm::vec2(q) / q.w * 0.5f + 0.5f) * 32.f;
        lo = glm::min(lo, px), hi = glm::max(hi, px);
    }
    int background = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            if (x + 1 > lo.x - 1 && x < hi.x + 1 && y + 1 > lo.y - 1 && y < hi.y + 1) continue;
            ++background;
            EXPECT_EQ(img.at(x, y, 0), 0.4f);
            EXPECT_EQ(img.at(x, y, 1), 0.45f);
            EXPECT_EQ(img.at(x, y, 2), 0.5f);
        }
    EXPECT_GT(background, 50);
}

json lit_lights() {
    return json::array({{{"type", "directional"}, {"direction", {-0.3, -0.5, -0.8}}, {"intensity", 2.0}},
                        {{"type", "point"}, {"position", {0.2, 0.3, 0.3}}, {"intensity", 0.05}, {"shadows", false}},
                        {{"type", "environment"}, {"color", {0.4, 0.45, 0.5}}, {"intensity", 1.0}}});
}

TEST(PathTracer, DeterministicForASeedAcrossThreadCounts) {
    Shot s = load(hair_scene(lit_lights(), {{"melanin", 0.3}}, /*head=*/true));
    Image a = render(s, 2, 7, 64, 1), b = render(s, 2, 7, 64, 2), c = render(s, 2, 8, 64, 2);
    ASSERT_EQ(a.data.size(), b.data.size());
    EXPECT_TRUE(a.data == b.data);  // bitwise
    EXPECT_FALSE(a.data == c.data);  // another seed is another estimate
    for (float v : a.data) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0.f);
    }
}

// One long render shared by the convergence tests.
class Convergence : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        shot_ = new Shot(load(hair_scene(lit_lights(), {{"melanin", 0.3}}, /*head=*/true)));
        reference_ = new Image(render(*shot_, 512, 999));
    }
    static void TearDownTestSuite() {
        delete shot_;
        delete reference_;
    }
    static Shot* shot_;
    static Image* reference_;
};
Shot* Convergence::shot_ = nullptr;
Image* Convergence::reference_ = nullptr;

TEST_F(Convergence, MseFallsAsOneOverSpp) {
    double e4 = mse(render(*shot_, 4, 1), *reference_);
    double e16 = mse(render(*shot_, 16, 2), *reference_);
    double e64 = mse(render(*shot_, 64, 3), *reference_);
    EXPECT_GT(e4 / e16, 2.0) << e4 << " " << e16;
    EXPECT_LT(e4 / e16, 8.0) << e4 << " " << e16;
    EXPECT_GT(e16 / e64, 2.0) << e16 << " " << e64;
    EXPECT_LT(e16 / e64, 8.0) << e16 << " " << e64;
}

TEST_F(Convergence, BatchesMergeLikeOneBatchOfTheirTotalSpp) {
    // spp-weighted mean of batches (8 spp, seed 11) and (24 spp, seed 12) against one
    // batch of 32 spp: same error against the long render, same mean.
    Image a = render(*shot_, 8, 11), b = render(*shot_, 24, 12), single = render(*shot_, 32, 13);
    Image merged = a;
    for (size_t i = 0; i < merged.data.size(); ++i) merged.data[i] = (8 * a.data[i] + 24 * b.data[i]) / 32.f;
    double em = mse(merged, *reference_), es = mse(single, *reference_);
    EXPECT_GT(em / es, 0.6) << em << " " << es;
    EXPECT_LT(em / es, 1.6) << em << " " << es;
    // The merge beats its parts.
    EXPECT_LT(em, mse(a, *reference_));
    double mean_m = 0, mean_s = 0, mean_r = 0;
    for (size_t i = 0; i < merged.data.size(); ++i)
        mean_m += merged.data[i], mean_s += single.data[i], mean_r += reference_->data[i];
    EXPECT_NEAR(mean_m / mean_r, 1.0, 0.03);
    EXPECT_NEAR(mean_s / mean_r, 1.0, 0.03);
}

TEST(PathTracer, BadOptionsThrow) {
    Shot s = load(hair_scene(json::array()));
    EXPECT_THROW(render(s, 0, 1), Error);
    EXPECT_THROW(render(s, 1, 1, 0), Error);
}

}  // namespace
}  // namespace strandlab
