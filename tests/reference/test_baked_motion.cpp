// `strandlab baked-motion` (methods/bake/baked_motion_command.cpp) end to end on a tiny
// head_turn_rigid: the per-frame CSV and summary, and the one thing a rigid head turn must show
// (the world-space bake falls behind the strand-frame bake as the head turns).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
    std::ifstream f(p);
    std::string line;
    std::vector<std::string> head;
    std::vector<std::map<std::string, std::string>> rows;
    auto split = [](const std::string& l) {
        std::vector<std::string> out;
        std::stringstream ss(l);
        std::string c;
        while (std::getline(ss, c, ',')) out.push_back(c);
        if (!l.empty() && l.back() == ',') out.push_back("");
        return out;
    };
    if (std::getline(f, line)) head = split(line);
    while (std::getline(f, line)) {
        auto cells = split(line);
        std::map<std::string, std::string> r;
        for (size_t i = 0; i < head.size() && i < cells.size(); ++i) r[head[i]] = cells[i];
        rows.push_back(r);
    }
    return rows;
}

TEST(BakedMotion, CommandWritesPerFrameErrorsAgainstTheExactPose) {
    const fs::path out = fs::temp_directory_path() / "strandlab_test_baked_motion";
    fs::remove_all(out);
    const std::string cmd = std::string(STRANDLAB_BIN_DIR) + "/strandlab baked-motion " + STRANDLAB_SOURCE_DIR +
                            "/experiments/scenes/head_turn_rigid.json --out " + out.string() +
                            " --set grooms[0].procedural.strands=256 --set resolution=32,18 --frames 11 --rays 8"
                            " --no-rebake > " + (out.string() + ".log") + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const auto rows = read_csv(out / "head_turn_rigid.csv");
    ASSERT_EQ(rows.size(), 11u);
    for (auto& r : rows) {
        EXPECT_FALSE(r.at("mae_world").empty());
        EXPECT_FALSE(r.at("mae_strand").empty());
        EXPECT_TRUE(r.at("mae_root").empty());     // root is the strand frame without simulation
        EXPECT_TRUE(r.at("mae_rebaked").empty());  // --no-rebake
        EXPECT_EQ(std::stod(r.at("positions_mismatch_m")), 0.0);
    }
    EXPECT_LT(std::stod(rows[0].at("mean_displacement_m")), 1e-6);  // frame 0 is the rest pose (skinned: rounding)
    // Frame 10: the head has turned by 45 degrees.
    const double world = std::stod(rows[10].at("mae_world")), strand = std::stod(rows[10].at("mae_strand"));
    EXPECT_GT(std::stod(rows[10].at("mean_displacement_m")), 0.05);
    EXPECT_GT(world, strand + 0.02) << "world " << world << " strand " << strand;
    std::ifstream sf(out / "summary.json");
    const nlohmann::json s = nlohmann::json::parse(sf);
    ASSERT_EQ(s.at("scenes").size(), 1u);
    EXPECT_EQ(s["scenes"][0]["same_as"]["root"], "strand");
    EXPECT_EQ(s["scenes"][0]["frame_flags"]["strand"], "strand (root)");
    EXPECT_NE(s.at("command").get<std::string>().find("--frames 11"), std::string::npos);
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
}

}  // namespace
