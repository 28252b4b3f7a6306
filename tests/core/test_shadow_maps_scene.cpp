// The scene side of shadow maps: the `shadow_maps` object (strict keys, refused without the
// effect, proxies naming grooms), the procedural floor and shoulders, and the shadow proxy
// generated from a groom's strands (closed, outward, enclosing every strand vertex).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"
#include "pipeline/core/scene.h"
#include "scene_error.h"
#include "pipeline/core/shadow_proxy.h"

using namespace strandlab;
using nlohmann::json;

namespace {

const char* kWhere = "scenes/shadow_test.json";

json doc() {
    return json::parse(R"({
  "meshes": [ { "name": "head", "procedural": "head" },
              { "name": "floor", "procedural": "plane", "transform": { "translate": [0, -0.4, 0], "scale": 2 } } ],
  "grooms": [ { "name": "hair", "attach_to": "head", "procedural": { "strands": 64 } } ],
  "lights": [ { "type": "directional", "direction": [0, -1, 0] } ],
  "effects": ["shadow-maps"],
  "shadow_maps": { "resolution": 512, "pcf_radius": 2, "hair": "proxy", "proxy_voxel": 0.02,
                   "proxies": [ { "groom": "hair", "file": "proxy.obj", "transform": { "scale": 1.1 } } ] }
})");
}

std::string error_of(const json& d) { return test::scene_error(d, kWhere); }

void expect_error(const json& d, const std::string& key) {
    std::string msg = error_of(d);
    ASSERT_FALSE(msg.empty()) << "expected an error about " << key;
    EXPECT_EQ(msg.rfind(std::string(kWhere) + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << "'" << key << "' not in: " << msg;
}

// Closed and consistently oriented (every directed edge once, its reverse once, by position:
// the proxy's faces do not share vertices); returns the signed volume.
double closed_volume(const Mesh& m) {
    auto key = [](const glm::vec3& p) { return std::make_tuple(std::lround(p.x * 1e5), std::lround(p.y * 1e5), std::lround(p.z * 1e5)); };
    std::map<std::pair<decltype(key(glm::vec3())), decltype(key(glm::vec3()))>, int> edges;
    double volume = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        glm::vec3 p[3] = {m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]], m.positions[m.indices[3 * t + 2]]};
        for (int k = 0; k < 3; ++k) edges[{key(p[k]), key(p[(k + 1) % 3])}]++;
        volume += glm::dot(p[0], glm::cross(p[1], p[2])) / 6.0;
    }
    for (const auto& [e, n] : edges) {
        auto back = edges.find({e.second, e.first});
        const int reverse = back == edges.end() ? 0 : back->second;
        EXPECT_EQ(n, reverse) << "an edge is open or used twice the same way";
        if (n != reverse) break;
    }
    return volume;
}

// Inside by ray parity along a direction no voxel face or edge is parallel to.
bool inside(const Mesh& m, glm::vec3 o) {
    const glm::vec3 d = glm::normalize(glm::vec3(1.f, 0.0137f, 0.0291f));
    int hits = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        glm::vec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
        float det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-12f) continue;
        glm::vec3 tv = o - a;
        float u = glm::dot(tv, pv) / det;
        glm::vec3 qv = glm::cross(tv, e1);
        float v = glm::dot(d, qv) / det, s = glm::dot(e2, qv) / det;
        if (u >= 0 && v >= 0 && u + v <= 1 && s > 0) ++hits;
    }
    return hits % 2 == 1;
}

}  // namespace

TEST(ShadowMapsScene, ParsesItsObject) {
    Scene s = parse_scene(doc(), kWhere);
    EXPECT_TRUE(s.has_effect("shadow-maps"));
    EXPECT_EQ(s.shadow_maps.resolution, 512u);
    EXPECT_EQ(s.shadow_maps.pcf_radius, 2u);
    EXPECT_EQ(s.shadow_maps.hair, "proxy");
    EXPECT_FLOAT_EQ(s.shadow_maps.proxy_voxel, 0.02f);
    ASSERT_EQ(s.shadow_maps.proxies.size(), 1u);
    EXPECT_EQ(s.shadow_maps.proxies[0].groom, "hair");
    EXPECT_EQ(s.shadow_maps.proxies[0].file.filename(), "proxy.obj");
    EXPECT_EQ(s.shadow_maps.proxies[0].file.parent_path().filename(), "scenes");  // relative to the scene
    EXPECT_FLOAT_EQ(s.shadow_maps.proxies[0].transform.scale, 1.1f);
    EXPECT_EQ(s.meshes[1].procedural, "plane");
    // Defaults without the object.
    json d = doc();
    d.erase("shadow_maps");
    Scene t = parse_scene(d, kWhere);
    EXPECT_EQ(t.shadow_maps.resolution, 1024u);
    EXPECT_EQ(t.shadow_maps.hair, "proxy");
    EXPECT_TRUE(t.shadow_maps.proxies.empty());
}

