#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/core/error.h"
#include "pipeline/core/groom.h"

namespace strandlab {
namespace {

void expect_error(const std::function<void()>& f, const std::string& where, const std::string& word) {
    try {
        f();
        ADD_FAILURE() << "expected an error containing '" << word << "'";
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(where + ":", 0), 0u) << msg;
        EXPECT_NE(msg.find(word), std::string::npos) << msg;
    }
}

// Strand s has 2 + s % 4 vertices at x = s; thickness encodes (strand, vertex).
Groom make_groom(size_t strands) {
    Groom g;
    for (size_t s = 0; s < strands; ++s) {
        std::vector<glm::vec3> pts;
        for (size_t v = 0; v < 2 + s % 4; ++v) {
            pts.emplace_back(float(s), float(v), 0.0f);
            g.thickness.push_back(float(s) + 0.01f * float(v));
        }
        g.add_strand(pts);
    }
    return g;
}

TEST(Groom, AddStrandCountsAndBounds) {
    Groom g;
    g.add_strand({{0, 0, 0}, {1, 2, 3}});
    g.add_strand({{-1, 0, 0}, {0, 5, 0}, {0, 6, -2}});
    EXPECT_EQ(g.strand_count(), 2u);
    EXPECT_EQ(g.vertex_count(), 5u);
    EXPECT_EQ(g.segment_count(), 3u);
    EXPECT_EQ(g.strand_offsets, (std::vector<uint32_t>{0, 2, 5}));
    EXPECT_EQ(g.strand_size(1), 3u);
    EXPECT_EQ(g.bounds().lo, glm::vec3(-1, 0, -2));
    EXPECT_EQ(g.bounds().hi, glm::vec3(1, 6, 3));
    EXPECT_TRUE(Groom{}.bounds().empty());
    EXPECT_NO_THROW(g.validate("g"));
}

TEST(Groom, ValidateNamesTheProblem) {
    expect_error([] { Groom{}.validate("empty.hair"); }, "empty.hair", "no strands");
    {
        Groom g;
        g.add_strand({{0, 0, 0}, {1, 0, 0}});
        g.add_strand({{0, 0, 0}});
        expect_error([&] { g.validate("one"); }, "one", "at least 2");
    }
    {
        Groom g = make_groom(3);
        g.strand_offsets.back() += 1;
        expect_error([&] { g.validate("end"); }, "end", "inconsistent");
        g = make_groom(3);
        std::swap(g.strand_offsets[1], g.strand_offsets[2]);
        expect_error([&] { g.validate("order"); }, "order", "inconsistent");
        g = make_groom(3);
        g.strand_offsets[0] = 1;
        expect_error([&] { g.validate("first"); }, "first", "inconsistent");
    }
    {
        Groom g = make_groom(3);
        g.positions[4].z = std::numeric_limits<float>::quiet_NaN();
        expect_error([&] { g.validate("nan"); }, "nan", "non-finite position");
        g = make_groom(3);
        g.positions[0].x = std::numeric_limits<float>::infinity();
        expect_error([&] { g.validate("inf"); }, "inf", "non-finite position");
    }
    {
        Groom g = make_groom(3);
        g.thickness[2] = std::numeric_limits<float>::quiet_NaN();
        expect_error([&] { g.validate("t"); }, "t", "non-finite thickness");
        g.thickness[2] = -1e-3f;
        expect_error([&] { g.validate("t"); }, "t", "negative thickness");
        g.thickness.pop_back();
        expect_error([&] { g.validate("t"); }, "t", "thickness has");
    }
}

TEST(Groom, TransformScalesThenTranslatesAndScalesThickness) {
    Groom g = make_groom(2);
    const glm::mat4 m = glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)), glm::vec3(0.5f));
    transform_groom(g, m, 0.5f);
    EXPECT_EQ(g.positions[0], glm::vec3(1, 2, 3));
    EXPECT_EQ(g.positions[4], glm::vec3(1.5f, 3.0f, 3.0f));  // (1, 2, 0) -> 0.5 p + t
    EXPECT_FLOAT_EQ(g.thickness[4], 0.5f * 1.02f);
}

// The strands of g as (positions, thickness) pairs, in order.
std::vector<std::pair<std::vector<glm::vec3>, std::vector<float>>> strands_of(const Groom& g) {
    std::vector<std::pair<std::vector<glm::vec3>, std::vector<float>>> out;
    for (size_t s = 0; s < g.strand_count(); ++s) {
        const auto a = g.strand_offsets[s], b = g.strand_offsets[s + 1];
        out.emplace_back(std::vector<glm::vec3>(g.positions.begin() + a, g.positions.begin() + b),
                         std::vector<float>(g.thickness.begin() + a, g.thickness.begin() + b));
    }
    return out;
}

TEST(Groom, ShuffleIsADeterministicPermutationOfWholeStrands) {
    const Groom original = make_groom(64);
    Groom a = original, b = original, c = original;
    shuffle_strands(a, 7);
    shuffle_strands(b, 7);
    shuffle_strands(c, 8);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.strand_offsets, b.strand_offsets);
    EXPECT_EQ(a.thickness, b.thickness);
    EXPECT_NE(a.positions, c.positions);
    EXPECT_NE(a.positions, original.positions);  // not the identity
    EXPECT_NO_THROW(a.validate("shuffled"));

    // Same multiset of strands; each strand keeps its own thickness (encoded from its x).
    auto before = strands_of(original), after = strands_of(a);
    ASSERT_EQ(after.size(), before.size());
    for (const auto& [pts, th] : after)
        for (size_t v = 0; v < pts.size(); ++v) ASSERT_FLOAT_EQ(th[v], pts[v].x + 0.01f * float(v));
    const auto key = [](const auto& s) { return s.first.front().x; };
    std::sort(after.begin(), after.end(), [&](const auto& x, const auto& y) { return key(x) < key(y); });
    EXPECT_EQ(after, before);

    // Strands moved a lot, not just a few swaps.
    size_t fixed = 0;
    for (size_t s = 0; s < a.strand_count(); ++s) fixed += a.positions[a.strand_offsets[s]].x == float(s);
    EXPECT_LT(fixed, 16u);
}

TEST(Groom, ShuffleWithoutThicknessAndTinyGrooms) {
    Groom g = make_groom(12);
    g.thickness.clear();
    shuffle_strands(g, 1);
    EXPECT_TRUE(g.thickness.empty());
    EXPECT_NO_THROW(g.validate("g"));
    Groom one = make_groom(1);
    shuffle_strands(one, 1);
    EXPECT_EQ(one.positions, make_groom(1).positions);
    Groom none;
    shuffle_strands(none, 1);
    EXPECT_EQ(none.strand_count(), 0u);
}

}  // namespace
}  // namespace strandlab
