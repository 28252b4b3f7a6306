#include <cmath>
#include <limits>

#include "io/io_test_files.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {
namespace {

using test::Bytes;
using test::expect_file_error;
using test::TempDir;

// Strand s with n vertices: (s, v, 0.1 v).
void put_strand(Bytes& b, int32_t s, int32_t n) {
    b.put(n);
    for (int32_t v = 0; v < n; ++v) b.put(float(s)).put(float(v)).put(0.1f * float(v));
}

Bytes make_data(const std::vector<int32_t>& counts) {
    Bytes b;
    b.put(int32_t(counts.size()));
    for (size_t s = 0; s < counts.size(); ++s) put_strand(b, int32_t(s), counts[s]);
    return b;
}

TEST(HairSalonFormat, LoadsAndSkipsEmptyRoots) {
    TempDir dir;
    const auto file = dir.write("salon.data", make_data({3, 0, 1, 2, 4}).bytes());
    const Groom g = load_hairsalon(file);
    EXPECT_EQ(g.format, "data");
    EXPECT_EQ(g.source, file.string());
    EXPECT_FALSE(g.guides);
    // Strands 1 (0 vertices) and 2 (1 vertex) are skipped; the others keep their order.
    EXPECT_EQ(g.strand_offsets, (std::vector<uint32_t>{0, 3, 5, 9}));
    EXPECT_EQ(g.positions[0], glm::vec3(0, 0, 0));
    EXPECT_EQ(g.positions[3], glm::vec3(3, 0, 0));
    EXPECT_EQ(g.positions[8], glm::vec3(4, 3, 0.3f));
    EXPECT_EQ(load_groom(file).positions, g.positions);
}

TEST(HairSalonFormat, RejectsMalformed) {
    TempDir dir;
    {
        const auto file = dir.write("empty.data", Bytes().put(int32_t(0)).bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "no strands");
    }
    {
        const auto file = dir.write("roots.data", make_data({1, 0, 1}).bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "no strands");
    }
    {
        const auto file = dir.write("tiny.data", Bytes().put(int16_t(3)).bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "truncated");
    }
    {
        const auto file = dir.write("negative.data", Bytes().put(int32_t(-4)).bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "negative");
    }
    {
        Bytes b = make_data({3, 2});
        b.set<int32_t>(0, 1'000'000'000);  // strand count far beyond the file
        const auto file = dir.write("count.data", b.bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "truncated");
    }
    {
        Bytes b = make_data({3, 2});
        b.set<int32_t>(4, 100'000'000);  // vertex count beyond the file
        const auto file = dir.write("verts.data", b.bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "truncated");
    }
    {
        Bytes b = make_data({3, 2});
        b.set<int32_t>(4, -3);
        const auto file = dir.write("negverts.data", b.bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "negative vertex count");
    }
    {
        const Bytes b = make_data({3, 2});
        const auto file = dir.write("cut.data", b.truncated(b.size() - 4));
        expect_file_error([&] { load_hairsalon(file); }, file, "truncated");
    }
    {
        Bytes b = make_data({3, 2});
        b.put(int32_t(7));
        const auto file = dir.write("trailing.data", b.bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "trailing");
    }
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        Bytes b = make_data({3, 2});
        b.set<float>(4 + 4 + 12 + 4, bad);  // y of strand 0, vertex 1
        const auto file = dir.write(std::isnan(bad) ? "nan.data" : "inf.data", b.bytes());
        expect_file_error([&] { load_hairsalon(file); }, file, "not finite");
    }
    const auto absent = dir.path("absent.data");
    expect_file_error([&] { load_hairsalon(absent); }, absent, "no such file");
}

}  // namespace
}  // namespace strandlab
