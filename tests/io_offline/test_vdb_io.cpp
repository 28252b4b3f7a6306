// OpenVDB round trip: dense grids written sparsely come back with the same values, voxel
// size and world placement; bad input fails naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "pipeline/core/error.h"
#include "pipeline/io/offline/vdb_io.h"

using namespace strandlab;

namespace {
std::filesystem::path tmp(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

VoxelGrid random_grid(const std::string& name, glm::uvec3 dims, uint32_t seed) {
    VoxelGrid g;
    g.name = name;
    g.origin = glm::vec3(-0.13f, 1.37f, 0.021f);
    g.voxel_size = 0.0031f;
    g.dims = dims;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.f, 50.f);
    for (size_t i = 0; i < size_t(dims.x) * dims.y * dims.z; ++i) g.values.push_back(rng() % 3 ? 0.f : u(rng));
    g.values.front() = 0.f;  // zero borders must survive (the stored dims keep them)
    g.values.back() = 0.f;
    return g;
}
}  // namespace

TEST(VdbIo, RoundTripKeepsValuesAndTransform) {
    auto file = tmp("strandlab_vdb_roundtrip.vdb");
    std::vector<VoxelGrid> grids{random_grid("density", {17, 9, 5}, 1), random_grid("density_brows", {4, 3, 2}, 2)};
    write_vdb(file, grids);
    auto back = read_vdb(file);
    ASSERT_EQ(back.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(back[i].name, grids[i].name);
        EXPECT_EQ(back[i].dims, grids[i].dims);
        EXPECT_NEAR(back[i].voxel_size, grids[i].voxel_size, 1e-9f);
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(back[i].origin[a], grids[i].origin[a], 1e-6f);
        EXPECT_EQ(back[i].values, grids[i].values);
    }
    std::filesystem::remove(file);
}

TEST(VdbIo, BadInputNamesTheFile) {
    auto file = tmp("strandlab_vdb_bad.vdb");
    VoxelGrid g = random_grid("density", {2, 2, 2}, 3);
    g.values.pop_back();
    try {
        write_vdb(file, {g});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    g = random_grid("density", {2, 2, 2}, 3);
    g.values[1] = NAN;
    EXPECT_THROW(write_vdb(file, {g}), Error);
    EXPECT_THROW(read_vdb(tmp("strandlab_vdb_missing.vdb")), Error);
    std::ofstream(file) << "not a vdb file";
    try {
        read_vdb(file);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    std::filesystem::remove(file);
}
