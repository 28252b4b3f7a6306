// Scene parsing: strict keys, typed and ranged values, overrides, animation, matrices.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/core/error.h"
#include "pipeline/core/scene.h"
#include "scene_error.h"

using namespace strandlab;
using nlohmann::json;

namespace {

const char* kWhere = "scenes/scene_test.json";

// The example of SCENE.md, extended with a spot light.
json base_doc() {
    return json::parse(R"({
  "name": "hero", "units": "meters", "resolution": [1920, 1080], "frames": 1,
  "camera": { "position": [0.0, 1.65, 0.75], "target": [0.0, 1.62, 0.0], "up": [0, 1, 0],
              "fov_y_deg": 30, "near": 0.01, "far": 50 },
  "meshes": [
    { "name": "head", "procedural": "head", "transform": { "translate": [0, 1.5, 0], "scale": 1.0 },
      "material": { "albedo": [0.55, 0.42, 0.36] } } ],
  "grooms": [
    { "name": "hair", "attach_to": "head",
      "procedural": { "style": "wavy", "strands": 65536, "segments": 32, "length": 0.22, "seed": 1 },
      "material": { "melanin": 0.55, "melanin_redness": 0.15, "beta_m": 0.3, "beta_n": 0.3,
                    "alpha_deg": 2.0, "eta": 1.55, "radius": 4e-5,
                    "lobe_scale": { "R": 1.0, "TT": 0.5, "TRT": 2.0 } } },
    { "name": "guides", "file": "../assets/sintel/sintel_hair.tfx", "scale": 0.01,
      "followers": { "per_guide": 64, "radius": 0.004, "seed": 3 } } ],
  "lights": [
    { "type": "directional", "direction": [-0.4, -0.6, -0.7], "color": [1, 0.97, 0.92], "intensity": 3.0, "shadows": true },
    { "type": "point", "position": [0.5, 2.0, -0.8], "color": [1, 1, 1], "intensity": 4.0, "shadows": false },
    { "type": "environment", "color": [0.4, 0.45, 0.5], "intensity": 1.0 },
    { "type": "spot", "position": [0, 2, 1], "direction": [0, -1, -1], "angle_deg": 60 } ],
  "effects": ["lod", "occlusion-culling"]
})");
}

std::string error_of(const json& doc, const std::vector<std::string>& overrides = {}) {
    return test::scene_error(doc, kWhere, overrides);
}

// The error must start with the file and mention the key path.
void expect_error(const json& doc, const std::string& key, const std::vector<std::string>& overrides = {}) {
    std::string msg = error_of(doc, overrides);
    ASSERT_FALSE(msg.empty()) << "expected an error about " << key;
    EXPECT_EQ(msg.rfind(std::string(kWhere) + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << "'" << key << "' not in: " << msg;
}

template <typename F>
void expect_error_with(F&& edit, const std::string& key) {
    json d = base_doc();
    edit(d);
    expect_error(d, key);
}

}  // namespace

TEST(Scene, ParsesTheSceneMdExample) {
    Scene s = parse_scene(base_doc(), "/data/x/scenes/hero.json");
    EXPECT_EQ(s.name, "hero");
    EXPECT_EQ(s.resolution, glm::ivec2(1920, 1080));
    EXPECT_FLOAT_EQ(s.camera.fov_y_deg, 30.f);
    EXPECT_FLOAT_EQ(s.camera.position.at(0).y, 1.65f);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].procedural, "head");
    EXPECT_FLOAT_EQ(s.meshes[0].transform.translate.y, 1.5f);
    ASSERT_EQ(s.grooms.size(), 2u);
    ASSERT_TRUE(s.grooms[0].procedural.has_value());
    EXPECT_EQ(s.grooms[0].procedural->style, "wavy");
    EXPECT_EQ(s.grooms[0].procedural->strands, 65536u);
    EXPECT_EQ(s.grooms[0].procedural->segments, 32u);
    EXPECT_FLOAT_EQ(s.grooms[0].material.melanin, 0.55f);
    EXPECT_FLOAT_EQ(s.grooms[0].material.lobe_scale.y, 0.5f);
    EXPECT_FLOAT_EQ(s.grooms[0].material.lobe_scale.z, 2.f);
    EXPECT_EQ(s.grooms[0].attach_to, "head");
    EXPECT_FALSE(s.grooms[1].procedural.has_value());
    // Relative paths resolve against the scene file's folder.
    EXPECT_EQ(s.grooms[1].file, std::filesystem::path("/data/x/assets/sintel/sintel_hair.tfx"));
    EXPECT_FLOAT_EQ(s.grooms[1].scale, 0.01f);
    EXPECT_EQ(s.grooms[1].followers.per_guide, 64u);
    EXPECT_EQ(s.grooms[1].followers.seed, 3u);
    ASSERT_EQ(s.lights.size(), 4u);
    EXPECT_EQ(s.lights[0].type, LightType::Directional);
    EXPECT_EQ(s.lights[1].type, LightType::Point);
    EXPECT_FALSE(s.lights[1].shadows);
    EXPECT_EQ(s.lights[2].type, LightType::Environment);
    EXPECT_EQ(s.lights[3].type, LightType::Spot);
    EXPECT_TRUE(s.has_effect("lod"));
    EXPECT_FALSE(s.has_effect("simulation"));
    EXPECT_EQ(s.json, base_doc());
}

