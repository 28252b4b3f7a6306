#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "pipeline/core/error.h"
#include "pipeline/io/groom_io.h"
#include "pipeline/io/offline/ply_io.h"

namespace strandlab {
namespace {

class PlyTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("strandlab-ply-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    std::filesystem::path write(const std::string& name, const std::string& bytes) {
        const auto p = dir_ / name;
        std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
        return p;
    }
    std::filesystem::path dir_;
};

template <typename T>
void put(std::string& s, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
}

void expect_file_error(const std::function<void()>& f, const std::filesystem::path& file, const std::string& word) {
    try {
        f();
        ADD_FAILURE() << "expected an error about " << file;
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(file.string() + ":", 0), 0u) << msg;
        EXPECT_NE(msg.find(word), std::string::npos) << msg;
    }
}

using Tri = std::array<glm::vec3, 3>;
bool less(const glm::vec3& a, const glm::vec3& b) {
    return std::lexicographical_compare(&a.x, &a.x + 3, &b.x, &b.x + 3);
}
// Triangles as position triples, each rotated to start at its smallest corner (winding kept).
std::vector<Tri> triangles(const Mesh& m) {
    std::vector<Tri> t;
    for (size_t i = 0; i < m.indices.size(); i += 3) {
        Tri x{m.positions[m.indices[i]], m.positions[m.indices[i + 1]], m.positions[m.indices[i + 2]]};
        while (less(x[1], x[0]) || less(x[2], x[0])) std::rotate(x.begin(), x.begin() + 1, x.end());
        t.push_back(x);
    }
    std::sort(t.begin(), t.end(), [](const Tri& a, const Tri& b) {
        return std::lexicographical_compare(&a[0].x, &a[0].x + 9, &b[0].x, &b[0].x + 9);
    });
    return t;
}

const std::vector<glm::vec3> kVerts = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}};

TEST_F(PlyTest, AsciiRoundTripWithFileNormals) {
    std::string s =
        "ply\nformat ascii 1.0\ncomment by hand\nelement vertex 5\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "element face 3\nproperty list uchar int vertex_indices\nend_header\n";
    for (const glm::vec3& v : kVerts) s += std::to_string(v.x) + " " + std::to_string(v.y) + " " + std::to_string(v.z) + " 2 0 0\n";
    s += "3 0 1 2\n3 0 2 3\n3 0 4 1\n";
    const auto file = write("ascii.ply", s);
    const Mesh m = load_ply(file);
    EXPECT_EQ(m.format, "ply");
    EXPECT_EQ(m.source, file.string());
    EXPECT_EQ(m.positions.size(), 5u);  // identical corners joined
    const std::vector<Tri> expected = triangles(Mesh{"", "", "", kVerts, {}, {0, 1, 2, 0, 2, 3, 0, 4, 1}});
    EXPECT_EQ(triangles(m), expected);
    // The file's normals (all +x, unlike the geometry) are kept, normalized.
    ASSERT_EQ(m.normals.size(), 5u);
    for (const glm::vec3& n : m.normals) EXPECT_EQ(n, glm::vec3(1, 0, 0));
}

TEST_F(PlyTest, BinaryRoundTripTriangulatesAndComputesNormals) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 5\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    for (const glm::vec3& v : kVerts) put(s, v.x), put(s, v.y), put(s, v.z);
    put<uint8_t>(s, 4), put<int32_t>(s, 0), put<int32_t>(s, 1), put<int32_t>(s, 2), put<int32_t>(s, 3);
    put<uint8_t>(s, 3), put<int32_t>(s, 0), put<int32_t>(s, 4), put<int32_t>(s, 1);
    const auto file = write("binary.ply", s);
    enable_ply_loading();
    const Mesh m = load_mesh(file);  // through the registered loader
    EXPECT_EQ(m.positions.size(), 5u);
    ASSERT_EQ(m.triangle_count(), 3u);  // the quad became two triangles
    std::vector<glm::vec3> got = m.positions, want = kVerts;
    std::sort(got.begin(), got.end(), less);
    std::sort(want.begin(), want.end(), less);
    EXPECT_EQ(got, want);
    // Total area is the quad's 1 plus the triangle's 0.5; the quad's triangles face +z.
    float area = 0;
    for (size_t i = 0; i < m.indices.size(); i += 3) {
        const glm::vec3 a = m.positions[m.indices[i]], b = m.positions[m.indices[i + 1]], c = m.positions[m.indices[i + 2]];
        area += 0.5f * glm::length(glm::cross(b - a, c - a));
    }
    EXPECT_NEAR(area, 1.5f, 1e-6f);
    ASSERT_EQ(m.normals.size(), 5u);  // none in the file: computed
    const auto index_of = [&](glm::vec3 p) { return size_t(std::find(m.positions.begin(), m.positions.end(), p) - m.positions.begin()); };
    EXPECT_EQ(m.normals[index_of({1, 1, 0})], glm::vec3(0, 0, 1));
    EXPECT_EQ(m.normals[index_of({0, 0, 1})], glm::vec3(0, 1, 0));  // triangle 0 4 1 faces +y
}

