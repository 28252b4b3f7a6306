#include <cmath>
#include <limits>

#include "io/io_test_files.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {
namespace {

using test::Bytes;
using test::expect_file_error;
using test::TempDir;

glm::vec3 vertex(uint32_t s, uint32_t v) { return {float(s), float(v) * 0.5f, -float(s + v)}; }

// TressFX 4.0: header, positions (float4), then strand UVs (float2 per strand).
Bytes make_tfx4(uint32_t strands, uint32_t per_strand, bool with_uv = true) {
    Bytes b;
    const uint32_t pos_offset = 160;
    const uint32_t uv_offset = pos_offset + strands * per_strand * 16;
    b.put(4.0f).put(strands).put(per_strand).put(pos_offset).put(with_uv ? uv_offset : 0u);
    b.put(0u).put(0u).put(0u).pad_to(160);
    for (uint32_t s = 0; s < strands; ++s)
        for (uint32_t v = 0; v < per_strand; ++v) {
            const glm::vec3 p = vertex(s, v);
            b.put(p.x).put(p.y).put(p.z).put(v == 0 ? 0.0f : 1.0f);
        }
    if (with_uv)
        for (uint32_t s = 0; s < strands; ++s) b.put(0.5f).put(0.25f);
    return b;
}

TEST(TfxFormat, Loads40Binary) {
    TempDir dir;
    const auto file = dir.write("guides.tfx", make_tfx4(3, 4).bytes());
    const Groom g = load_tfx(file);
    EXPECT_EQ(g.format, "tfx4");
    EXPECT_EQ(g.source, file.string());
    EXPECT_TRUE(g.guides);
    EXPECT_EQ(g.strand_offsets, (std::vector<uint32_t>{0, 4, 8, 12}));
    for (uint32_t s = 0; s < 3; ++s)
        for (uint32_t v = 0; v < 4; ++v) EXPECT_EQ(g.positions[s * 4 + v], vertex(s, v));
    EXPECT_EQ(load_groom(file).positions, g.positions);  // dispatch by extension
}

TEST(TfxFormat, LoadsSintelGuides) {
    const std::filesystem::path file = std::filesystem::path(STRANDLAB_SHARED_DATA) / "sintel/sintel_hair.tfx";
    const Groom g = load_groom(file);
    EXPECT_EQ(g.format, "tfx4");
    EXPECT_TRUE(g.guides);
    ASSERT_EQ(g.strand_count(), 228u);
    for (size_t s = 0; s < g.strand_count(); ++s) ASSERT_EQ(g.strand_size(s), 32u);
    EXPECT_EQ(g.vertex_count(), 228u * 32u);
    const Bounds b = g.bounds();
    EXPECT_TRUE(finite(b.lo) && finite(b.hi));
    // About 50 units per head (FORMATS.md): the hair spans tens of units.
    EXPECT_GT(b.extent().y, 10.0f);
    EXPECT_LT(b.extent().y, 200.0f);
}

TEST(TfxFormat, Rejects40TruncatedHeader) {
    TempDir dir;
    const auto file = dir.write("short.tfx", make_tfx4(3, 4).truncated(100));
    expect_file_error([&] { load_tfx(file); }, file, "truncated");
}

TEST(TfxFormat, Rejects40TruncatedPositions) {
    TempDir dir;
    const auto file = dir.write("cut.tfx", make_tfx4(3, 4, false).truncated(160 + 11 * 16));
    expect_file_error([&] { load_tfx(file); }, file, "truncated");
}

TEST(TfxFormat, Rejects40CountsBeyondFile) {
    TempDir dir;
    Bytes b = make_tfx4(3, 4, false);
    b.set<uint32_t>(4, 1000u);  // numHairStrands
    const auto file = dir.write("many.tfx", b.bytes());
    expect_file_error([&] { load_tfx(file); }, file, "truncated");
    b.set<uint32_t>(4, 4'000'000'000u);  // strands x vertices overflows 32 bits
    const auto huge = dir.write("huge.tfx", b.bytes());
    expect_file_error([&] { load_tfx(huge); }, huge, "vertices");
}

TEST(TfxFormat, Rejects40OptionalArrayBeyondFile) {
    TempDir dir;
    const Bytes b = make_tfx4(3, 4, true);
    const auto file = dir.write("uvcut.tfx", b.truncated(b.size() - 8));
    expect_file_error([&] { load_tfx(file); }, file, "strand UVs");
}

TEST(TfxFormat, Rejects40OffsetInsideHeader) {
    TempDir dir;
    Bytes b = make_tfx4(3, 4, false);
    b.set<uint32_t>(12, 16u);  // offsetVertexPosition
    const auto file = dir.write("overlap.tfx", b.bytes());
    expect_file_error([&] { load_tfx(file); }, file, "overlaps");
}

TEST(TfxFormat, Rejects40ZeroStrandsAndShortStrands) {
    TempDir dir;
    const auto zero = dir.write("zero.tfx", make_tfx4(0, 4).bytes());
    expect_file_error([&] { load_tfx(zero); }, zero, "no strands");
    const auto one = dir.write("one.tfx", make_tfx4(3, 1).bytes());
    expect_file_error([&] { load_tfx(one); }, one, "at least 2");
}

TEST(TfxFormat, Rejects40NaNAndInf) {
    TempDir dir;
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::infinity(),
                      std::numeric_limits<float>::infinity()}) {
        Bytes b = make_tfx4(3, 4, false);
        b.set<float>(160 + 5 * 16 + 8, bad);  // z of strand 1, vertex 1
        const auto file = dir.write(std::isnan(bad) ? "nan.tfx" : bad < 0 ? "neginf.tfx" : "inf.tfx", b.bytes());
        expect_file_error([&] { load_tfx(file); }, file, "not finite");
    }
}