TEST(Scene, DefaultsComeFromTheStructs) {
    Scene s = parse_scene(json::object(), "dir/empty.json");
    EXPECT_EQ(s.name, "empty");
    EXPECT_EQ(s.resolution, glm::ivec2(1920, 1080));
    EXPECT_EQ(s.frames, 1u);
    EXPECT_FLOAT_EQ(s.camera.far, 50.f);
    json d = json::parse(R"({"grooms": [{"procedural": {}}], "lights": [{"type": "spot"}]})");
    s = parse_scene(d, "dir/d.json");
    EXPECT_EQ(s.grooms[0].procedural->style, "straight");
    EXPECT_EQ(s.grooms[0].procedural->strands, 4096u);
    EXPECT_FLOAT_EQ(s.grooms[0].material.beta_m, 0.3f);
    EXPECT_FLOAT_EQ(s.grooms[0].material.radius, 4e-5f);
    EXPECT_FLOAT_EQ(s.lights[0].angle_deg, 30.f);
    EXPECT_TRUE(s.lights[0].shadows);
}

TEST(Scene, UnknownKeysNameTheirPath) {
    json d = base_doc();
    d["grooms"][0]["materal"] = json::object();
    std::string msg = error_of(d);
    EXPECT_EQ(msg.rfind(std::string(kWhere) + ": key path 'grooms[0].materal' is not a known key (known: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("material"), std::string::npos);

    expect_error_with([](json& d) { d["camra"] = 1; }, "'camra'");
    expect_error_with([](json& d) { d["camera"]["fov"] = 1; }, "'camera.fov'");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["melanim"] = 1; }, "'grooms[0].material.melanim'");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["lobe_scale"]["TR"] = 1; }, "grooms[0].material.lobe_scale.TR");
    expect_error_with([](json& d) { d["grooms"][0]["procedural"]["count"] = 1; }, "grooms[0].procedural.count");
    expect_error_with([](json& d) { d["grooms"][1]["followers"]["per"] = 1; }, "grooms[1].followers.per");
    expect_error_with([](json& d) { d["meshes"][0]["transform"]["rotate"] = 1; }, "meshes[0].transform.rotate");
    expect_error_with([](json& d) { d["meshes"][0]["material"]["color"] = 1; }, "meshes[0].material.color");
    // Keys depend on the light type: a directional light has no cone angle.
    expect_error_with([](json& d) { d["lights"][0]["angle_deg"] = 10; }, "lights[0].angle_deg");
    expect_error_with([](json& d) { d["lights"][2]["position"] = {0, 0, 0}; }, "lights[2].position");
    expect_error_with([](json& d) { d["camera"]["position"] = {{"keys", {{0, {0, 1, 1}}}}, {"key", 1}}; },
                      "camera.position.key");
}

