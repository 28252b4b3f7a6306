// The offline head SDF (OpenVDB meshToSignedDistanceField) agrees with the runtime's CPU
// fallback, and its baked file is what the simulation reads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "methods/bake/sdf_bake.h"
#include "pipeline/core/assets.h"

using namespace strandlab;

TEST(SdfBake, OpenVdbMatchesTheCpuFallback) {
    Scene s = load_scene(std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json");
    SceneAssets a = load_assets(s);
    const Mesh& head = a.meshes[0];
    SdfLayout l = sdf_layout(head.bounds(), 40);
    DenseSdf vdb = bake_sdf_openvdb(head, l), cpu = compute_sdf_cpu(head, l);
    ASSERT_EQ(vdb.values.size(), cpu.values.size());
    size_t near = 0, sign_mismatch = 0;
    double worst = 0;
    for (size_t i = 0; i < cpu.values.size(); ++i) {
        float c = cpu.values[i], v = vdb.values[i];
        ASSERT_TRUE(std::isfinite(v));
        if (std::abs(c) < 0.75f * l.band) {  // inside the band both are distances
            ++near;
            worst = std::max(worst, double(std::abs(c - v)));
        }
        if (std::abs(c) > l.voxel && (c < 0) != (v < 0)) ++sign_mismatch;
    }
    std::printf("OpenVDB vs CPU SDF: %zu band voxels, worst difference %.3f voxels, %zu sign mismatches\n", near,
                worst / l.voxel, sign_mismatch);
    EXPECT_GT(near, 1000u);
    // OpenVDB computes exact distances next to the surface and propagates them outwards
    // (measured: 0.27 voxel worst on this head); the CPU fallback is exact in its band.
    EXPECT_LT(worst, 0.35 * l.voxel);
    EXPECT_EQ(sign_mismatch, 0u);
}
