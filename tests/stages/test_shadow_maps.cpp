// The shadow-maps effect on lavapipe (validation on): a sphere over a plane shadows exactly
// the analytic region (every pixel whose centre and corners agree matches), the hair's
// proxy darkens the floor under the groom and nowhere else, a sculpted proxy replaces the
// generated one, and the effect's pass exists only when listed.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "frame_fixture.h"
#include "pipeline/core/error.h"
#include "pipeline/effects/shadow_maps.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using nlohmann::json;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
    std::string path = ::testing::TempDir() + "strandlab_shadow_" + name;
    std::ofstream(path) << text;
    return path;
}

std::string scene_file(const std::string& tag, const json& j) { return write_file(tag + ".json", j.dump(2)); }

// A UV sphere of radius r at the origin as OBJ text (outward winding).
std::string sphere_obj(float r, int rings, int sectors) {
    std::string s;
    const float pi = 3.14159265358979f;
    s += fmt::format("v 0 {} 0\n", r);
    for (int i = 1; i < rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            float th = pi * i / rings, ph = 2 * pi * j / sectors;
            s += fmt::format("v {} {} {}\n", r * std::sin(th) * std::cos(ph), r * std::cos(th), r * std::sin(th) * std::sin(ph));
        }
    s += fmt::format("v 0 {} 0\n", -r);
    auto v = [&](int i, int j) { return 2 + (i - 1) * sectors + j % sectors; };
    const int bottom = 2 + (rings - 1) * sectors;
    for (int j = 0; j < sectors; ++j) s += fmt::format("f 1 {} {}\n", v(1, j + 1), v(1, j));
    for (int i = 1; i + 1 < rings; ++i)
        for (int j = 0; j < sectors; ++j) {
            s += fmt::format("f {} {} {}\n", v(i, j), v(i, j + 1), v(i + 1, j));
            s += fmt::format("f {} {} {}\n", v(i, j + 1), v(i + 1, j + 1), v(i + 1, j));
        }
    for (int j = 0; j < sectors; ++j) s += fmt::format("f {} {} {}\n", v(rings - 1, j), v(rings - 1, j + 1), bottom);
    return s;
}

// An axis-aligned box [lo, hi] as OBJ text, faces wound outwards.
std::string box_obj(glm::vec3 lo, glm::vec3 hi) {
    std::string s;
    for (int c = 0; c < 8; ++c)
        s += fmt::format("v {} {} {}\n", (c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    // Corner c = x + 2y + 4z (1-based in OBJ); each quad counter-clockwise seen from outside.
    const int q[6][4] = {{1, 5, 7, 3}, {2, 4, 8, 6}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 3, 4, 2}, {5, 6, 8, 7}};
    for (auto& f : q) s += fmt::format("f {} {} {}\nf {} {} {}\n", f[0], f[1], f[2], f[0], f[2], f[3]);
    return s;
}

// Where the camera ray through (x, y) of the image (pixel units, y down) starts and goes.
struct Ray {
    glm::vec3 o, d;
};
Ray camera_ray(const Scene& s, float x, float y) {
    CameraMatrices cam = camera_matrices(s, 0.f);
    glm::vec2 ndc = glm::vec2(x / float(s.resolution.x), y / float(s.resolution.y)) * 2.f - 1.f;
    glm::vec4 far = glm::inverse(cam.view_proj) * glm::vec4(ndc, 1.f, 1.f);
    return {cam.eye, glm::normalize(glm::vec3(far) / far.w - cam.eye)};
}

// Smallest t > 0 of o + t d on the sphere (c, r); -1 if none.
float hit_sphere(glm::vec3 o, glm::vec3 d, glm::vec3 c, float r) {
    glm::vec3 oc = o - c;
    float b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
    if (disc < 0) return -1;
    float t = -b - std::sqrt(disc);
    if (t > 1e-6f) return t;
    t = -b + std::sqrt(disc);
    return t > 1e-6f ? t : -1;
}

json floor_scene() {
    return json::parse(R"({
  "resolution": [128, 128],
  "camera": { "position": [0.0, 2.2, 1.3], "target": [0, 0, 0], "fov_y_deg": 45 },
  "meshes": [ { "name": "floor", "procedural": "plane", "transform": { "scale": 2 },
                "material": { "albedo": [0.5, 0.5, 0.5] } } ],
  "lights": [ { "type": "directional", "direction": [0.35, -1.0, 0.2], "intensity": 2.0 } ],
  "effects": ["shadow-maps"],
  "shadow_maps": { "resolution": 1024, "pcf_radius": 1 }
})");
}

}  // namespace