TEST(Scene, WrongTypesAndNonFiniteValues) {
    expect_error_with([](json& d) { d["resolution"] = "big"; }, "resolution");
    expect_error_with([](json& d) { d["resolution"] = {256}; }, "resolution");
    expect_error_with([](json& d) { d["camera"]["fov_y_deg"] = "wide"; }, "camera.fov_y_deg");
    expect_error_with([](json& d) { d["camera"]["fov_y_deg"] = NAN; }, "camera.fov_y_deg");
    expect_error_with([](json& d) { d["camera"]["position"] = {0, NAN, 1}; }, "camera.position[1]");
    expect_error_with([](json& d) { d["camera"]["target"] = {0, 1}; }, "camera.target");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["eta"] = INFINITY; }, "grooms[0].material.eta");
    expect_error_with([](json& d) { d["lights"][0]["shadows"] = 1; }, "lights[0].shadows");
    expect_error_with([](json& d) { d["grooms"][0]["procedural"]["strands"] = 10.5; }, "grooms[0].procedural.strands");
    expect_error_with([](json& d) { d["grooms"] = json::object(); }, "grooms");
    expect_error_with([](json& d) { d["effects"] = "lod"; }, "effects");
    expect_error_with([](json& d) { d["meshes"][0] = 3; }, "meshes[0]");
    expect_error_with([](json& d) { d["units"] = "inches"; }, "units");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["dual_scattering"] = "yes"; },
                      "grooms[0].material.dual_scattering: must be true, false or");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["dual_scattering"] = {{"density", 1}}; },
                      "grooms[0].material.dual_scattering");
}

// Dual scattering: a bool or an object; densities in [0, 1], both ends allowed (0 turns the
// term off, 1 is the paper's upper end).
TEST(Scene, DualScatteringSwitchAndDensities) {
    json d = base_doc();
    d["grooms"][0]["material"]["dual_scattering"] = {{"forward_density", 0.0}, {"back_density", 1.0}};
    Scene s = parse_scene(d, kWhere, {});
    EXPECT_TRUE(s.grooms[0].material.dual_scattering);
    EXPECT_EQ(s.grooms[0].material.ds_forward_density, 0.f);
    EXPECT_EQ(s.grooms[0].material.ds_back_density, 1.f);
    d["grooms"][0]["material"]["dual_scattering"] = false;
    EXPECT_FALSE(parse_scene(d, kWhere, {}).grooms[0].material.dual_scattering);
    for (double v : {-0.1, 1.5})
        expect_error_with([&](json& j) { j["grooms"][0]["material"]["dual_scattering"] = {{"back_density", v}}; },
                          "grooms[0].material.dual_scattering.back_density");
}

TEST(Scene, ImpossibleValues) {
    expect_error_with([](json& d) { d["resolution"] = {0, 256}; }, "resolution[0]");
    expect_error_with([](json& d) { d["resolution"] = {256, -4}; }, "resolution[1]");
    expect_error_with([](json& d) { d["frames"] = 0; }, "frames");
    for (double fov : {0.0, 180.0, -10.0, 200.0})
        expect_error_with([&](json& d) { d["camera"]["fov_y_deg"] = fov; }, "camera.fov_y_deg");
    expect_error_with([](json& d) { d["camera"]["near"] = 60; }, "camera");
    expect_error_with([](json& d) { d["camera"]["near"] = 0; }, "camera.near");
    expect_error_with([](json& d) { d["camera"]["far"] = 0.01; }, "camera");
    for (double b : {-0.1, 1.5}) {
        expect_error_with([&](json& d) { d["grooms"][0]["material"]["beta_m"] = b; }, "grooms[0].material.beta_m");
        expect_error_with([&](json& d) { d["grooms"][0]["material"]["beta_n"] = b; }, "grooms[0].material.beta_n");
    }
    expect_error_with([](json& d) { d["grooms"][0]["material"]["melanin"] = -1; }, "grooms[0].material.melanin");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["radius"] = 0; }, "grooms[0].material.radius");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["radius"] = -1e-5; }, "grooms[0].material.radius");
    expect_error_with([](json& d) { d["grooms"][0]["material"]["sigma_a"] = {0.1, -1, 0}; }, "grooms[0].material.sigma_a");
    expect_error_with([](json& d) { d["grooms"][0]["procedural"]["strands"] = 0; }, "grooms[0].procedural.strands");
    expect_error_with([](json& d) { d["grooms"][0]["procedural"]["segments"] = 0; }, "grooms[0].procedural.segments");
    expect_error_with([](json& d) { d["grooms"][0]["procedural"]["segments"] = 256; }, "grooms[0].procedural.segments");
    expect_error_with([](json& d) { d["grooms"][0]["procedural"]["length"] = 0; }, "grooms[0].procedural.length");
    expect_error_with([](json& d) { d["grooms"][1]["followers"]["radius"] = 0; }, "grooms[1].followers.radius");
    expect_error_with([](json& d) { d["grooms"][1]["scale"] = -1; }, "grooms[1].scale");
    expect_error_with([](json& d) { d["meshes"][0]["transform"]["scale"] = 0; }, "meshes[0].transform.scale");
    expect_error_with([](json& d) { d["lights"][0]["intensity"] = -1; }, "lights[0].intensity");
    expect_error_with([](json& d) { d["lights"][0]["color"] = {1, -1, 1}; }, "lights[0].color");
    for (double a : {0.0, 180.5, -5.0})
        expect_error_with([&](json& d) { d["lights"][3]["angle_deg"] = a; }, "lights[3].angle_deg");
    json ok = base_doc();
    ok["lights"][3]["angle_deg"] = 180;
    EXPECT_EQ(error_of(ok), "");
}

