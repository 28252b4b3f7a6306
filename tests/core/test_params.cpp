// The parameter table (pipeline/core/params.h, effect_params.h): the generic check of types,
// ranges and choices, and the effect sections' tables as the scene parser applies them.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/effect_params.h"
#include "pipeline/core/error.h"
#include "pipeline/core/params.h"
#include "pipeline/core/scene.h"
#include "scene_error.h"

using namespace strandlab;
using nlohmann::json;

namespace {

const ParamTable kTable = {
    integer("count", 4, 1, 64, "an integer"),
    real("spacing", 0.1, 0.0, 1.0, "a number in (0, 1]", true),
    real("bias", 2.0, 0.0, kUnbounded, "a number >= 0"),
    flag("on", true, "a flag"),
    choice("basis", "sh", {"sh", "sg"}, "a choice"),
    text("file", "", "any text"),
    vec3("gravity", {0.0, -9.81, 0.0}, -100.0, 100.0, "a vector"),
};

// The message of the error resolve_params throws, or "" when it accepts the overrides.
std::string error_of(const json& overrides) {
    try {
        resolve_params(kTable, overrides, param_error("method 'test'"));
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Params, DefaultsWhereNothingIsSet) {
    json v = resolve_params(kTable, json::object(), param_error("t"));
    EXPECT_EQ(v["count"], 4);
    EXPECT_DOUBLE_EQ(v["spacing"].get<double>(), 0.1);
    EXPECT_EQ(v["on"], true);
    EXPECT_EQ(v["basis"], "sh");
    EXPECT_EQ(v["gravity"][1].get<double>(), -9.81);
}

TEST(Params, AcceptsValuesInRangeAndNormalizesThem) {
    json v = resolve_params(kTable, {{"count", 64}, {"spacing", 1}, {"on", 0}, {"basis", "sg"}, {"bias", 0}},
                            param_error("t"));
    EXPECT_EQ(v["count"], 64);
    EXPECT_TRUE(v["spacing"].is_number_float());  // an integer given to a real becomes a real
    EXPECT_EQ(v["on"], false);                     // 0 and 1 are flags too
    EXPECT_EQ(v["basis"], "sg");
    EXPECT_EQ(resolve_params(kTable, {{"count", 8.0}}, param_error("t"))["count"], 8);  // an integral float
}

TEST(Params, RefusesValuesOutsideTheTableNamingTheOwnerAndKey) {
    struct Case {
        json overrides;
        const char* key;
        const char* says;
    };
    const std::vector<Case> cases = {
        {{{"count", 0}}, "'count'", "1..64"},
        {{{"count", 65}}, "'count'", "1..64"},
        {{{"count", 2.5}}, "'count'", "an integer"},
        {{{"count", "four"}}, "'count'", "an integer"},
        {{{"spacing", 0.0}}, "'spacing'", "(0, 1]"},  // the open end
        {{{"spacing", 1.5}}, "'spacing'", "(0, 1]"},
        {{{"bias", -1e-9}}, "'bias'", ">= 0"},
        {{{"bias", NAN}}, "'bias'", ""},
        {{{"on", 2}}, "'on'", "true or false"},
        {{{"on", "yes"}}, "'on'", "true or false"},
        {{{"basis", "zonal"}}, "'basis'", "sh | sg"},
        {{{"file", 3}}, "'file'", "a string"},
        {{{"gravity", {0, 1}}}, "'gravity'", "3 numbers"},
        {{{"gravity", {0, 1000, 0}}}, "'gravity'", "each [-100, 100]"},
        {{{"spacingg", 0.5}}, "'spacingg'", "parameters: count, spacing, bias, on, basis, file, gravity"},
    };
    for (const Case& c : cases) {
        const std::string msg = error_of(c.overrides);
        ASSERT_FALSE(msg.empty()) << c.overrides.dump();
        EXPECT_EQ(msg.rfind("method 'test': parameter ", 0), 0u) << msg;
        EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
        EXPECT_NE(msg.find(c.says), std::string::npos) << "'" << c.says << "' not in: " << msg;
    }
}

TEST(Params, RangeTextsDescribeTheRule) {
    EXPECT_EQ(integer("a", 1, 1, 64, "").range_text(), "1..64");
    EXPECT_EQ(real("a", 0.5, 0.0, 1.0, "", true).range_text(), "(0, 1]");
    EXPECT_EQ(real("a", 0.5, 0.0, INFINITY, "").range_text(), ">= 0");
    EXPECT_EQ(choice("a", "x", {"x", "y"}, "").range_text(), "x | y");
    EXPECT_EQ(flag("a", true, "").range_text(), "true | false");
}

// Every default of every section's table passes its own check.
TEST(Params, EverySectionsDefaultsAreValid) {
    for (const std::string& section : section_names())
        for (const Param& p : section_params(section))
            EXPECT_NO_THROW(check_param(p, p.default_value, [&](const std::string& k, const std::string& m) {
                fail("{}.{}: {}", section, k, m);
            })) << section << "." << p.name;
}

namespace {

// A scene with every effect section present and empty: the parser fills each from its table.
Scene scene_with_empty_sections() {
    json d = json::parse(R"({
      "name": "sections",
      "effects": ["simulation", "wind", "lod", "hat-culling", "motion-vectors", "shadow-maps", "skin-shadows"],
      "simulation": {}, "wind": {}, "lod": {}, "motion_vectors": {}, "shadow_maps": {}, "skin_shadows": {},
      "composition": {}, "hat": {"center": [0, 1.8, 0], "half_extents": [0.1, 0.1, 0.1]}
    })");
    return parse_scene(d, "sections.json");
}

}  // namespace

// The tables' defaults are the settings structs' defaults (a scene without a section, or a
// program that builds a Scene, gets the same values as one with the section left empty).
TEST(Params, SectionTablesMatchTheStructDefaults) {
    const Scene s = scene_with_empty_sections();
    const SimulationParams sim;
    EXPECT_EQ(s.simulation.substeps, sim.substeps);
    EXPECT_FLOAT_EQ(s.simulation.damping, sim.damping);
    EXPECT_FLOAT_EQ(s.simulation.air_drag, sim.air_drag);
    EXPECT_FLOAT_EQ(s.simulation.gravity.y, sim.gravity.y);
    EXPECT_FLOAT_EQ(s.simulation.frame_rate, sim.frame_rate);
    EXPECT_FLOAT_EQ(s.simulation.collision_margin, sim.collision_margin);
    EXPECT_EQ(s.simulation.sdf_resolution, sim.sdf_resolution);
    EXPECT_EQ(s.simulation.density_resolution, sim.density_resolution);
    EXPECT_EQ(s.simulation.state, sim.state);
    EXPECT_EQ(s.simulation.sdf_image, sim.sdf_image);
    EXPECT_EQ(s.simulation.sdf_gradient, sim.sdf_gradient);
    EXPECT_EQ(s.simulation.collision_skip, sim.collision_skip);
    EXPECT_EQ(s.simulation.wavefront_lanes, sim.wavefront_lanes);
    const Wind wind;
    ASSERT_TRUE(s.wind.has_value());
    EXPECT_FLOAT_EQ(s.wind->turbulence, wind.turbulence);
    EXPECT_FLOAT_EQ(s.wind->frequency, wind.frequency);
    const LodSettings lod;
    EXPECT_EQ(s.lod.max_strands, lod.max_strands);
    EXPECT_EQ(s.lod.min_strands, lod.min_strands);
    EXPECT_FLOAT_EQ(s.lod.tile_budget, lod.tile_budget);
    EXPECT_EQ(s.lod.global_cap, lod.global_cap);
    EXPECT_FLOAT_EQ(s.lod.skip_distance, lod.skip_distance);
    EXPECT_EQ(s.motion_vectors.full_precision, MotionVectorParams{}.full_precision);
    const ShadowMapSettings sm;
    EXPECT_EQ(s.shadow_maps.resolution, sm.resolution);
    EXPECT_EQ(s.shadow_maps.pcf_radius, sm.pcf_radius);
    EXPECT_FLOAT_EQ(s.shadow_maps.normal_offset, sm.normal_offset);
    EXPECT_EQ(s.shadow_maps.hair, sm.hair);
    EXPECT_FLOAT_EQ(s.shadow_maps.proxy_voxel, sm.proxy_voxel);
    EXPECT_EQ(s.shadow_maps.proxy_dilate, sm.proxy_dilate);
    const SkinShadowParams ss;
    EXPECT_EQ(s.skin_shadows.steps, ss.steps);
    EXPECT_EQ(s.skin_shadows.ao_directions, ss.ao_directions);
    EXPECT_EQ(s.skin_shadows.ao_steps, ss.ao_steps);
    EXPECT_FLOAT_EQ(s.skin_shadows.ao_distance, ss.ao_distance);
    EXPECT_FLOAT_EQ(s.skin_shadows.start_offset, ss.start_offset);
    EXPECT_EQ(s.skin_shadows.grid_resolution, ss.grid_resolution);
    const CompositionSettings c;
    EXPECT_FLOAT_EQ(s.composition.hair_bias, c.hair_bias);
    EXPECT_EQ(s.composition.facial_first, c.facial_first);
    EXPECT_FLOAT_EQ(s.composition.hair_depth_alpha, c.hair_depth_alpha);
    const Hat h;
    ASSERT_TRUE(s.hat.has_value());
    EXPECT_FLOAT_EQ(s.hat->sphere_radius, h.sphere_radius);
}

// An effect's key set through --set is checked by its table and named with its key path.
TEST(Params, EffectKeysSetOnTheCommandLineAreChecked) {
    json d = json::parse(R"({"name": "s", "effects": ["skin-shadows", "lod"]})");
    Scene s = parse_scene(d, "s.json", {"skin_shadows.ao_directions=0", "lod.tile_budget=500"});
    EXPECT_EQ(s.skin_shadows.ao_directions, 0u);
    EXPECT_FLOAT_EQ(s.lod.tile_budget, 500.f);
    for (const char* bad : {"skin_shadows.steps=0", "skin_shadows.ao_distance=0", "lod.tile_budget=-1",
                            "skin_shadows.grid_resolution=257"}) {
        const std::string msg = test::scene_error(d, "s.json", {bad});
        const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
        EXPECT_EQ(msg.rfind("s.json: ", 0), 0u) << msg;
        EXPECT_NE(msg.find(key), std::string::npos) << key << " not in: " << msg;
    }
    // A section of an effect the scene does not list is refused.
    json no = json::parse(R"({"name": "s", "skin_shadows": {"steps": 8}})");
    EXPECT_NE(test::scene_error(no, "s.json").find("no 'skin-shadows'"), std::string::npos);
}