TEST(ShadowMaps, SphereOverPlaneShadowsTheAnalyticRegion) {
    const glm::vec3 centre(0.1f, 0.45f, -0.05f);
    const float radius = 0.2f;
    json j = floor_scene();
    j["meshes"].push_back({{"name", "ball"},
                           {"file", write_file("sphere.obj", sphere_obj(radius, 48, 96))},
                           {"transform", {{"translate", {centre.x, centre.y, centre.z}}}}});
    FrameRun run(scene_file("sphere", j), {});
    auto color = run.get<glm::vec4>("mesh_color");
    const Scene& s = run.scene;
    const glm::vec3 wi = -glm::normalize(glm::vec3(0.35f, -1.f, 0.2f));
    const float lit = 0.5f / 3.14159265f * 2.f * wi.y;  // albedo / pi * E * cos
    // Per sample point: -1 not on the floor (the ball, or off the plane), 0 lit, 1 shadowed.
    auto classify = [&](float x, float y) {
        Ray r = camera_ray(s, x, y);
        float tp = -r.o.y / r.d.y;
        if (!(tp > 0)) return -1;
        float ts = hit_sphere(r.o, r.d, centre, radius);
        if (ts > 0 && ts < tp) return -1;
        glm::vec3 p = r.o + tp * r.d;
        if (std::abs(p.x) > 1.f || std::abs(p.z) > 1.f) return -1;
        return hit_sphere(p, wi, centre, radius) > 0 ? 1 : 0;
    };
    int shadowed = 0, lit_px = 0, uncertain = 0;
    for (int y = 0; y < s.resolution.y; ++y)
        for (int x = 0; x < s.resolution.x; ++x) {
            // The analytic answer at the pixel's centre and its 8 neighbours' centres: where
            // they disagree the boundary passes within a pixel, and either answer is within a pixel.
            int c = classify(x + 0.5f, y + 0.5f);
            bool certain = c >= 0;
            for (int k = 0; k < 9 && certain; ++k) certain = classify(x + 0.5f + float(k % 3 - 1), y + 0.5f + float(k / 3 - 1)) == c;
            if (!certain) {
                uncertain += c >= 0;
                continue;
            }
            const glm::vec4 v = color[size_t(y) * s.resolution.x + x];
            ASSERT_GT(v.w, 0.5f) << "floor pixel " << x << "," << y << " not drawn";
            if (c == 1) {
                ++shadowed;
                EXPECT_LE(v.x, 1e-6f) << "pixel " << x << "," << y << " should lie in the sphere's shadow";
            } else {
                ++lit_px;
                EXPECT_NEAR(v.x, lit, 1e-4f * lit) << "pixel " << x << "," << y << " should be lit";
            }
        }
    EXPECT_GT(shadowed, 300);
    EXPECT_GT(lit_px, 5000);
    // The undecided band (shadow edge, ball silhouette, floor edge) is a few pixels wide.
    EXPECT_LT(uncertain, (shadowed + lit_px) / 10);
    // The map itself: the floor covers a large part of the fitted map (seen along the
    // light), and the proxies' layer is empty (no grooms).
    auto maps = download_shadow_maps(*run.ctx, run.renderer->resources());
    ASSERT_EQ(maps.maps, 1u);
    ASSERT_EQ(maps.resolution, 1024u);
    size_t drawn = 0, proxy = 0;
    for (size_t i = 0; i < size_t(1024) * 1024; ++i) {
        drawn += maps.depth[i] < 1.f;
        proxy += maps.depth[size_t(1024) * 1024 + i] < 1.f;
        ASSERT_GE(maps.depth[i], 0.f);
    }
    EXPECT_GT(drawn, size_t(1024) * 1024 / 5);
    EXPECT_EQ(proxy, 0u);
}