TEST(Scene, StructuralErrors) {
    expect_error_with([](json& d) { d["lights"][0]["type"] = "area"; }, "lights[0].type");
    expect_error_with([](json& d) { d["lights"][0].erase("type"); }, "lights[0]");
    expect_error_with([](json& d) { d["lights"][0]["direction"] = {0, 0, 0}; }, "lights[0].direction");
    expect_error_with([](json& d) { d["lights"][3]["direction"] = {{"keys", {{0, {0, -1, 0}}, {5, {0, 0, 0}}}}}; },
                      "lights[3].direction.keys[1][1]");
    expect_error_with([](json& d) { d["effects"].push_back("raytracing"); }, "effects[2]");
    expect_error_with([](json& d) { d["effects"].push_back("lod"); }, "effects[2]");
    expect_error_with([](json& d) { d["grooms"][0]["file"] = "x.hair"; }, "grooms[0]");
    expect_error_with([](json& d) { d["grooms"][1].erase("file"); }, "grooms[1]");
    expect_error_with([](json& d) { d["grooms"][0]["procedural"]["style"] = "dreadlocks"; }, "grooms[0].procedural.style");
    expect_error_with([](json& d) { d["grooms"][0]["attach_to"] = "body"; }, "grooms[0].attach_to");
    expect_error_with([](json& d) { d["grooms"][1]["name"] = "hair"; }, "grooms[1]");
    expect_error_with([](json& d) { d["meshes"].push_back(d["meshes"][0]); }, "meshes[1]");
    expect_error_with([](json& d) { d["meshes"][0]["procedural"] = "cube"; }, "meshes[0].procedural");
    expect_error_with([](json& d) { d["meshes"][0]["file"] = "head.obj"; }, "meshes[0]");
    expect_error_with([](json& d) { d["camera"]["up"] = {0, 0, 0}; }, "camera.up");
    expect_error_with([](json& d) { d["camera"]["position"] = {{"keys", {{0, {0, 1, 1}}, {0, {0, 2, 1}}}}}; },
                      "camera.position.keys[1]");
    expect_error_with([](json& d) { d["camera"]["position"] = {{"keys", json::array()}}; }, "camera.position.keys");
    expect_error_with([](json& d) { d["camera"]["position"] = {{"keys", {{0, 1, 2}}}}; }, "camera.position.keys[0]");
}

TEST(Scene, ProceduralStyles) {
    // Every style the generator knows parses (the facial ones included); an unknown one is
    // rejected with the list.
    for (const char* style : {"straight", "wavy", "curly", "fur", "beard", "eyebrows"}) {
        json d = base_doc();
        d["grooms"][0]["procedural"]["style"] = style;
        EXPECT_EQ(error_of(d), "") << style;
    }
    json d = base_doc();
    d["grooms"][0]["procedural"]["style"] = "moustache";
    EXPECT_NE(error_of(d).find("(known: straight, wavy, curly, fur, beard, eyebrows)"), std::string::npos) << error_of(d);
}

