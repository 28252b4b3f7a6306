// `strandlab export-blender`: the files the Cycles cross-check reads hold exactly the
// resolved scene (strands after generation, mesh in world space, lights as the path
// tracer sees them, absorption from the material).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "methods/reference/export_command.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"

namespace strandlab {
namespace {

using nlohmann::json;

json scene_doc() {
    return {{"name", "exp"},
            {"resolution", {40, 30}},
            {"camera", {{"position", {0, 1.6, 0.5}}, {"target", {0, 1.5, 0}}, {"fov_y_deg", 25}}},
            {"meshes", json::array({{{"name", "head"}, {"procedural", "head"}, {"transform", {{"translate", {0, 1.5, 0}}}}}})},
            {"grooms", json::array({{{"name", "hair"},
                                     {"attach_to", "head"},
                                     {"procedural", {{"style", "wavy"}, {"strands", 50}, {"segments", 6}, {"seed", 2}}},
                                     {"material", {{"melanin", 0.4}, {"melanin_redness", 0.3}, {"radius", 5e-5}}}}})},
            {"lights", json::array({{{"type", "directional"}, {"direction", {0, -2, 0}}, {"intensity", 3.0}},
                                    {{"type", "environment"}, {"color", {0.5, 0.25, 1.0}}, {"intensity", 2.0}}})}};
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
}

std::filesystem::path temp_dir(const char* name) {
    auto d = std::filesystem::temp_directory_path() / (std::string("strandlab_test_") + name);
    std::filesystem::remove_all(d);
    return d;
}

TEST(ExportBlender, WritesTheResolvedScene) {
    const Scene scene = parse_scene(scene_doc(), "exp.json");
    const SceneAssets assets = load_assets(scene);
    const auto dir = temp_dir("export_blender");
    const auto file = write_blender_export(scene, assets, 0.f, dir);
    const json j = json::parse(slurp(file));

    EXPECT_EQ(j["resolution"], json({40, 30}));
    EXPECT_FLOAT_EQ(j["camera"]["fov_y_deg"].get<float>(), 25.f);
    // Directional light normalized, pointing from the light; environment radiance = color * intensity.
    EXPECT_FLOAT_EQ(j["lights"][0]["direction"][1].get<float>(), -1.f);
    EXPECT_FLOAT_EQ(j["lights"][1]["radiance"][2].get<float>(), 2.f);

    const Groom& g = assets.grooms[0];
    const json& jg = j["grooms"][0];
    EXPECT_EQ(jg["strands"].get<size_t>(), g.strand_count());
    EXPECT_EQ(jg["vertices"].get<size_t>(), g.vertex_count());
    const std::string pts = slurp(dir / jg["points"].get<std::string>());
    ASSERT_EQ(pts.size(), g.vertex_count() * 3 * sizeof(float));
    EXPECT_EQ(std::memcmp(pts.data(), &g.positions[0].x, pts.size()), 0);  // bit-exact, root first
    const std::string offs = slurp(dir / jg["offsets"].get<std::string>());
    ASSERT_EQ(offs.size(), g.strand_offsets.size() * sizeof(uint32_t));
    EXPECT_EQ(std::memcmp(offs.data(), g.strand_offsets.data(), offs.size()), 0);
    const std::string rad = slurp(dir / jg["radius"].get<std::string>());
    ASSERT_EQ(rad.size(), g.vertex_count() * sizeof(float));
    float r0;
    std::memcpy(&r0, rad.data(), sizeof(float));
    EXPECT_FLOAT_EQ(r0, 5e-5f);

    const glm::vec3 sa = hair_absorption(scene.grooms[0].material);
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(jg["material"]["sigma_a"][c].get<float>(), sa[c]);

    // The OBJ holds the world-space mesh: as many v/vn/f lines as vertices and triangles,
    // and the first vertex parses back to the mesh's first position.
    const Mesh& m = assets.meshes[0];
    std::istringstream obj(slurp(dir / j["meshes"][0]["file"].get<std::string>()));
    size_t v = 0, vn = 0, f = 0;
    glm::vec3 first(0.f);
    for (std::string line; std::getline(obj, line);) {
        if (line.rfind("v ", 0) == 0 && v++ == 0) std::istringstream(line.substr(2)) >> first.x >> first.y >> first.z;
        if (line.rfind("vn ", 0) == 0) ++vn;
        if (line.rfind("f ", 0) == 0) ++f;
    }
    EXPECT_EQ(v, m.positions.size());
    EXPECT_EQ(vn, m.normals.size());
    EXPECT_EQ(f, m.triangle_count());
    EXPECT_EQ(first, m.positions[0]);
    std::filesystem::remove_all(dir);
}

TEST(ExportBlender, UnwritableFolderNamesIt) {
    const Scene scene = parse_scene(scene_doc(), "exp.json");
    const SceneAssets assets = load_assets(scene);
    const auto dir = temp_dir("export_blender_file");
    std::ofstream(dir.string()) << "a file, not a folder";
    try {
        write_blender_export(scene, assets, 0.f, dir);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(dir.string(), 0), 0u) << e.what();
    }
    std::filesystem::remove(dir);
}

}  // namespace
}  // namespace strandlab