TEST(ShadowMaps, HairProxyDarkensTheFloorUnderTheGroomOnly) {
    json j = floor_scene();
    j["meshes"][0]["transform"] = {{"translate", {0, -0.45, 0}}, {"scale", 2}};
    j["camera"] = {{"position", {0, 0.9, 1.4}}, {"target", {0, -0.35, 0}}, {"fov_y_deg", 50}};
    j["grooms"] = json::parse(R"([{ "name": "hair", "procedural": { "style": "straight", "strands": 1024, "segments": 12, "length": 0.25 } }])");
    j["lights"] = json::parse(R"([{ "type": "directional", "direction": [0.1, -1, -0.15], "intensity": 2 },
                                  { "type": "environment", "color": [0.2, 0.2, 0.2] }])");
    FrameRun with(scene_file("hair_on", j), {});
    FrameRun without(scene_file("hair_off", j), {"shadow_maps.hair=\"none\""});
    auto a = with.get<glm::vec4>("mesh_color"), b = without.get<glm::vec4>("mesh_color");
    ASSERT_EQ(a.size(), b.size());
    // The groom projected along the light onto the floor.
    const float floor_y = -0.45f;
    const glm::vec3 d = glm::normalize(glm::vec3(0.1f, -1.f, -0.15f));
    std::vector<glm::vec2> shadow;
    for (auto& p : with.assets.grooms[0].positions) {
        glm::vec3 q = p + d * ((floor_y - p.y) / d.y);
        shadow.push_back({q.x, q.z});
    }
    const Scene& s = with.scene;
    int far = 0, under = 0;
    for (int y = 0; y < s.resolution.y; ++y)
        for (int x = 0; x < s.resolution.x; ++x) {
            size_t i = size_t(y) * s.resolution.x + x;
            ASSERT_EQ(a[i].w, b[i].w);
            if (a[i].w < 0.5f) continue;
            Ray r = camera_ray(s, x + 0.5f, y + 0.5f);
            glm::vec3 p = r.o + r.d * ((floor_y - r.o.y) / r.d.y);
            float nearest = 1e30f;
            int close = 0;
            for (auto& q : shadow) {
                float dist = glm::length(glm::vec2(p.x, p.z) - q);
                nearest = std::min(nearest, dist);
                close += dist < 0.005f;
            }
            for (int c = 0; c < 3; ++c) ASSERT_LE(a[i][c], b[i][c]) << "pixel " << x << "," << y << " got brighter";
            // Beyond the proxy's reach (2 voxels of 1 cm and the PCF footprint) nothing changes.
            if (nearest > 0.05f) {
                ++far;
                ASSERT_EQ(a[i], b[i]) << "pixel " << x << "," << y << " is " << nearest << " m from the groom's shadow";
            }
            // Under dense hair the key light is gone: only the environment's term is left (a
            // tap within 5 mm + 3 mm of a vertex lies inside its 1 cm-dilated voxels).
            if (close >= 3) {
                ++under;
                EXPECT_LT(a[i].x, 0.5f * b[i].x) << "pixel " << x << "," << y << " under the groom";
                EXPECT_NEAR(a[i].x, 0.5f * 0.2f, 1e-5f) << "pixel " << x << "," << y << ": environment only";
            }
        }
    EXPECT_GT(far, 3000);
    EXPECT_GT(under, 100);
    EXPECT_EQ(without.renderer->effect_report()["shadow-maps"]["proxy_triangles"], 0);
    EXPECT_GT(with.renderer->effect_report()["shadow-maps"]["proxy_triangles"].get<int>(), 100);
}

