// Atlas overflow that tells (issue 11, item 3): `strandlab render` reports each model's atlas
// downscale factor and whether it was dropped (JSON "atlas", frames[i].atlas) and warns on
// stderr once per render, naming every model downscaled or dropped. The atlas is made to
// overflow on purpose with pipeline.atlas_tiles, as the atlas_overflow hard case does.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "pipeline/app/render_command.h"
#include "pipeline/atlas_report.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace strandlab;

namespace {

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("strandlab_atlas_" + name + "_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

size_t count(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

// small.json at 128x128 (4x4 tiles of 32 px) with fewer strands: the groom's padded bounds
// cover every tile row and column, so it needs 16 tiles at full resolution, 4 (2x2) at 2x and
// 1 from 4x on (a 128-pixel tile holds the screen).
const std::vector<std::string> kSmallSets = {"resolution=128,128", "grooms[0].procedural.strands=512"};

json render(const std::string& scene, std::vector<std::string> sets, const fs::path& dir, int frames = 0) {
    RenderRequest req;
    req.scene = scene;
    req.out_dir = dir;
    req.sets = std::move(sets);
    req.timed_frames = 1;
    req.warmup_frames = 0;
    req.frames = frames;
    req.validation = true;
    return run_render(req);
}

// small.json with a second groom "front", the same hair moved 5 cm towards the camera: it
// is the nearer model, so atlas_alloc (far to near) places "hair" first.
fs::path two_groom_scene(const fs::path& dir) {
    json doc = json::parse(std::ifstream(kSmall));
    doc["grooms"][0]["procedural"]["strands"] = 512;
    json front = doc["grooms"][0];
    front["name"] = "front";
    front["procedural"]["seed"] = 2;
    front["transform"] = {{"translate", {0.0, 0.0, 0.05}}};
    doc["grooms"].push_back(front);
    fs::path file = dir / "two_grooms.json";
    std::ofstream(file) << doc.dump(2);
    return file;
}

struct CliRun {
    int code;
    std::string out, err;
};

CliRun cli(const std::string& args, const fs::path& dir) {
    const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string cmd = std::string(STRANDLAB_BIN_DIR) + "/strandlab-rt " + args + " >" + out.string() + " 2>" +
                            err.string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), read_text(out), read_text(err)};
}

}  // namespace