TEST(ShadowMapsScene, BadEntriesNameTheirKey) {
    json d = doc();
    d["effects"] = json::array();
    expect_error(d, "shadow_maps");  // given without the effect
    d = doc();
    d["shadow_maps"]["size"] = 4;
    expect_error(d, "'shadow_maps.size'");
    d = doc();
    d["shadow_maps"]["resolution"] = 8;
    expect_error(d, "shadow_maps.resolution");
    d = doc();
    d["shadow_maps"]["hair"] = "opacity";
    expect_error(d, "shadow_maps.hair");
    d = doc();
    d["shadow_maps"]["pcf_radius"] = 9;
    expect_error(d, "shadow_maps.pcf_radius");
    d = doc();
    d["shadow_maps"]["proxy_voxel"] = 0;
    expect_error(d, "shadow_maps.proxy_voxel");
    d = doc();
    d["shadow_maps"]["proxies"][0]["groom"] = "beard";
    expect_error(d, "shadow_maps.proxies[0].groom");
    d = doc();
    d["shadow_maps"]["proxies"][0].erase("file");
    expect_error(d, "shadow_maps.proxies[0]");
    d = doc();
    d["shadow_maps"]["proxies"][0]["file"] = "";
    expect_error(d, "shadow_maps.proxies[0].file");
    d = doc();
    d["shadow_maps"]["proxies"].push_back(d["shadow_maps"]["proxies"][0]);
    expect_error(d, "shadow_maps.proxies[1].groom");
    d = doc();
    d["meshes"][1]["procedural"] = "cube";
    expect_error(d, "meshes[1].procedural");
}

TEST(ShadowMapsScene, FloorAndShouldersAreClosedOrFlat) {
    Mesh plane = make_procedural_plane(4);
    plane.validate("plane");
    EXPECT_EQ(plane.triangle_count(), 32u);
    for (size_t t = 0; t < plane.triangle_count(); ++t) {
        glm::vec3 a = plane.positions[plane.indices[3 * t]], b = plane.positions[plane.indices[3 * t + 1]],
                  c = plane.positions[plane.indices[3 * t + 2]];
        EXPECT_GT(glm::cross(b - a, c - a).y, 0.f) << "triangle " << t << " must face +Y";
    }
    Bounds pb = plane.bounds();
    EXPECT_FLOAT_EQ(pb.lo.x, -0.5f);
    EXPECT_FLOAT_EQ(pb.hi.z, 0.5f);
    EXPECT_EQ(pb.lo.y, 0.f);
    EXPECT_EQ(pb.hi.y, 0.f);

    Mesh s = make_procedural_shoulders();
    s.validate("shoulders");
    const double pi = 3.14159265358979;
    double v = closed_volume(s), ellipsoid = 4.0 / 3.0 * pi * 0.2 * 0.09 * 0.12;
    EXPECT_GT(v, 0.97 * ellipsoid);  // outward, and the tessellation loses a little
    EXPECT_LT(v, ellipsoid);
    // Its top meets the procedural head's neck (which ends 0.22 m below the head centre).
    EXPECT_NEAR(s.bounds().hi.y, -0.18f, 1e-6f);
    EXPECT_GT(s.bounds().hi.y, -HeadShape{}.radii.y - HeadShape{}.neck_length);
}

TEST(ShadowMapsScene, GeneratedProxyEnclosesTheStrands) {
    ProceduralGroom p;
    p.strands = 300;
    p.segments = 12;
    p.length = 0.25f;
    Groom g = make_procedural_groom(p);
    ShadowProxyInfo info;
    Mesh m = make_shadow_proxy(g, 0.01f, 1, &info);
    m.validate("proxy");
    EXPECT_FLOAT_EQ(info.voxel, 0.01f);
    ASSERT_GT(m.triangle_count(), 100u);
    double v = closed_volume(m);
    EXPECT_GT(v, 0.0) << "outward-facing";
    // Every solid voxel is counted once: the enclosed volume is the solid voxels' volume.
    EXPECT_NEAR(v, double(info.solid_voxels) * 1e-6, 1e-3 * double(info.solid_voxels) * 1e-6);
    for (size_t i = 0; i < g.vertex_count(); i += 37) EXPECT_TRUE(inside(m, g.positions[i])) << "vertex " << i;
    // Below the lowest tips the proxy is empty.
    Bounds b = g.bounds();
    EXPECT_FALSE(inside(m, glm::vec3(0.f, b.lo.y - 0.05f, 0.f)));
    // Normals are the faces' own.
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        glm::vec3 a = m.positions[m.indices[3 * t]], bb = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        ASSERT_GT(glm::dot(glm::cross(bb - a, c - a), m.normals[m.indices[3 * t]]), 0.f);
    }
    // Too fine a voxel is coarsened to the grid limit, not refused.
    ShadowProxyInfo coarse;
    make_shadow_proxy(g, 1e-5f, 0, &coarse);
    EXPECT_GT(coarse.voxel, 1e-5f);
    EXPECT_LE(std::max({coarse.grid.x, coarse.grid.y, coarse.grid.z}), kShadowProxyMaxAxis);
    EXPECT_THROW(make_shadow_proxy(g, 0.f, 1), Error);
    EXPECT_THROW(make_shadow_proxy(Groom{}, 0.01f, 1), Error);
}
