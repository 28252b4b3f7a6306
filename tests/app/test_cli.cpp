// The command line as a user meets it: reports with every pass timed, and bad input
// ending in a clear message naming the file and a non-zero exit (never a crash).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "pipeline/app/render_command.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
    int code;
    std::string output;
};

CliRun run(const std::string& args) {
    std::string cmd = std::string(STRANDLAB_BIN_DIR) + "/strandlab-rt " + args + " 2>&1";
    std::array<char, 4096> buf;
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
    int status = p ? pclose(p) : -1;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("strandlab_cli_" + name + "_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

}  // namespace

TEST(Cli, RenderWritesReportWithEveryPassTimed) {
    auto dir = temp_dir("render");
    strandlab::RenderRequest req;
    req.scene = kSmall;
    req.out_dir = dir;
    req.sets = {"resolution=96,64"};
    req.timed_frames = 2;
    req.validation = true;
    nlohmann::json j = strandlab::run_render(req);
    EXPECT_TRUE(fs::exists(dir / "unshadowed.png"));
    EXPECT_TRUE(fs::exists(dir / "unshadowed.json"));
    auto disk = nlohmann::json::parse(std::ifstream(dir / "unshadowed.json"));
    EXPECT_EQ(disk["method"], "unshadowed");
    EXPECT_EQ(disk["scene"]["resolution"], nlohmann::json::array({96, 64}));
    double sum = 0;
    for (auto& p : disk["passes"]) {
        EXPECT_TRUE(p.contains("name"));
        EXPECT_GE(p["ms"].get<double>(), 0.0);
        sum += p["ms"].get<double>();
    }
    EXPECT_EQ(disk["passes"].size(), 8u);
    EXPECT_NEAR(disk["frame_ms"].get<double>(), sum, 1e-6);
    EXPECT_GT(disk["memory"]["atlas"].get<uint64_t>(), 0u);
    EXPECT_EQ(disk["segments"].get<uint64_t>(), 2048u * 16u);
    EXPECT_FALSE(disk["device"].get<std::string>().empty());
    fs::remove_all(dir);
}

TEST(Cli, HelpOnEverySubcommand) {
    for (const char* sub : {"render", "info", "methods", "inspect", "fit-coverage"}) {
        CliRun r = run(std::string(sub) + " --help");
        EXPECT_EQ(r.code, 0) << sub;
        EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
    }
}

TEST(Cli, BadInputGivesAClearMessageAndNonZeroExit) {
    auto dir = temp_dir("bad");
    // A scene with an unknown key.
    {
        auto doc = nlohmann::json::parse(std::ifstream(kSmall));
        doc["camera"]["fov"] = 30;
        std::ofstream(dir / "typo.json") << doc.dump();
    }
    // A scene whose groom file is truncated.
    {
        std::ofstream(dir / "broken.hair", std::ios::binary) << "HAIR\x01\x00";
        auto doc = nlohmann::json::parse(std::ifstream(kSmall));
        doc["grooms"][0].erase("procedural");
        doc["grooms"][0]["file"] = "broken.hair";
        std::ofstream(dir / "broken.json") << doc.dump();
    }
    std::ofstream(dir / "notjson.json") << "{ \"name\": ";
    struct Case {
        std::string args, expect;
    } cases[] = {
        {"render " + (dir / "typo.json").string() + " --out " + dir.string(), "camera.fov"},
        {"render " + (dir / "broken.json").string() + " --out " + dir.string(), "broken.hair"},
        {"render " + (dir / "notjson.json").string() + " --out " + dir.string(), "notjson.json"},
        {"render " + kSmall + " --method nope --out " + dir.string(), "unknown method 'nope'"},
        {"render " + kSmall + " --set camera.fov_y_deg=-5 --out " + dir.string(), "fov_y_deg"},
        {"render " + kSmall + " --device no-such-gpu --set resolution=32,32 --out " + dir.string(), "no-such-gpu"},
        {"inspect " + (dir / "broken.hair").string(), "broken.hair"},
        {"render /no/such/scene.json --out " + dir.string(), "scene.json"},
    };
    for (auto& c : cases) {
        CliRun r = run(c.args);
        EXPECT_NE(r.code, 0) << c.args;
        EXPECT_LT(r.code, 128) << "crashed: " << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    }
    fs::remove_all(dir);
}