TEST(AtlasReport, NoOverflowIsFactorOneNothingDroppedNoWarning) {
    auto dir = temp_dir("none");
    json j = render(kSmall, kSmallSets, dir);
    const json& a = j.at("atlas");
    EXPECT_EQ(a.at("capacity_tiles"), 4 * 4 + 4 + 4 + 1) << "the default: the screen plus a row, a column and one";
    EXPECT_FALSE(a.at("overflowed").get<bool>());
    ASSERT_EQ(a.at("models").size(), 1u);
    const json& m = a.at("models")[0];
    EXPECT_EQ(m.at("name"), "hair");
    EXPECT_EQ(m.at("groom"), 0);
    EXPECT_EQ(m.at("status"), "full");
    EXPECT_EQ(m.at("downscale"), 1);
    EXPECT_FALSE(m.at("dropped").get<bool>());
    EXPECT_EQ(m.at("tiles_full"), 16);
    EXPECT_EQ(m.at("tiles"), 16);
    EXPECT_TRUE(a.at("warnings").empty());
    // The JSON on disk is the one returned.
    EXPECT_EQ(json::parse(std::ifstream(dir / "unshadowed.json")).at("atlas"), a);

    CliRun r = cli("render " + kSmall + " --set resolution=128,128 --set grooms[0].procedural.strands=512 "
                   "--frames-timed 1 --warmup 0 --out " + dir.string(), dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(count(r.err, "atlas overflow"), 0u) << r.err;
    EXPECT_EQ(count(r.err, "[warning]"), 0u) << r.err;
    EXPECT_EQ(count(r.err, "atlas: 25 tiles of 32px: 'hair' full resolution"), 1u) << r.err;
    fs::remove_all(dir);
}

// The factor follows the tile arithmetic above: the smallest power of two at which the
// tiles fit, 16 -> 4 -> 1 tiles at 1x, 2x, 4x.
TEST(AtlasReport, DownscaleFactorFollowsTheTileArithmetic) {
    auto dir = temp_dir("factor");
    struct Case {
        uint32_t tiles, factor, got;
    } cases[] = {{16, 1, 16}, {15, 2, 4}, {4, 2, 4}, {3, 4, 1}, {1, 4, 1}};
    for (const Case& c : cases) {
        auto sets = kSmallSets;
        sets.push_back("pipeline.atlas_tiles=" + std::to_string(c.tiles));
        const json a = render(kSmall, sets, dir).at("atlas");
        const json& m = a.at("models").at(0);
        EXPECT_EQ(a.at("capacity_tiles"), c.tiles);
        EXPECT_EQ(m.at("tiles_full"), 16) << c.tiles << " tiles";
        EXPECT_EQ(m.at("downscale"), c.factor) << c.tiles << " tiles";
        EXPECT_EQ(m.at("tiles"), c.got) << c.tiles << " tiles";
        EXPECT_FALSE(m.at("dropped").get<bool>()) << c.tiles << " tiles";
        EXPECT_EQ(m.at("status"), c.factor == 1 ? "full" : "downscaled") << c.tiles << " tiles";
        EXPECT_EQ(a.at("overflowed").get<bool>(), c.factor > 1) << c.tiles << " tiles";
        ASSERT_EQ(a.at("warnings").size(), c.factor > 1 ? 1u : 0u) << c.tiles << " tiles";
        if (c.factor > 1)
            EXPECT_NE(a.at("warnings")[0].get<std::string>().find("groom 'hair' (grooms[0]) was downscaled " +
                                                                   std::to_string(c.factor) + "x"),
                      std::string::npos)
                << a.at("warnings")[0];
    }
    fs::remove_all(dir);
}

// Two grooms, one tile: at 16x each still needs one tile (the whole 128-pixel screen), 2 > 1,
// so the first placed ("hair", the farther) is drawn at 16x and "front" is dropped. The
// warnings name both, once each, on stderr.
TEST(AtlasReport, ModelDroppedWhenEven16xDoesNotFitIsNamed) {
    auto dir = temp_dir("drop");
    const fs::path scene = two_groom_scene(dir);
    CliRun r = cli("render " + scene.string() + " --set resolution=128,128 --set pipeline.atlas_tiles=1 "
                   "--frames-timed 1 --warmup 0 --out " + dir.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(count(r.err, "[warning] atlas overflow: groom 'front' (grooms[1]) was dropped (not drawn): even "
                           "downscaled 16x it did not fit the 1-tile atlas"), 1u) << r.err;
    EXPECT_EQ(count(r.err, "[warning] atlas overflow: groom 'hair' (grooms[0]) was downscaled 16x"), 1u) << r.err;
    EXPECT_EQ(count(r.err, "[warning]"), 2u) << r.err;
    EXPECT_EQ(count(r.err, "atlas: 1 tiles of 32px: 'hair' downscaled 16x, 'front' dropped"), 1u) << r.err;

    const json a = json::parse(std::ifstream(dir / "unshadowed.json")).at("atlas");
    EXPECT_TRUE(a.at("overflowed").get<bool>());
    ASSERT_EQ(a.at("models").size(), 2u);
    const json &hair = a.at("models")[0], &front = a.at("models")[1];
    EXPECT_EQ(hair.at("name"), "hair");
    EXPECT_EQ(hair.at("downscale"), 16);
    EXPECT_FALSE(hair.at("dropped").get<bool>());
    EXPECT_EQ(hair.at("tiles"), 1);
    EXPECT_EQ(front.at("name"), "front");
    EXPECT_EQ(front.at("groom"), 1);
    EXPECT_EQ(front.at("status"), "dropped");
    EXPECT_TRUE(front.at("dropped").get<bool>());
    EXPECT_EQ(front.at("downscale"), 16);
    EXPECT_EQ(front.at("tiles"), 0);
    EXPECT_GT(front.at("tiles_full").get<int>(), 0);
    EXPECT_EQ(a.at("warnings").size(), 2u);

    // The same with two tiles: from 4x on each needs one, so both fit at 4x, nothing dropped.
    const json b = render(scene.string(), {"resolution=128,128", "pipeline.atlas_tiles=2"}, dir).at("atlas");
    EXPECT_EQ(b.at("models")[0].at("downscale"), 4);
    EXPECT_EQ(b.at("models")[1].at("downscale"), 4);
    EXPECT_FALSE(b.at("models")[0].at("dropped").get<bool>());
    EXPECT_FALSE(b.at("models")[1].at("dropped").get<bool>());
    fs::remove_all(dir);
}

// A sequence warns once for the whole render, with the per-frame allocation in frames[i].
TEST(AtlasReport, SequenceWarnsOnceWithFrameCounts) {
    auto dir = temp_dir("seq");
    CliRun r = cli("render " + kSmall + " --set resolution=128,128 --set grooms[0].procedural.strands=512 "
                   "--set pipeline.atlas_tiles=1 --frames 3 --frames-timed 1 --warmup 0 --out " + dir.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(count(r.err, "atlas overflow: groom 'hair' (grooms[0]) was downscaled 4x in 3 of 3 frames"), 1u) << r.err;
    EXPECT_EQ(count(r.err, "[warning]"), 1u) << r.err;
    const json j = json::parse(std::ifstream(dir / "unshadowed.json"));
    EXPECT_EQ(j.at("atlas").at("frames"), 3);
    EXPECT_EQ(j.at("atlas").at("models")[0].at("frames_downscaled"), 3);
    EXPECT_EQ(j.at("atlas").at("models")[0].at("frames_dropped"), 0);
    ASSERT_EQ(j.at("frames").size(), 3u);
    for (const json& f : j.at("frames")) EXPECT_EQ(f.at("atlas").at("models")[0].at("downscale"), 4);
    fs::remove_all(dir);
}

// The worst frame wins (dropped before any downscale, then the larger factor); the counts
// say how many frames had each.
TEST(AtlasReport, WorstFrameAndCountsOverFrames) {
    Scene scene;
    scene.grooms.resize(1);
    scene.grooms[0].name = "g";
    auto frame = [&](uint32_t drawn, uint32_t shift, uint32_t tiles_full) {
        shader::ModelAtlasGpu m{};
        m.atlas = glm::uvec4(0, shift, drawn, tiles_full);
        m.tile_rect = glm::uvec4(0, 0, drawn ? 1 : 0, drawn ? 1 : 0);
        return atlas_frame({m}, {0}, scene, 8);
    };
    AtlasReport rep;
    rep.add(frame(1, 0, 4));   // full
    EXPECT_FALSE(rep.overflowed());
    EXPECT_TRUE(rep.warnings().empty());
    rep.add(frame(1, 3, 40));  // 8x
    rep.add(frame(1, 1, 12));  // 2x
    rep.add(frame(0, 0, 0));   // off screen: no tiles asked, not a drop
    EXPECT_EQ(rep.json().at("models")[0].at("downscale"), 8);
    EXPECT_EQ(rep.json().at("models")[0].at("tiles_full"), 40);
    rep.add(frame(0, 4, 300));  // dropped
    const json j = rep.json();
    const json& m = j.at("models")[0];
    EXPECT_EQ(j.at("frames"), 5);
    EXPECT_EQ(m.at("status"), "dropped");
    EXPECT_EQ(m.at("frames_downscaled"), 2);
    EXPECT_EQ(m.at("frames_dropped"), 1);
    ASSERT_EQ(rep.warnings().size(), 1u);
    EXPECT_NE(rep.warnings()[0].find("groom 'g' (grooms[0]) was dropped (not drawn) in 3 of 5 frames"), std::string::npos)
        << rep.warnings()[0];
    EXPECT_EQ(to_json(frame(0, 2, 0)).at("models")[0].at("status"), "off_screen");
    EXPECT_EQ(to_json(frame(0, 2, 0)).at("models")[0].at("downscale"), 1);
}

TEST(AtlasReport, AnAtlasTooLargeForTheDeviceIsAClearError) {
    auto dir = temp_dir("big");
    CliRun r = cli("render " + kSmall + " --set resolution=32,32 --set pipeline.atlas_tiles=4000000000 --out " +
                   dir.string(), dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("pipeline.atlas_tiles=4000000000: the atlas would take"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("at most"), std::string::npos) << r.err;
    // Past 2^32 it would wrap in the renderer's 32-bit option: refused when parsed.
    r = cli("render " + kSmall + " --set resolution=32,32 --set pipeline.atlas_tiles=5000000000 --out " + dir.string(), dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("pipeline: parameter 'atlas_tiles' must be an integer 0..4294967295"), std::string::npos)
        << r.err;
    fs::remove_all(dir);
}