TEST_F(PlyTest, RejectsBadFiles) {
    const auto absent = dir_ / "absent.ply";
    expect_file_error([&] { load_ply(absent); }, absent, "no such file");
    const auto garbage = write("garbage.ply", "this is not a ply file\n");
    expect_file_error([&] { load_ply(garbage); }, garbage, "cannot read PLY");

    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    std::string nan = s;
    put(nan, 0.0f), put(nan, 0.0f), put(nan, 0.0f), put(nan, 1.0f), put(nan, std::numeric_limits<float>::quiet_NaN());
    put(nan, 0.0f), put(nan, 0.0f), put(nan, 1.0f), put(nan, 0.0f);
    put<uint8_t>(nan, 3), put<int32_t>(nan, 0), put<int32_t>(nan, 1), put<int32_t>(nan, 2);
    const auto nan_file = write("nan.ply", nan);
    expect_file_error([&] { load_ply(nan_file); }, nan_file, "not finite");

    std::string good = s;
    put(good, 0.0f), put(good, 0.0f), put(good, 0.0f), put(good, 1.0f), put(good, 0.0f);
    put(good, 0.0f), put(good, 0.0f), put(good, 1.0f), put(good, 0.0f);
    std::string range = good;
    put<uint8_t>(range, 3), put<int32_t>(range, 0), put<int32_t>(range, 1), put<int32_t>(range, 9);
    const auto range_file = write("range.ply", range);
    expect_file_error([&] { load_ply(range_file); }, range_file, "references vertex 9");
    put<uint8_t>(good, 3), put<int32_t>(good, 0), put<int32_t>(good, 1), put<int32_t>(good, 2);
    EXPECT_EQ(load_ply(write("good.ply", good)).triangle_count(), 1u);
    for (size_t cut : {size_t(6), size_t(20), size_t(37), size_t(48)}) {  // inside vertices, inside the face
        const auto cut_file = write("cut" + std::to_string(cut) + ".ply", good.substr(0, s.size() + cut));
        expect_file_error([&] { load_ply(cut_file); }, cut_file, "truncated");
    }
    std::string counted = good;
    counted.replace(counted.find("face 1"), 6, "face 100000");
    const auto counted_file = write("counted.ply", counted);
    expect_file_error([&] { load_ply(counted_file); }, counted_file, "truncated");
    const auto ascii_cut = write("asciicut.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                 "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n");
    expect_file_error([&] { load_ply(ascii_cut); }, ascii_cut, "truncated");

    const auto faceless = write("faceless.ply",
                                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
    try {
        load_ply(faceless);
        ADD_FAILURE() << "a PLY without faces loaded";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(faceless.string() + ":", 0), 0u) << e.what();
    }
}

// NaN and Inf in either float array a mesh uses, binary and ASCII: an error naming the file.
TEST_F(PlyTest, RejectsNonFinitePositionsAndNormals) {
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const std::string header =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    // Vertex 1's value k (0..2 position, 3..5 normal) replaced by `bad`.
    auto binary = [&](int k, float bad) {
        std::string b = header;
        const float v[3][6] = {{0, 0, 0, 0, 0, 1}, {1, 0, 0, 0, 0, 1}, {0, 1, 0, 0, 0, 1}};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 6; ++j) put(b, i == 1 && j == k ? bad : v[i][j]);
        put<uint8_t>(b, 3), put<int32_t>(b, 0), put<int32_t>(b, 1), put<int32_t>(b, 2);
        return b;
    };
    EXPECT_EQ(load_ply(write("finite.ply", binary(0, 1.f))).triangle_count(), 1u);
    const struct {
        const char* name;
        int k;
        float bad;
        const char* word;
    } cases[] = {{"posinf.ply", 1, inf, "vertex 1 is not finite"},
                 {"negposinf.ply", 2, -inf, "vertex 1 is not finite"},
                 {"normalnan.ply", 4, nan, "normal of vertex 1 is not finite"},
                 {"normalinf.ply", 3, inf, "normal of vertex 1 is not finite"}};
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const auto file = write(c.name, binary(c.k, c.bad));
        expect_file_error([&] { load_ply(file); }, file, c.word);
    }
    const std::string ascii_header =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (const char* word : {"nan", "inf", "1e39"}) {  // 1e39 overflows a float
        SCOPED_TRACE(word);
        const auto file = write(std::string("ascii_") + word + ".ply",
                                ascii_header + "0 0 0\n1 " + word + " 0\n0 1 0\n3 0 1 2\n");
        expect_file_error([&] { load_ply(file); }, file, "not finite");
    }
}

