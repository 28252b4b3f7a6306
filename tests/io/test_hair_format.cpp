#include <cmath>
#include <limits>

#include "io/io_test_files.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {
namespace {

using test::Bytes;
using test::expect_file_error;
using test::TempDir;

struct HairSpec {
    std::vector<uint16_t> segments{2, 3};  // empty = no segments array
    uint32_t default_segments = 0;
    std::vector<glm::vec3> points;
    std::vector<float> thickness;  // empty = no array
    bool transparency = false, colour = false;
    int64_t strand_count = -1, point_count = -1;  // header overrides
};

std::vector<glm::vec3> ramp(size_t n) {
    std::vector<glm::vec3> p;
    for (size_t i = 0; i < n; ++i) p.emplace_back(float(i), 0.5f * float(i), -float(i) * 0.25f);
    return p;
}

Bytes make_hair(const HairSpec& h) {
    const uint32_t strands =
        h.strand_count >= 0 ? uint32_t(h.strand_count) : uint32_t(h.segments.empty() ? 2 : h.segments.size());
    const uint32_t points = h.point_count >= 0 ? uint32_t(h.point_count) : uint32_t(h.points.size());
    uint32_t flags = 2;
    if (!h.segments.empty()) flags |= 1;
    if (!h.thickness.empty()) flags |= 4;
    if (h.transparency) flags |= 8;
    if (h.colour) flags |= 16;
    Bytes b;
    b.put_chars("HAIR", 4).put(strands).put(points).put(flags).put(h.default_segments);
    b.put(0.1f).put(1.0f).put(0.5f).put(0.4f).put(0.3f);
    b.put_chars("strandlab test file", 19).pad_to(128);
    for (uint16_t s : h.segments) b.put(s);
    for (const glm::vec3& p : h.points) b.put(p.x).put(p.y).put(p.z);
    for (float t : h.thickness) b.put(t);
    if (h.transparency)
        for (size_t i = 0; i < h.points.size(); ++i) b.put(0.5f);
    if (h.colour)
        for (size_t i = 0; i < h.points.size() * 3; ++i) b.put(0.25f);
    return b;
}

HairSpec good_spec() {
    HairSpec h;
    h.points = ramp(7);  // 3 + 4 points
    return h;
}

TEST(HairFormat, LoadsSegmentsPointsThicknessAndSkipsColour) {
    TempDir dir;
    HairSpec h = good_spec();
    h.thickness = {0.2f, 0.4f, 0.6f, 0.8f, 1.0f, 1.2f, 1.4f};
    h.transparency = h.colour = true;
    const auto file = dir.write("two.hair", make_hair(h).bytes());
    const Groom g = load_hair(file);
    EXPECT_EQ(g.format, "hair");
    EXPECT_EQ(g.source, file.string());
    EXPECT_EQ(g.name, "two");
    EXPECT_FALSE(g.guides);
    ASSERT_EQ(g.strand_count(), 2u);
    EXPECT_EQ(g.strand_offsets, (std::vector<uint32_t>{0, 3, 7}));
    ASSERT_EQ(g.positions.size(), 7u);
    for (size_t i = 0; i < 7; ++i) EXPECT_EQ(g.positions[i], h.points[i]);
    ASSERT_EQ(g.thickness.size(), 7u);
    for (size_t i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(g.thickness[i], 0.5f * h.thickness[i]);  // radius
    EXPECT_EQ(g.bounds().hi, glm::vec3(6.0f, 3.0f, 0.0f));
}

TEST(HairFormat, DefaultSegmentCountWithoutSegmentsArray) {
    TempDir dir;
    HairSpec h;
    h.segments.clear();
    h.default_segments = 3;
    h.strand_count = 3;
    h.points = ramp(12);
    const Groom g = load_hair(dir.write("default.hair", make_hair(h).bytes()));
    EXPECT_EQ(g.strand_offsets, (std::vector<uint32_t>{0, 4, 8, 12}));
    EXPECT_TRUE(g.thickness.empty());
}

TEST(HairFormat, RejectsMissingFile) {
    TempDir dir;
    const auto file = dir.path("absent.hair");
    expect_file_error([&] { load_hair(file); }, file, "no such file");
}

TEST(HairFormat, RejectsTruncatedHeader) {
    TempDir dir;
    const auto file = dir.write("short.hair", make_hair(good_spec()).truncated(100));
    expect_file_error([&] { load_hair(file); }, file, "truncated");
}

TEST(HairFormat, RejectsWrongSignature) {
    TempDir dir;
    Bytes b = make_hair(good_spec());
    b.set<char>(0, 'J');
    const auto file = dir.write("sig.hair", b.bytes());
    expect_file_error([&] { load_hair(file); }, file, "signature");
}

TEST(HairFormat, RejectsTruncatedPointsArray) {
    TempDir dir;
    const Bytes b = make_hair(good_spec());
    const auto file = dir.write("cut.hair", b.truncated(b.size() - 6));
    expect_file_error([&] { load_hair(file); }, file, "truncated");
}

TEST(HairFormat, RejectsTruncatedColourArray) {
    TempDir dir;
    HairSpec h = good_spec();
    h.colour = true;
    const Bytes b = make_hair(h);
    const auto file = dir.write("cutcolour.hair", b.truncated(b.size() - 4));
    expect_file_error([&] { load_hair(file); }, file, "colour");
}

TEST(HairFormat, RejectsStrandCountBeyondFile) {
    TempDir dir;
    HairSpec h = good_spec();
    h.strand_count = 50'000'000;  // far more strands than the file can hold
    const auto file = dir.write("huge.hair", make_hair(h).bytes());
    expect_file_error([&] { load_hair(file); }, file, "truncated");
}

TEST(HairFormat, RejectsPointCountMismatch) {
    TempDir dir;
    HairSpec h = good_spec();
    h.point_count = 8;
    const auto file = dir.write("mismatch.hair", make_hair(h).bytes());
    expect_file_error([&] { load_hair(file); }, file, "point count mismatch");
}

TEST(HairFormat, RejectsTrailingBytes) {
    TempDir dir;
    Bytes b = make_hair(good_spec());
    b.put(1.0f);
    const auto file = dir.write("trailing.hair", b.bytes());
    expect_file_error([&] { load_hair(file); }, file, "trailing");
}

TEST(HairFormat, RejectsNaNAndInfPositions) {
    TempDir dir;
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        HairSpec h = good_spec();
        h.points[4].y = bad;
        const auto file = dir.write(std::isnan(bad) ? "nan.hair" : "inf.hair", make_hair(h).bytes());
        expect_file_error([&] { load_hair(file); }, file, "not finite");
    }
}

TEST(HairFormat, RejectsBadThickness) {
    TempDir dir;
    HairSpec h = good_spec();
    h.thickness.assign(7, 0.1f);
    h.thickness[2] = std::numeric_limits<float>::quiet_NaN();
    const auto nan_file = dir.write("nanthick.hair", make_hair(h).bytes());
    expect_file_error([&] { load_hair(nan_file); }, nan_file, "thickness of point 2 is not finite");
    h.thickness[2] = std::numeric_limits<float>::infinity();
    const auto inf_file = dir.write("infthick.hair", make_hair(h).bytes());
    expect_file_error([&] { load_hair(inf_file); }, inf_file, "thickness of point 2 is not finite");
    h.thickness[2] = -0.1f;
    const auto neg_file = dir.write("negthick.hair", make_hair(h).bytes());
    expect_file_error([&] { load_hair(neg_file); }, neg_file, "negative thickness");
}

TEST(HairFormat, RejectsZeroStrands) {
    TempDir dir;
    HairSpec h;
    h.segments.clear();
    h.strand_count = 0;
    const auto file = dir.write("empty.hair", make_hair(h).bytes());
    expect_file_error([&] { load_hair(file); }, file, "no strands");
}

TEST(HairFormat, RejectsOneVertexStrand) {
    TempDir dir;
    HairSpec h;
    h.segments = {2, 0};
    h.points = ramp(4);
    const auto file = dir.write("onevertex.hair", make_hair(h).bytes());
    expect_file_error([&] { load_hair(file); }, file, "one vertex");
}

TEST(HairFormat, RejectsFileWithoutPoints) {
    TempDir dir;
    Bytes b = make_hair(good_spec());
    b.set<uint32_t>(12, 1u);  // flags: segments only
    const auto file = dir.write("nopoints.hair", b.truncated(128 + 4));
    expect_file_error([&] { load_hair(file); }, file, "no points");
}

}  // namespace
}  // namespace strandlab
