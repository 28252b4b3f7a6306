// The baked-visibility file as a loader (read_baked_sh): inputs the fuzzer
// (tests/fuzz/fuzz_baked_sh.cpp) found. The main file tests are in tests/methods/.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "methods/baked_sh_file.h"

namespace strandlab {
namespace {

// A bake of a scene without grooms has no coefficients. Reading it copied 0 bytes to the
// empty vector's null data(): undefined behaviour that UBSan reports (tests/sanitize.sh,
// tests/fuzz/run.sh) though a normal build happens to survive it.
TEST(BakedShFile, ZeroVerticesRoundTrip) {
    const auto file = std::filesystem::temp_directory_path() / ("strandlab-empty-" + std::to_string(::getpid()) + ".bsh");
    BakedSh b;
    b.order = 2;
    b.rays = 16;
    b.scene_hash = "0123456789abcdef";
    write_baked_sh(file, b);
    const BakedSh r = read_baked_sh(file);
    EXPECT_EQ(r.order, 2u);
    EXPECT_EQ(r.rays, 16u);
    EXPECT_EQ(r.vertex_count(), 0u);
    EXPECT_TRUE(r.groom_vertices.empty());
    EXPECT_TRUE(r.coeffs.empty());
    EXPECT_EQ(r.scene_hash, b.scene_hash);
    std::filesystem::remove(file);
}

}  // namespace
}  // namespace strandlab