// Fuzzing findings (tests/fuzz/fuzz_ply.cpp): each was a crash or a leak in assimp.
TEST_F(PlyTest, FuzzFindingsAreClearErrors) {
    const std::string header =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n";
    // A face with no corners: assimp counts it as a polygon, then its triangulation aborts
    // on an assertion (numOut != pMesh->mNumFaces).
    const auto empty_face = write("empty_face.ply", header + "0 1 0\n3 0 1 2\n0\n");
    expect_file_error([&] { load_ply(empty_face); }, empty_face, "face 1 has no vertex indices");
    // An ASCII value that is not a number: assimp throws and leaks the mesh it was building.
    const auto word = write("word.ply", header + "0 1 x\n3 0 1 2\n3 2 1 0\n");
    expect_file_error([&] { load_ply(word); }, word, "value 'x' of element 'vertex' entry 2 is not a number");
    // Control bytes or unknown lines in the header: assimp scans them with a seek per byte
    // (a 264-byte fuzz input ran over 13 s).
    const auto nul = write("nul.ply", std::string("ply\nformat ascii 1.0\0\0\0\4\n", 25) +
                                          "element vertex 0\nend_header\n");
    expect_file_error([&] { load_ply(nul); }, nul, "control or non-ASCII byte");
    const auto odd = write("odd.ply", "ply\nformat ascii 1.0\ncommex_indices\nelement vertex 0\nend_header\n");
    expect_file_error([&] { load_ply(odd); }, odd, "unknown header line 'commex_indices'");
    // An element declared twice: assimp sized the vertex storage from the first declaration
    // (1 vertex) and wrote the second's three past its end (valgrind: invalid write).
    const auto twice = write("twice.ply",
                             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                             "property float z\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                             "end_header\n0 0 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    expect_file_error([&] { load_ply(twice); }, twice, "element 'vertex' is declared twice");
    // Fields that assimp and the walk would split differently: a property line with more
    // than a name (assimp then read a vertex coordinate as a list size of 14294967295 and
    // asked for 11 GB), a non-ASCII header byte, an entry's line with extra values, and
    // values after the last element.
    const auto more = write("more.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x junk\n"
                                        "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
    expect_file_error([&] { load_ply(more); }, more, "bad line 'property float x junk'");
    const auto high = write("high.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\xff\nend_header\n");
    expect_file_error([&] { load_ply(high); }, high, "non-ASCII byte (0xff)");
    const auto wide = write("wide.ply", header + "0 1 0 5\n3 0 1 2\n3 2 1 0\n");
    expect_file_error([&] { load_ply(wide); }, wide, "entry 2 has 4 values where its properties take 3");
    const auto tail = write("tail.ply", header + "0 1 0\n3 0 1 2\n3 2 1 0\n7 7\n");
    expect_file_error([&] { load_ply(tail); }, tail, "values after the last element ('7' ...)");
    const auto big_list = write("big_list.ply", header + "0 1 0\n3 0 1 2\n256 2 1 0\n");
    expect_file_error([&] { load_ply(big_list); }, big_list, "list size '256' in element 'face' is not a count");
    // Found by the 16-core fuzz run (results/fuzz/): names that assimp splits differently
    // ("4294967295face", ":ertex") and asked for 17.9 GB for, and a vertex element without
    // x, y, z that assimp read past (SEGV in libassimp 5.2.5).
    const std::string props = "property float x\nproperty float y\nproperty float z\n";
    const auto digit = write("digit.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 0\n" + props +
                                              "element 4294967295face 6\nproperty list uchar int vertex_indices\nend_header\n");
    expect_file_error([&] { load_ply(digit); }, digit, "element name '4294967295face' is not a name");
    const auto colon = write("colon.ply", "ply\nformat binary_little_endian 1.0\nelement :ertex 8\n" + props + "end_header\n");
    expect_file_error([&] { load_ply(colon); }, colon, "element name ':ertex' is not a name");
    const auto xes = write("xes.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float xes\n"
                                      "end_header\n" + std::string(4, '\0'));
    expect_file_error([&] { load_ply(xes); }, xes, "no element 'vertex' with scalar properties x, y and z");
    const auto zint = write("zint.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                        "property float zint\nend_header\n0 0 0\n");
    expect_file_error([&] { load_ply(zint); }, zint, "no element 'vertex' with scalar properties x, y and z");
    const auto dup = write("dup.ply", "ply\nformat ascii 1.0\nelement vertex 1\n" + props +
                                      "property float x\nend_header\n0 0 0 0\n");
    expect_file_error([&] { load_ply(dup); }, dup, "element 'vertex' declares property 'x' twice");
    const auto odd_name = write("odd_name.ply", "ply\nformat ascii 1.0\nelement vertex 1\n" + props +
                                                "property float n:x\nend_header\n0 0 0 0\n");
    expect_file_error([&] { load_ply(odd_name); }, odd_name, "property name 'n:x' is not a name");
    // Found by the 2026-12-20 run: several format lines (assimp read an ASCII-checked body
    // as binary and asked for 4.5 GB), a format line after an element, a signature with more
    // than 'ply'.
    const auto formats = write("formats.ply", "ply\nformat ascii 1.0\nformat binary_little_endian 1.0\n"
                                              "element vertex 1\n" + props + "end_header\n0 0 0\n");
    expect_file_error([&] { load_ply(formats); }, formats, "a second 'format' line");
    const auto late = write("late.ply", "ply\nelement vertex 1\n" + props + "format ascii 1.0\nend_header\n0 0 0\n");
    expect_file_error([&] { load_ply(late); }, late, "'format' after an element");
    const auto version = write("version.ply", "ply\nformat binary_littli 1.0 x\nelement vertex 0\n" + props + "end_header\n");
    expect_file_error([&] { load_ply(version); }, version, "bad line 'format binary_littli 1.0 x'");
    const auto sig = write("sig.ply", "plyx\nformat ascii 1.0\nelement vertex 1\n" + props + "end_header\n0 0 0\n");
    expect_file_error([&] { load_ply(sig); }, sig, "no 'ply' signature line");
    // The findings themselves, byte for byte (tests/data/fuzz-findings/ply/).
    for (const auto& f : std::filesystem::directory_iterator(std::string(STRANDLAB_SOURCE_DIR) + "/tests/data/fuzz-findings/ply"))
        expect_file_error([&] { load_ply(f.path()); }, f.path(), "cannot read PLY");
    // Numbers in every form the check accepts still load.
    const auto forms = write("forms.ply", header + "+0 1e0 -0.0\n3 0 1 2\n3 2 1 0\n");
    EXPECT_EQ(load_ply(forms).triangle_count(), 2u);
}

}  // namespace
}  // namespace strandlab
