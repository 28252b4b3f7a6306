#include "io/io_test_files.h"
#include "pipeline/io/describe.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {
namespace {

using test::expect_file_error;
using test::TempDir;

// A unit square as one quad (to triangulate) and a triangle, with file normals.
const char* kQuadObj =
    "# test\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
    "vn 0 0 1\nvn 0 -1 0\n"
    "f 1//1 2//1 3//1 4//1\n"
    "f 1//2 5//2 2//2\n";

TEST(ObjFormat, TriangulatesAndUsesFileNormals) {
    TempDir dir;
    const auto file = dir.write_text("quad.obj", kQuadObj);
    const Mesh m = load_obj(file);
    EXPECT_EQ(m.format, "obj");
    EXPECT_EQ(m.source, file.string());
    EXPECT_EQ(m.name, "quad");
    EXPECT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.triangle_count(), 3u);
    ASSERT_EQ(m.normals.size(), 5u);
    EXPECT_EQ(m.normals[2], glm::vec3(0, 0, 1));  // only on the quad
    EXPECT_EQ(m.normals[4], glm::vec3(0, -1, 0)); // only on the triangle
    // Vertex 0 is on both faces: the file normals are averaged.
    EXPECT_NEAR(m.normals[0].z, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(m.normals[0].y, -std::sqrt(0.5f), 1e-6f);
}

TEST(ObjFormat, ComputesNormalsWhenAbsent) {
    TempDir dir;
    const auto file = dir.write_text("plain.obj", "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 -3\nf 1 2 3\nf 1 2 4\n");
    const Mesh m = load_mesh(file);
    ASSERT_EQ(m.normals.size(), 4u);
    EXPECT_EQ(m.normals[2], glm::vec3(0, 0, 1));
    EXPECT_EQ(m.normals[3], glm::vec3(0, 1, 0));
    // Vertex 0: area-weighted, the second triangle (area 3) outweighs the first (area 2).
    EXPECT_NEAR(glm::length(m.normals[0]), 1.0f, 1e-6f);
    EXPECT_GT(m.normals[0].y, m.normals[0].z);
}

TEST(ObjFormat, LoadsSintelHead) {
    const std::filesystem::path file = std::filesystem::path(STRANDLAB_SHARED_DATA) / "sintel/sintel_head.obj";
    const Mesh m = load_mesh(file);
    EXPECT_EQ(m.positions.size(), 3046u);
    EXPECT_GT(m.triangle_count(), 0u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    const Bounds b = m.bounds();
    EXPECT_TRUE(finite(b.lo) && finite(b.hi));
    EXPECT_GT(b.extent().y, 10.0f);
    for (const glm::vec3& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

TEST(ObjFormat, RejectsMalformed) {
    TempDir dir;
    const auto range = dir.write_text("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    expect_file_error([&] { load_obj(range); }, range, "vertex");
    const auto faceless = dir.write_text("faceless.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    expect_file_error([&] { load_obj(faceless); }, faceless, "no triangles");
    const auto empty = dir.write_text("empty.obj", "# nothing\n");
    expect_file_error([&] { load_obj(empty); }, empty, "no vertices");
    const auto absent = dir.path("absent.obj");
    expect_file_error([&] { load_mesh(absent); }, absent, "no such file");
}

TEST(ObjFormat, GuardsTinyobjloadersNumberParser) {
    // An exponent of ten digits overflowed tinyobjloader's int (UBSan, fuzz_obj): refused
    // naming the line. Leading zeros are no digits of magnitude; four digits still load
    // (the value overflows to Inf or underflows to 0, and Inf is refused as not finite).
    TempDir dir;
    const auto huge = dir.write_text("huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1e+2147483649 0\nf 1 2 3\n");
    expect_file_error([&] { load_obj(huge); }, huge, "line 3: the exponent of '1e+2147483649' is beyond any float");
    const auto zeros = dir.write_text("zeros.obj", "v 0 0 0\nv 1e-0000000000000 0 0\nv 0 1E+00001 0\nf 1 2 3\n");
    EXPECT_FLOAT_EQ(load_obj(zeros).positions[2].y, 10.f);
    const auto tiny = dir.write_text("tiny.obj", "v 0 0 0\nv 1 0 0\nv 0 1 1e-9999\nf 1 2 3\n");
    EXPECT_EQ(load_obj(tiny).positions[2].z, 0.f);
    // Names are not numbers: an object called 1e99999 loads.
    const auto named = dir.write_text("named.obj", "o 1e99999\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(load_obj(named).triangle_count(), 1u);
    // Skin weights are not read (their joint-id cast is unchecked in tinyobjloader), and a
    // missing material library is no error: materials come from the scene.
    const auto weights = dir.write_text("weights.obj",
                                        "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvw 0 1e39 1\nf 1 2 3\n");
    EXPECT_EQ(load_obj(weights).positions.size(), 3u);
}

TEST(ObjFormat, RejectsNonFinitePositionsAndNormals) {
    // NaN, Inf and a finite literal beyond float in a position or a normal: an error naming
    // the file, never a silent 0 (tinyobjloader reads a token it cannot parse as 0: `v 1 nan
    // 0` loaded as (1, 0, 0)) or a NaN mesh.
    TempDir dir;
    const struct {
        const char* name;
        std::string text;
        const char* word;
    } cases[] = {
        {"nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "line 2: 'nan' is not a finite decimal number"},
        {"inf.obj", "v 0 0 0\nv 1 0 0\nv inf 1 0\nf 1 2 3\n", "line 3: 'inf' is not a finite decimal number"},
        {"neginf.obj", "v 0 0 -Infinity\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1: '-Infinity' is not a finite"},
        {"hex.obj", "v 0 0 0\nv 0x1p3 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: '0x1p3' is not a finite"},
        {"overflow.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n", "vertex 1 has a non-finite position"},
        {"normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn NaN 0 1\nf 1//1 2//2 3//1\n",
         "line 5: 'NaN' is not a finite decimal number"},
        {"normaloverflow.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 -1e39 1\nf 1//1 2//2 3//1\n",
         "normal of vertex 1 is not finite"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const auto file = dir.write_text(c.name, c.text);
        expect_file_error([&] { load_obj(file); }, file, c.word);
    }
    // Numbers in every form tinyobjloader reads, and a trailing comment, still load.
    const auto forms = dir.write_text("forms.obj", "v +0 -0. .5\nv 1.e2 2E-1 -3e+0 # a comment\nv 0 1 0 1\nf 1 2 3\n");
    EXPECT_FLOAT_EQ(load_obj(forms).positions[1].x, 100.f);
}

TEST(MeshDispatch, PlyNeedsTheOfflineSideAndUnknownExtensionsFail) {
    TempDir dir;
    const auto ply = dir.write_text("tri.ply", "ply\n");
    expect_file_error([&] { load_mesh(ply); }, ply, "PLY meshes need the full strandlab binary");
    const auto stl = dir.write_text("tri.stl", "solid\n");
    expect_file_error([&] { load_mesh(stl); }, stl, "unknown mesh format");
}

TEST(GroomDispatch, UnknownExtensionAndMissingFile) {
    TempDir dir;
    const auto abc = dir.write_text("groom.abc", "x");
    expect_file_error([&] { load_groom(abc); }, abc, "unknown groom format");
    for (const char* name : {"a.hair", "a.tfx", "a.data", "a.HAIR"}) {
        const auto missing = dir.path(name);
        expect_file_error([&] { load_groom(missing); }, missing, "no such file");
    }
    expect_file_error([&] { load_groom(dir.path("")); }, dir.path(""), "unknown groom format");
}

TEST(Describe, GroomAndMesh) {
    Groom g;
    g.format = "hair";
    g.source = "x.hair";
    g.add_strand({{0, 0, 0}, {1, 0, 0}});
    g.add_strand({{0, 0, 0}, {0, 2, 0}, {0, 3, -1}, {0, 4, 0}});
    const nlohmann::json d = describe_groom(g);
    EXPECT_EQ(d["format"], "hair");
    EXPECT_EQ(d["source"], "x.hair");
    EXPECT_EQ(d["strands"], 2);
    EXPECT_EQ(d["vertices"], 6);
    EXPECT_EQ(d["segments"], 4);
    EXPECT_EQ(d["vertices_per_strand"]["min"], 2);
    EXPECT_EQ(d["vertices_per_strand"]["max"], 4);
    EXPECT_DOUBLE_EQ(d["vertices_per_strand"]["mean"].get<double>(), 3.0);
    EXPECT_EQ(d["bounds"]["lo"], nlohmann::json::array({0.0, 0.0, -1.0}));
    EXPECT_EQ(d["bounds"]["hi"], nlohmann::json::array({1.0, 4.0, 0.0}));
    EXPECT_EQ(d["thickness"], false);
    g.thickness.assign(6, 0.25f);
    EXPECT_EQ(describe_groom(g)["thickness"], true);

    Mesh m;
    m.format = "obj";
    m.source = "h.obj";
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 5}};
    m.indices = {0, 1, 2, 0, 3, 1};
    const nlohmann::json e = describe_mesh(m);
    EXPECT_EQ(e["triangles"], 2);
    EXPECT_EQ(e["vertices"], 4);
    EXPECT_EQ(e["bounds"]["hi"], nlohmann::json::array({1.0, 1.0, 5.0}));
}

}  // namespace
}  // namespace strandlab
