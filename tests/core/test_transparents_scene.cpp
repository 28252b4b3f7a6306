// The scene side of composition: `transparents` (glass panes and particle systems, strict
// keys per type, errors naming file and key), `composition` and a groom's `facial` flag.
#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/core/scene.h"
#include "scene_error.h"

using namespace strandlab;
using nlohmann::json;

namespace {

const char* kWhere = "scenes/transparent_test.json";

// Three grooms for the `facial` flag: head hair (false by default), eyebrows (true by their
// style), and a straight-style groom named "stubble" that the scene marks facial itself.
json doc() {
    return json::parse(R"({
  "meshes": [ { "name": "head", "procedural": "head" } ],
  "grooms": [ { "name": "hair", "attach_to": "head", "procedural": { "strands": 64 } },
              { "name": "brows", "attach_to": "head", "procedural": { "style": "eyebrows", "strands": 64 } },
              { "name": "stubble", "attach_to": "head", "facial": true, "procedural": { "strands": 64 } } ],
  "transparents": [
    { "name": "window", "type": "glass", "center": [0, 0, -1], "size": [2, 1], "rotate_deg": [0, 10, 0],
      "color": [0.1, 0.2, 0.3], "opacity": 0.3, "sort_bias": -0.1 },
    { "name": "smoke", "type": "particles", "center": [0, 0.1, 0], "extent": [0.2, 0.1, 0.2], "count": 100,
      "radius": 0.05, "softness": 0.1, "seed": 9, "opacity": 0.4 } ],
  "composition": { "hair_bias": 0.25, "facial_first": false, "hair_depth_alpha": 0.7 }
})");
}

std::string error_of(const json& d) { return test::scene_error(d, kWhere); }

}  // namespace

TEST(TransparentsScene, ParsesGlassParticlesAndComposition) {
    Scene s = parse_scene(doc(), kWhere);
    ASSERT_EQ(s.transparents.size(), 2u);
    const TransparentDesc& g = s.transparents[0];
    EXPECT_EQ(g.type, TransparentDesc::Type::Glass);
    EXPECT_EQ(g.size, glm::vec2(2, 1));
    EXPECT_FLOAT_EQ(g.rotate_deg.y, 10.f);
    EXPECT_FLOAT_EQ(g.opacity, 0.3f);
    EXPECT_FLOAT_EQ(g.sort_bias, -0.1f);
    const TransparentDesc& p = s.transparents[1];
    EXPECT_EQ(p.type, TransparentDesc::Type::Particles);
    EXPECT_EQ(p.count, 100u);
    EXPECT_FLOAT_EQ(p.radius, 0.05f);
    EXPECT_FLOAT_EQ(p.softness, 0.1f);
    EXPECT_EQ(p.seed, 9u);
    EXPECT_EQ(p.color, glm::vec3(1.f));  // default
    EXPECT_FLOAT_EQ(s.composition.hair_bias, 0.25f);
    EXPECT_FALSE(s.composition.facial_first);
    EXPECT_FLOAT_EQ(s.composition.hair_depth_alpha, 0.7f);
    // facial: explicit, or from the facial procedural styles.
    EXPECT_FALSE(s.grooms[0].facial);
    EXPECT_TRUE(s.grooms[1].facial);
    EXPECT_TRUE(s.grooms[2].facial);
}

TEST(TransparentsScene, DefaultsAreTheTalks) {
    Scene s = parse_scene(json::object(), kWhere);
    EXPECT_TRUE(s.transparents.empty());
    EXPECT_FLOAT_EQ(s.composition.hair_bias, 0.5f);
    EXPECT_TRUE(s.composition.facial_first);
}

TEST(TransparentsScene, ErrorsNameTheFileAndKey) {
    struct Case {
        const char* path;
        json value;
        const char* message;
    };
    const Case cases[] = {
        {"/transparents/0/type", "mirror", "transparents[0].type: unknown transparent type 'mirror' (known: glass, particles)"},
        {"/transparents/0/opacity", 1.5, "transparents[0].opacity: must be in [0, 1]"},
        {"/transparents/0/count", 10, "transparents[0].count: is a particles key; this transparent is glass"},
        {"/transparents/1/size", json::array({1, 1}), "transparents[1].size: is a glass key; this transparent is particles"},
        {"/transparents/1/count", 0, "transparents[1].count: must be an integer in [1, 4096]"},
        {"/transparents/1/name", "window", "transparents[1]: duplicate transparent name 'window'"},
        {"/transparents/0/size", json::array({1, -1}), "transparents[0].size[1]: must be > 0"},
        {"/transparents/0/colour", json::array({1, 1, 1}), "key path 'transparents[0].colour' is not a known key"},
        {"/composition/hair_depth_alpha", 0, "composition.hair_depth_alpha: must be a number (0, 1]"},
        {"/grooms/0/facial", "yes", "grooms[0].facial: must be true or false"},
    };
    for (const Case& c : cases) {
        json d = doc();
        d[json::json_pointer(c.path)] = c.value;
        std::string e = error_of(d);
        EXPECT_NE(e.find(kWhere), std::string::npos) << c.path << ": " << e;
        EXPECT_NE(e.find(c.message), std::string::npos) << c.path << ": " << e;
    }
    json d = doc();
    d["transparents"][0].erase("center");
    EXPECT_NE(error_of(d).find("transparents[0]: needs \"center\""), std::string::npos) << error_of(d);
    d = doc();
    d["transparents"][1]["count"] = 4096;
    d["transparents"].push_back(d["transparents"][1]);
    d["transparents"].push_back(d["transparents"][1]);
    d["transparents"].push_back(d["transparents"][1]);
    d["transparents"].push_back(d["transparents"][1]);
    for (int i = 2; i < 6; ++i) d["transparents"][i]["name"] = "smoke" + std::to_string(i);
    EXPECT_NE(error_of(d).find("quads (glass panes plus particles) exceed the 16384 allowed"), std::string::npos)
        << error_of(d);
}