TEST(TfxFormat, RejectsUnknownVersionAndMissingFile) {
    TempDir dir;
    Bytes b = make_tfx4(3, 4);
    b.set<float>(0, 3.0f);
    const auto file = dir.write("v3.tfx", b.bytes());
    expect_file_error([&] { load_tfx(file); }, file, "version");
    const auto absent = dir.path("absent.tfx");
    expect_file_error([&] { load_tfx(absent); }, absent, "no such file");
}

const char* kText20 =
    "version 2.0\n"
    "scale 2.0\n"
    "rotation 0 0 0\n"
    "translation 1 2 3\n"
    "bothEndsImmovable 0\n"
    "maxNumVerticesInStrand 3\n"
    "numFollowHairsPerGuideHair 4\n"
    "tipSeparationFactor 2.0\n"
    "maxRadiusAroundGuideHair 0.5\n"
    "numStrands 2\n"
    "is sorted 1\n"
    "strand 0 numVerts 3 texcoord 0.1 0.2\n"
    "0 0 0\n"
    "0 1 0\n"
    "0 2 0.5\n"
    "strand 1 numVerts 2 texcoord 0.3 0.4\r\n"
    "1 0 0\r\n"
    "1 -1 0\r\n";

TEST(TfxFormat, Loads20TextWithTransformAndFollowerHints) {
    TempDir dir;
    const auto file = dir.write_text("text.tfx", kText20);
    const Groom g = load_tfx(file);
    EXPECT_EQ(g.format, "tfx2");
    EXPECT_TRUE(g.guides);
    EXPECT_EQ(g.follow_per_guide, 4u);
    EXPECT_FLOAT_EQ(g.follow_radius, 0.5f);
    EXPECT_EQ(g.strand_offsets, (std::vector<uint32_t>{0, 3, 5}));
    // p' = translation + scale * p
    EXPECT_EQ(g.positions[0], glm::vec3(1, 2, 3));
    EXPECT_EQ(g.positions[2], glm::vec3(1, 6, 4));
    EXPECT_EQ(g.positions[4], glm::vec3(3, 0, 3));
}

TEST(TfxFormat, Loads20TextRotation) {
    TempDir dir;
    const auto file = dir.write_text("rot.tfx",
                                     "version 2.0\nrotation 0 0 1.5707963\n"
                                     "strand 0 numVerts 2 texcoord 0 0\n1 0 0\n0 0 1\n");
    const Groom g = load_tfx(file);
    EXPECT_NEAR(g.positions[0].x, 0.0f, 1e-6f);
    EXPECT_NEAR(g.positions[0].y, 1.0f, 1e-6f);
    EXPECT_NEAR(g.positions[1].z, 1.0f, 1e-6f);
}

TEST(TfxFormat, Rejects20Malformed) {
    TempDir dir;
    struct Case {
        const char* name;
        std::string text;
        const char* word;
    };
    const std::string head = "version 2.0\n";
    const Case cases[] = {
        {"truncated.tfx", head + "strand 0 numVerts 4 texcoord 0 0\n0 0 0\n0 1 0\n", "truncated"},
        {"count.tfx", head + "numStrands 3\nstrand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1 0\n", "numStrands"},
        {"nan.tfx", head + "strand 0 numVerts 2 texcoord 0 0\n0 nan 0\n0 1 0\n", "not finite"},
        {"inf.tfx", head + "strand 0 numVerts 2 texcoord 0 0\n0 0 0\ninf 1 0\n", "not finite"},
        {"overflow.tfx", head + "strand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1e39 0\n", "'1e39' is not a number"},
        // The header's numbers transform every vertex: NaN or Inf there too.
        {"scale.tfx", head + "scale nan\nstrand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1 0\n", "line 2: scale is not finite"},
        {"rotation.tfx", head + "rotation 0 inf 0\nstrand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1 0\n",
         "line 2: rotation is not finite"},
        {"translation.tfx", head + "translation -inf 0 0\nstrand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1 0\n",
         "line 2: translation is not finite"},
        {"radius.tfx", head + "maxRadiusAroundGuideHair nan\nstrand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1 0\n",
         "line 2: maxRadiusAroundGuideHair is not finite"},
        {"word.tfx", head + "strand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 one 0\n", "not a number"},
        {"two.tfx", head + "strand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1\n", "3 numbers"},
        {"one.tfx", head + "strand 0 numVerts 1 texcoord 0 0\n0 0 0\n", "at least 2"},
        {"empty.tfx", head + "numStrands 0\n", "no strands"},
        {"order.tfx", head + "strand 5 numVerts 2 texcoord 0 0\n0 0 0\n0 1 0\n", "out of order"},
        {"negative.tfx", head + "strand 0 numVerts -2 texcoord 0 0\n0 0 0\n0 1 0\n", "numVerts"},
        {"v3.tfx", "version 3.0\nstrand 0 numVerts 2 texcoord 0 0\n0 0 0\n0 1 0\n", "version"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const auto file = dir.write_text(c.name, c.text);
        expect_file_error([&] { load_tfx(file); }, file, c.word);
    }
}

}  // namespace
}  // namespace strandlab