TEST(Scene, Overrides) {
    Scene s = parse_scene(base_doc(), kWhere,
                          {"resolution=256,256", "camera.fov_y_deg=20", "lights[0].intensity=2",
                           "grooms[0].procedural.style=curly", "camera.position=[0,1,2]", "lights[1].shadows=true"});
    EXPECT_EQ(s.resolution, glm::ivec2(256, 256));
    EXPECT_FLOAT_EQ(s.camera.fov_y_deg, 20.f);
    EXPECT_FLOAT_EQ(s.lights[0].intensity, 2.f);
    EXPECT_EQ(s.grooms[0].procedural->style, "curly");
    EXPECT_EQ(s.camera.position.at(0), glm::vec3(0, 1, 2));
    EXPECT_TRUE(s.lights[1].shadows);
    // The document records what was rendered.
    EXPECT_EQ(s.json["resolution"], json::array({256, 256}));
    EXPECT_EQ(s.json["camera"]["fov_y_deg"], 20);

    // A typo in the last key is created, then rejected like a typo in the file.
    expect_error(base_doc(), "'camera.fovy'", {"camera.fovy=20"});
    // A path through something missing is an error of the override itself.
    expect_error(base_doc(), "camera.lens", {"camera.lens.fov=3"});
    expect_error(base_doc(), "lights[7]", {"lights[7].intensity=1"});
    expect_error(base_doc(), "resolution[0]", {"resolution[0].x=1"});
    expect_error(base_doc(), "frames", {"frames=abc"});
    expect_error(base_doc(), "frames", {"frames=0"});
    expect_error(base_doc(), "nothing", {"nothing"});
    expect_error(base_doc(), "[x]", {"lights[x].intensity=1"});
}

TEST(Scene, ApplyOverrideValueParsing) {
    json d = {{"a", {{"b", json::array({1, 2, 3})}}}};
    apply_override(d, "a.b[1]=5", "f.json");
    EXPECT_EQ(d["a"]["b"][1], 5);
    apply_override(d, "a.c=1.5,-2,3e1", "f.json");
    EXPECT_EQ(d["a"]["c"], json::array({1.5, -2, 30.0}));
    apply_override(d, "a.s=hello, world", "f.json");
    EXPECT_EQ(d["a"]["s"], "hello, world");
    apply_override(d, "a.o={\"x\": [1]}", "f.json");
    EXPECT_EQ(d["a"]["o"]["x"][0], 1);
    apply_override(d, "a.e=", "f.json");
    EXPECT_EQ(d["a"]["e"], "");
    EXPECT_THROW(apply_override(d, "a.b[3]=1", "f.json"), Error);
}

TEST(Scene, LoadSceneReportsFileProblems) {
    auto dir = std::filesystem::temp_directory_path() / "strandlab_test_scene";
    std::filesystem::create_directories(dir);
    auto bad = dir / "broken.json";
    std::ofstream(bad) << "{ \"name\": \"x\", }";
    try {
        load_scene(bad);
        FAIL() << "invalid JSON must throw";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ": ", 0), 0u) << e.what();
    }
    try {
        load_scene(dir / "missing.json");
        FAIL() << "a missing file must throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos);
    }
    auto good = dir / "good.json";
    std::ofstream(good) << base_doc().dump();
    Scene s = load_scene(good, {"frames=3"});
    EXPECT_EQ(s.frames, 3u);
    EXPECT_EQ(s.path, good);
    EXPECT_EQ(s.grooms[1].file, (dir / "../assets/sintel/sintel_hair.tfx").lexically_normal());
    std::filesystem::remove_all(dir);
}

TEST(Animated, InterpolatesLinearlyAndHolds) {
    Animated<float> a;
    a.keys = {{0.f, 0.f}, {10.f, 1.f}, {20.f, 5.f}};
    EXPECT_FLOAT_EQ(a.at(-3.f), 0.f);
    EXPECT_FLOAT_EQ(a.at(5.f), 0.5f);
    EXPECT_FLOAT_EQ(a.at(10.f), 1.f);
    EXPECT_FLOAT_EQ(a.at(15.f), 3.f);
    EXPECT_FLOAT_EQ(a.at(99.f), 5.f);
    EXPECT_TRUE(a.animated());
    Animated<float> c(2.f);
    EXPECT_FALSE(c.animated());
    EXPECT_FLOAT_EQ(c.at(7.f), 2.f);

    json d = base_doc();
    d["frames"] = 48;
    d["camera"]["position"] = json::parse(R"({"keys": [[0, [0, 1.6, 0.8]], [47, [0.3, 1.6, 0.7]]]})");
    Scene s = parse_scene(d, kWhere);
    ASSERT_TRUE(s.camera.position.animated());
    glm::vec3 mid = s.camera.position.at(23.5f);
    EXPECT_NEAR(mid.x, 0.15f, 1e-6f);
    EXPECT_NEAR(mid.z, 0.75f, 1e-6f);
    EXPECT_EQ(s.camera.position.at(100.f), glm::vec3(0.3f, 1.6f, 0.7f));
}

