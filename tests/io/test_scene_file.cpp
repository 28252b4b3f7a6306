// The scene file as a loader (load_scene): inputs the fuzzer (tests/fuzz/fuzz_scene.cpp)
// found to escape as something other than a strandlab::Error naming the file.
#include <string>

#include "io/io_test_files.h"
#include "pipeline/core/scene.h"

namespace strandlab {
namespace {

using test::expect_file_error;
using test::TempDir;

std::string nested(size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(SceneFile, OverridesThatAreNotUtf8AreClearErrors) {
    TempDir dir;
    const auto file = dir.write_text("scene.json", "{}");
    // Was nlohmann::json::type_error 316 from the error message's dump() of the value.
    expect_file_error([&] { load_scene(file, {"frames=\xff\xfe"}); }, file, "is not valid UTF-8");
    // Was accepted, then every later dump() of the scene (outputs, bake hash) threw.
    expect_file_error([&] { load_scene(file, {"name=caf\xe9"}); }, file, "is not valid UTF-8");
    expect_file_error([&] { load_scene(file, {"na\xc3me=1"}); }, file, "is not valid UTF-8");
    // UTF-8 itself is fine.
    EXPECT_EQ(load_scene(file, {"name=caf\xc3\xa9"}).name, "caf\xc3\xa9");
}

TEST(SceneFile, OverrideIndexOutOfRangeIsAClearError) {
    TempDir dir;
    const auto file = dir.write_text("scene.json", R"({"lights": [{"type": "environment"}]})");
    // Was std::out_of_range from std::stol.
    expect_file_error([&] { load_scene(file, {"lights[99999999999999999999].intensity=1"}); }, file,
                      "an [index] is out of range");
    expect_file_error([&] { load_scene(file, {"lights[1].intensity=1"}); }, file, "does not exist");
    EXPECT_EQ(load_scene(file, {"lights[0].intensity=2"}).lights[0].intensity, 2.0f);
}

TEST(SceneFile, DeeplyNestedJsonIsAClearError) {
    TempDir dir;
    // Was a stack overflow: copying and dumping a document recurse once per level.
    const auto deep = dir.write_text("deep.json", R"({"name": )" + nested(1000000) + "}");
    expect_file_error([&] { load_scene(deep); }, deep, "the document nests deeper than 64 levels");
    const auto file = dir.write_text("scene.json", "{}");
    expect_file_error([&] { load_scene(file, {"name=" + nested(1000000)}); }, file, "nests deeper than 64 levels");
    // Nesting within the limit reaches the normal validation.
    const auto shallow = dir.write_text("shallow.json", R"({"name": )" + nested(60) + "}");
    expect_file_error([&] { load_scene(shallow); }, shallow, "name: must be a string");
}

TEST(SceneFile, NumberBeyondDoubleIsAClearError) {
    TempDir dir;
    // Was nlohmann::json::out_of_range 406 from the re-parse that finds the error position.
    const auto file = dir.write_text("scene.json", R"({"camera": {"fov_y_deg": 31e390}})");
    expect_file_error([&] { load_scene(file); }, file, "not valid JSON");
    expect_file_error([&] { load_scene(file); }, file, "number overflow parsing '31e390'");
    // As a --set value it is no JSON number: it stays a string, which the key refuses.
    const auto empty = dir.write_text("empty.json", "{}");
    expect_file_error([&] { load_scene(empty, {"frames=31e390"}); }, empty, "frames: must be an integer");
}

TEST(SceneFile, NaNAndInfAreClearErrorsInTheFileAndInOverrides) {
    TempDir dir;
    // JSON has no NaN or Inf: literals are invalid JSON, and a number beyond double is too.
    for (const char* bad : {"NaN", "nan", "Infinity", "-Infinity", "inf", "1e400"}) {
        SCOPED_TRACE(bad);
        const auto file = dir.write_text("bad.json", std::string(R"({"camera": {"fov_y_deg": )") + bad + "}}");
        expect_file_error([&] { load_scene(file); }, file, "not valid JSON");
    }
    // --set values that are not finite numbers stay strings, which number keys refuse,
    // naming the scene file and the key; comma lists with such an item likewise.
    const auto file = dir.write_text("scene.json", R"({"camera": {}, "lights": [{"type": "directional"}]})");
    const struct {
        const char* set;
        const char* word;
    } cases[] = {
        {"camera.fov_y_deg=nan", "camera.fov_y_deg: must be a number"},
        {"camera.near=inf", "camera.near: must be a number"},
        {"camera.far=-Infinity", "camera.far: must be a number"},
        {"camera.fov_y_deg=1e999", "camera.fov_y_deg: must be a number"},
        {"camera.position=0,nan,1", "camera.position: must be an array of 3 numbers"},
        {"lights[0].direction=0,-1,inf", "lights[0].direction: must be an array of 3 numbers"},
        {"lights[0].intensity=NaN", "lights[0].intensity: must be a number"},
        {"resolution=64,inf", "resolution"},
        {"frames=nan", "frames: must be an integer"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.set);
        expect_file_error([&] { load_scene(file, {c.set}); }, file, c.word);
    }
    // A finite number beyond float (every value is stored as one) is refused as not finite.
    expect_file_error([&] { load_scene(file, {"camera.fov_y_deg=1e300"}); }, file, "camera.fov_y_deg: must be finite");
}

}  // namespace
}  // namespace strandlab