TEST(ShadowMaps, SculptedProxyReplacesTheGeneratedOne) {
    json j = floor_scene();
    j["meshes"][0]["transform"] = {{"translate", {0, -0.45, 0}}, {"scale", 2}};
    j["grooms"] = json::parse(R"([{ "name": "hair", "procedural": { "style": "straight", "strands": 256, "length": 0.2 } }])");
    j["lights"] = json::parse(R"([{ "type": "directional", "direction": [0, -1, 0], "intensity": 2 }])");
    // A box beside the groom, not around it: only its footprint is shadowed.
    const glm::vec3 lo(0.4f, 0.f, 0.2f), hi(0.6f, 0.1f, 0.4f);
    j["shadow_maps"]["proxies"] = {{{"groom", "hair"}, {"file", write_file("box.obj", box_obj(lo, hi))}}};
    FrameRun run(scene_file("sculpted", j), {});
    auto c = run.get<glm::vec4>("mesh_color");
    const Scene& s = run.scene;
    int inside = 0, outside = 0;
    const float lit = 0.5f / 3.14159265f * 2.f;
    for (int y = 0; y < s.resolution.y; ++y)
        for (int x = 0; x < s.resolution.x; ++x) {
            size_t i = size_t(y) * s.resolution.x + x;
            if (c[i].w < 0.5f) continue;
            Ray r = camera_ray(s, x + 0.5f, y + 0.5f);
            glm::vec3 p = r.o + r.d * ((-0.45f - r.o.y) / r.d.y);
            float margin = 0.03f;  // a pixel's footprint and the PCF taps
            bool in = p.x > lo.x + margin && p.x < hi.x - margin && p.z > lo.z + margin && p.z < hi.z - margin;
            bool out = p.x < lo.x - margin || p.x > hi.x + margin || p.z < lo.z - margin || p.z > hi.z + margin;
            if (in) {
                ++inside;
                EXPECT_LE(c[i].x, 1e-6f) << "pixel " << x << "," << y;
            } else if (out) {
                ++outside;
                EXPECT_NEAR(c[i].x, lit, 1e-4f) << "pixel " << x << "," << y << ": the groom itself casts nothing now";
            }
        }
    EXPECT_GT(inside, 20);
    EXPECT_GT(outside, 3000);
    auto& rep = run.renderer->effect_report()["shadow-maps"]["proxies"];
    ASSERT_EQ(rep.size(), 1u);
    EXPECT_EQ(rep[0]["triangles"], 12);

    j["shadow_maps"]["proxies"][0]["file"] = "/nonexistent/proxy.obj";
    std::string file = scene_file("missing_proxy", j);
    try {
        FrameRun bad(file, {});
        FAIL() << "a missing proxy file must be refused";
    } catch (const Error& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find(file), std::string::npos) << msg;
        EXPECT_NE(msg.find("shadow_maps.proxies[0].file"), std::string::npos) << msg;
    }
}

TEST(ShadowMaps, PassOnlyWhenListedAndBeforeMeshShade) {
    const std::string small = strandlab::test::scene_path("small.json");
    FrameRun off(small, {"resolution=32,32"});
    auto names = off.renderer->graph().pass_names();
    EXPECT_EQ(std::count(names.begin(), names.end(), "shadow_map"), 0);
    FrameRun on(small, {"resolution=32,32", "effects=[\"shadow-maps\",\"skin-shadows\"]"});
    names = on.renderer->graph().pass_names();
    auto at = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
    ASSERT_EQ(std::count(names.begin(), names.end(), "shadow_map"), 1);
    EXPECT_LT(at("shadow_map"), at("mesh_shade"));
    // small.json: one directional key light gets a map; its point light casts no shadows.
    EXPECT_EQ(on.renderer->effect_report()["shadow-maps"]["maps"], 1);
    // With skin-shadows the head the hair attaches to takes the volume's shadow, not the proxy's.
    auto recv = on.get<uint32_t>("shadow_receiver");
    ASSERT_EQ(recv.size(), on.assets.meshes[0].triangle_count());
    for (uint32_t f : recv) ASSERT_EQ(f & shader::SHADOW_RECEIVES_HAIR, 0u);
}