TEST(Scene, CameraMatricesAreVulkanClipSpace) {
    Scene s = parse_scene(base_doc(), kWhere, {"camera.position=[0,1,2]", "camera.target=[0,1,0]", "resolution=200,100"});
    CameraMatrices m = camera_matrices(s, 0.f);
    EXPECT_EQ(m.eye, glm::vec3(0, 1, 2));
    auto ndc = [&](glm::vec3 p) {
        glm::vec4 c = m.view_proj * glm::vec4(p, 1.f);
        return glm::vec3(c) / c.w;
    };
    glm::vec3 c = ndc({0, 1, 0});
    EXPECT_NEAR(c.x, 0.f, 1e-6f);
    EXPECT_NEAR(c.y, 0.f, 1e-6f);
    // +y world (up) is -y in NDC; depth runs 0 at near to 1 at far.
    EXPECT_LT(ndc({0, 1.1f, 0}).y, 0.f);
    EXPECT_GT(ndc({0.1f, 1, 0}).x, 0.f);
    EXPECT_NEAR(ndc({0, 1, 2 - s.camera.near}).z, 0.f, 1e-5f);
    EXPECT_NEAR(ndc({0, 1, 2 - s.camera.far}).z, 1.f, 1e-5f);
    // The top edge of the view at distance 2 is at tan(fov/2)*2; the right edge twice that (aspect 2).
    float h = 2.f * std::tan(glm::radians(30.f) * 0.5f);
    EXPECT_NEAR(ndc({0, 1 + h, 0}).y, -1.f, 1e-5f);
    EXPECT_NEAR(ndc({2 * h, 1, 0}).x, 1.f, 1e-5f);
}

TEST(Scene, LightAtAndTransforms) {
    Scene s = parse_scene(base_doc(), kWhere);
    LightAt d = light_at(s.lights[0], 0.f);
    EXPECT_NEAR(glm::length(d.direction), 1.f, 1e-6f);
    EXPECT_GT(glm::dot(d.direction, glm::vec3(-0.4f, -0.6f, -0.7f)), 0.99f * glm::length(glm::vec3(-0.4f, -0.6f, -0.7f)));
    EXPECT_NEAR(d.radiance.y, 0.97f * 3.f, 1e-6f);
    EXPECT_TRUE(d.shadows);
    LightAt p = light_at(s.lights[1], 0.f);
    EXPECT_EQ(p.position, glm::vec3(0.5f, 2.0f, -0.8f));
    EXPECT_FALSE(p.shadows);
    LightAt sp = light_at(s.lights[3], 0.f);
    EXPECT_NEAR(sp.cos_half_angle, std::cos(glm::radians(30.f)), 1e-6f);
    EXPECT_NEAR(sp.direction.y, -std::sqrt(0.5f), 1e-6f);

    Transform t;
    t.translate = {0, 1, 0};
    t.scale = 2.f;
    EXPECT_EQ(glm::vec3(t.matrix() * glm::vec4(1, 0, 0, 1)), glm::vec3(2, 1, 0));
    Transform r;
    r.rotate_deg = {90, 90, 0};  // X first: +y -> +z, then Y: +z -> +x
    glm::vec3 q = glm::vec3(r.matrix() * glm::vec4(0, 1, 0, 1));
    EXPECT_NEAR(q.x, 1.f, 1e-6f);
    EXPECT_NEAR(q.y, 0.f, 1e-6f);
    EXPECT_NEAR(q.z, 0.f, 1e-6f);
    EXPECT_EQ(known_effects().size(), 9u);
}

TEST(Scene, TraitsFollowTheListedEffects) {
    Scene s;
    FrameTraits none = s.traits();
    EXPECT_FALSE(none.hair_moves() || none.culls() || none.wind || none.skin_shadows);
    s.effects = {"wind"};  // wind drives the simulation
    EXPECT_TRUE(s.traits().hair_simulated && s.traits().wind);
    EXPECT_FALSE(s.traits().roots_skinned);
    s.effects = {"skinning", "hat-culling", "skin-shadows"};
    const FrameTraits t = s.traits();
    EXPECT_TRUE(t.roots_skinned && t.hair_moves() && !t.hair_simulated && !t.wind);
    EXPECT_TRUE(t.hat_culling && t.culls() && !t.occlusion_culling);
    EXPECT_TRUE(t.skin_shadows);
    s.effects = {"simulation", "occlusion-culling"};
    EXPECT_TRUE(s.traits().hair_simulated && !s.traits().wind && s.traits().occlusion_culling);
}
