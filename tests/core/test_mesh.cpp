#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/core/error.h"
#include "pipeline/core/mesh.h"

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

// A tent: two triangles meeting at the ridge x = 0, z = 1, slopes towards -x and +x.
Mesh tent() {
    Mesh m;
    m.positions = {{-1, 0, 0}, {-1, 1, 0}, {0, 0, 1}, {0, 1, 1}, {2, 0, 0}, {2, 1, 0}};
    m.indices = {0, 2, 1, 1, 2, 3, 2, 4, 3, 3, 4, 5};
    return m;
}

void expect_near(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(Mesh, BoundsAndValidate) {
    Mesh m = tent();
    EXPECT_EQ(m.triangle_count(), 4u);
    EXPECT_EQ(m.bounds().lo, glm::vec3(-1, 0, 0));
    EXPECT_EQ(m.bounds().hi, glm::vec3(2, 1, 1));
    EXPECT_NO_THROW(m.validate("tent"));

    expect_error([] { Mesh{}.validate("e.obj"); }, "e.obj", "no vertices");
    Mesh bad = tent();
    bad.indices.clear();
    expect_error([&] { bad.validate("n"); }, "n", "no triangles");
    bad = tent();
    bad.indices.pop_back();
    expect_error([&] { bad.validate("n"); }, "n", "multiple of 3");
    bad = tent();
    bad.indices[5] = 6;
    expect_error([&] { bad.validate("r"); }, "r", "references vertex 6");
    bad = tent();
    bad.positions[3].y = std::numeric_limits<float>::quiet_NaN();
    expect_error([&] { bad.validate("p"); }, "p", "non-finite position");
    bad = tent();
    bad.compute_normals();
    bad.normals.pop_back();
    expect_error([&] { bad.validate("c"); }, "c", "normals for");
    bad.compute_normals();
    bad.normals[0].x = std::numeric_limits<float>::infinity();
    expect_error([&] { bad.validate("c"); }, "c", "non-finite normal");
}

TEST(Mesh, ComputeNormalsIsAreaWeighted) {
    Mesh m = tent();
    m.compute_normals();
    ASSERT_EQ(m.normals.size(), 6u);
    const glm::vec3 left = glm::normalize(glm::vec3(-1, 0, 1)), right = glm::normalize(glm::vec3(1, 0, 2));
    expect_near(m.normals[0], left);
    expect_near(m.normals[5], right);
    // Ridge vertices: left faces have area sqrt(2)/2 each, right faces sqrt(5)/2 each; vertex 2
    // touches both left triangles... and the normals are weighted by those areas.
    const float al = std::sqrt(2.0f) / 2, ar = std::sqrt(5.0f) / 2;
    expect_near(m.normals[2], glm::normalize(2 * al * left + 1 * ar * right));
    expect_near(m.normals[3], glm::normalize(1 * al * left + 2 * ar * right));
    // A vertex on no triangle still gets a unit normal.
    m.positions.emplace_back(5, 5, 5);
    m.compute_normals();
    EXPECT_NEAR(glm::length(m.normals[6]), 1.0f, 1e-6f);
}

TEST(Mesh, TransformUsesInverseTransposeForNormals) {
    for (const glm::vec3 scale : {glm::vec3(3, 1, 0.5f), glm::vec3(-2, 1, 1)}) {
        Mesh m = tent();
        m.compute_normals();
        const glm::mat4 xf = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(1, -2, 0.5f)), 0.7f,
                                                    glm::vec3(0, 1, 0)),
                                        scale);
        transform_mesh(m, xf);
        // Normals of the transformed geometry equal the transformed normals (at the flat
        // corners; ridge normals are blends that non-uniform scale changes anyway).
        Mesh ref = m;
        ref.compute_normals();
        for (size_t v : {0u, 1u, 4u, 5u}) expect_near(m.normals[v], ref.normals[v]);
        EXPECT_EQ(m.positions[2], glm::vec3(xf * glm::vec4(0, 0, 1, 1)));
    }
}

}  // namespace
}  // namespace strandlab
