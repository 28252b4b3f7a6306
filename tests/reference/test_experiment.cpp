// The accuracy-vs-time runner and what it is built from: the per-vertex transmittance
// error, the cached references (path-traced with its own noise, exact visibility), the
// bake cache's truncation of SH orders, and a whole experiment whose in-run errors must
// equal `strandlab compare` on the images it wrote.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "methods/bake/baked_sh_bake.h"
#include "methods/reference/commands.h"
#include "methods/reference/experiment.h"
#include "methods/reference/reference_cache.h"
#include "methods/reference/transmittance_error.h"
#include "pipeline/core/error.h"
#include "pipeline/io/offline/exr_io.h"

namespace strandlab {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = STRANDLAB_SOURCE_DIR;
const fs::path kSmall = kRoot / "experiments/scenes/small.json";

fs::path fresh_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("strandlab_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

uint32_t pack4(int a, int b, int c, int d) { return uint32_t(a) | uint32_t(b) << 8 | uint32_t(c) << 16 | uint32_t(d) << 24; }

TEST(TransmittanceError, StatisticsOfKnownDifferences) {
    // 2 vertices, stride 1, lights 0 and 2 cast shadows, 1 and 3 do not (their bytes differ
    // wildly and must be ignored).
    std::vector<uint32_t> exact = {pack4(255, 0, 100, 7), pack4(0, 9, 51, 255)};
    std::vector<uint32_t> method = {pack4(204, 200, 100, 0), pack4(51, 0, 0, 0)};
    TransmittanceError e = transmittance_error(method, exact, 2, 1, {true, false, true, false});
    ASSERT_EQ(e.pairs, 4u);
    // Differences in 1/255: -51, 0, +51, -51.
    EXPECT_NEAR(e.mae, (51.0 + 0 + 51 + 51) / 4 / 255, 1e-12);
    EXPECT_NEAR(e.bias, (-51.0 + 0 + 51 - 51) / 4 / 255, 1e-12);
    EXPECT_NEAR(e.p95, 51.0 / 255, 1e-12);
    uint64_t sum = 0;
    for (auto n : e.histogram) sum += n;
    EXPECT_EQ(sum, 4u);
    // -0.2 lies in bin floor((1 - 0.2) / 2 * 40) = 16, 0 in bin 20, +0.2 in bin 24.
    EXPECT_EQ(e.histogram[16], 2u);
    EXPECT_EQ(e.histogram[20], 1u);
    EXPECT_EQ(e.histogram[24], 1u);
}

TEST(TransmittanceError, NoVisibilityMeansFullyLitAndSizesAreChecked) {
    std::vector<uint32_t> exact = {pack4(0, 255, 255, 255)};
    TransmittanceError e = transmittance_error({}, exact, 1, 1, {true});
    EXPECT_DOUBLE_EQ(e.mae, 1.0);
    EXPECT_DOUBLE_EQ(e.bias, 1.0);  // leaking everything
    EXPECT_DOUBLE_EQ(e.p95, 1.0);
    EXPECT_EQ(e.histogram[39], 1u);
    EXPECT_THROW(transmittance_error({1u}, exact, 2, 1, {true}), Error);
    EXPECT_THROW(transmittance_error({}, exact, 1, 1, std::vector<bool>(5, true)), Error);
}

TEST(ReferenceCache, VisibilityTableRoundTripsAndRejectsBadFiles) {
    fs::path dir = fresh_dir("vistable");
    VisibilityReferenceTable t;
    t.vertex_count = 3, t.light_count = 5, t.stride = 2;
    t.packed = {1, 2, 3, 4, 5, 0xffffffffu};
    t.scene_hash = "0123456789abcdef";
    t.time_s = 1.5, t.rays = 15, t.stopped = 4;
    write_visibility_table(dir / "t.slvt", t);
    VisibilityReferenceTable r = read_visibility_table(dir / "t.slvt");
    EXPECT_EQ(r.packed, t.packed);
    EXPECT_EQ(r.scene_hash, t.scene_hash);
    EXPECT_EQ(r.rays, 15u);
    EXPECT_EQ(r.stopped, 4u);
    EXPECT_TRUE(r.cached);
    // Unpacking gives floats that pack back to the same bytes.
    VisibilityTable f = unpack_visibility(r);
    EXPECT_EQ(pack_visibility(f, 2)[0] & 0xffu, 1u);
    {
        std::ofstream bad(dir / "short.slvt", std::ios::binary);
        bad << "SLVTABLE";
    }
    try {
        read_visibility_table(dir / "short.slvt");
        FAIL() << "a truncated table was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("short.slvt"), std::string::npos) << e.what();
    }
    fs::resize_file(dir / "t.slvt", fs::file_size(dir / "t.slvt") - 4);
    EXPECT_THROW(read_visibility_table(dir / "t.slvt"), Error);
    fs::remove_all(dir);
}

TEST(ReferenceCache, TruncatedBakeEqualsTheLowerOrderBake) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=64"});
    SceneAssets assets = load_assets(scene);
    BakedShSettings s;
    s.rays = 8;
    s.order = 3;
    BakedSh b3 = bake_baked_sh(scene, assets, s, nullptr, 0, false);
    s.order = 2;
    BakedSh b2 = bake_baked_sh(scene, assets, s, nullptr, 0, false);
    BakedSh t2 = truncate_baked_sh(b3, 2);
    EXPECT_EQ(t2.order, 2u);
    EXPECT_EQ(t2.coeffs, b2.coeffs);
    EXPECT_THROW(truncate_baked_sh(b2, 3), Error);

    // The cache bakes once at the highest order and serves the lower one from it.
    fs::path dir = fresh_dir("bakecache");
    double bake_s = -1;
    fs::path f2 = cached_baked_sh(scene, assets, s, 3, dir, "small", &bake_s);
    EXPECT_GE(bake_s, 0.0);
    size_t files = 0;
    for (auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".bsh";
    EXPECT_EQ(files, 2u);  // the order-3 bake and its order-2 truncation
    EXPECT_EQ(read_baked_sh(f2).coeffs, b2.coeffs);
    auto mtime = fs::last_write_time(f2);
    EXPECT_EQ(cached_baked_sh(scene, assets, s, 3, dir, "small"), f2);
    EXPECT_EQ(fs::last_write_time(f2), mtime);  // reused, not rebaked
    fs::remove_all(dir);
}

TEST(ReferenceCache, BakeKeyHoldsTheFrame) {
    // A static scene's strand frame is the world frame: one bake. A skinned scene's strand
    // frame is another bake, and its file records the frame.
    fs::path dir = fresh_dir("bakeframe");
    BakedShSettings s;
    s.rays = 2;
    BakedShSettings w = s;
    w.frame = BakedShFrame::World;
    Scene still = load_scene(kSmall, {"grooms[0].procedural.strands=64"});
    SceneAssets still_assets = load_assets(still);
    EXPECT_EQ(cached_baked_sh(still, still_assets, s, 2, dir, "small"),
              cached_baked_sh(still, still_assets, w, 2, dir, "small"));
    Scene skinned = load_scene(kSmall, {"grooms[0].procedural.strands=64", "effects=[\"skinning\"]"});
    SceneAssets skinned_assets = load_assets(skinned);
    const fs::path strand = cached_baked_sh(skinned, skinned_assets, s, 2, dir, "small");
    const fs::path world = cached_baked_sh(skinned, skinned_assets, w, 2, dir, "small");
    EXPECT_NE(strand, world);
    EXPECT_EQ(world, cached_baked_sh(still, still_assets, w, 2, dir, "small"));  // same geometry, same world bake
    EXPECT_EQ(read_baked_sh(strand).frame, shader::FRAME_ROOT_SKIN);
    EXPECT_EQ(read_baked_sh(world).frame, 0u);
    fs::remove_all(dir);
}

TEST(ReferenceCache, PathReferenceReportsItsNoiseAndIsReused) {
    Scene scene = load_scene(kSmall, {"resolution=32,32", "grooms[0].procedural.strands=256"});
    SceneAssets assets = load_assets(scene);
    fs::path dir = fresh_dir("pathref");
    PathReferenceSettings s;
    s.spp = 8, s.batches = 2, s.max_depth = 8;
    PathReference a = path_reference(scene, assets, s, dir, "small", false);
    EXPECT_FALSE(a.cached);
    EXPECT_GT(a.noise, 0.0);
    EXPECT_NEAR(a.noise, a.halves_relmse / 4, 1e-12);
    PathReference b = path_reference(scene, assets, s, dir, "small", false);
    EXPECT_TRUE(b.cached);
    EXPECT_EQ(a.image.data, b.image.data);
    EXPECT_NEAR(b.noise, a.noise, 1e-6 * a.noise);
    // More samples: less noise (relMSE ~ 1/spp; 4x the samples, allow a wide margin).
    s.spp = 32;
    PathReference c = path_reference(scene, assets, s, dir, "small", false);
    EXPECT_LT(c.noise, a.noise * 0.6);
    s.batches = 3;
    EXPECT_THROW(path_reference(scene, assets, s, dir, "small", false), Error);
    fs::remove_all(dir);
}

TEST(ReferenceCache, DownsampleBoxAveragesAndRejectsOddSizes) {
    Image img(4, 2, 3);
    for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = float(i);
    Image d = downsample_box(img, 2, 1, "img");
    ASSERT_EQ(d.width, 2);
    // Pixel (0,0) averages pixels (0,0), (1,0), (0,1), (1,1): channel 0 = (0 + 3 + 12 + 15) / 4.
    EXPECT_FLOAT_EQ(d.at(0, 0, 0), 7.5f);
    EXPECT_THROW(downsample_box(img, 3, 1, "img"), Error);
    EXPECT_THROW(downsample_box(img, 2, 2, "img"), Error);  // not one factor
}

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& f) {
    std::ifstream in(f);
    std::string line;
    std::getline(in, line);
    auto split = [](const std::string& l) {
        std::vector<std::string> out;
        std::string cur;
        bool q = false;
        for (char c : l) {
            if (c == '"') q = !q;
            else if (c == ',' && !q) out.push_back(cur), cur.clear();
            else cur += c;
        }
        out.push_back(cur);
        return out;
    };
    auto head = split(line);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        auto cells = split(line);
        EXPECT_EQ(cells.size(), head.size()) << line;
        std::map<std::string, std::string> r;
        for (size_t i = 0; i < head.size() && i < cells.size(); ++i) r[head[i]] = cells[i];
        rows.push_back(r);
    }
    return rows;
}

// A tiny experiment end to end: the errors it computes in the run equal what `strandlab
// compare` computes from the images it wrote, the exact-visibility method scores zero
// against its own reference, and a re-run reuses the cached reference and bakes.
TEST(Experiment, InRunErrorsEqualCompareOnTheWrittenImages) {
    install_offline_side();  // exact-visibility and the in-process baker, as the CLI has them
    fs::path dir = fresh_dir("experiment");
    fs::copy_file(kSmall, dir / "small.json");
    {
        std::ofstream c(dir / "config.json");
        c << R"({
  "name": "test", "out": "out", "timed_frames": 5, "warmup_frames": 1, "save_exr": true,
  "set": ["resolution=64,64", "grooms[0].procedural.strands=256"],
  "references": { "dir": "refs", "cache": "cache",
                  "path": { "spp": 4, "batches": 2, "max_depth": 6, "resolution": [32, 32] } },
  "scenes": [ { "file": "small.json", "label": "small", "crop": [8, 8, 48, 40] } ],
  "methods": [ { "name": "unshadowed" }, { "name": "exact-visibility" },
               { "name": "baked-sh", "sweep": { "rays": [8], "order": [2, 3] } },
               { "name": "volume-raymarch", "sweep": { "grid_resolution": [32], "steps": [16] } } ]
})";
    }
    ExperimentOptions o;
    o.config = dir / "config.json";
    o.plots = false;
    ASSERT_EQ(run_experiment(o), 5u);
    auto rows = read_csv(dir / "out/results.csv");
    ASSERT_EQ(rows.size(), 5u);
    const fs::path ref = dir / "out/images/small_reference-visibility.exr";
    ASSERT_TRUE(fs::exists(ref));
    const std::string bin = std::string(STRANDLAB_BIN_DIR) + "/strandlab";
    for (auto& r : rows) {
        SCOPED_TRACE(r["method"] + " " + r["params"]);
        EXPECT_EQ(r["width"], "64");
        EXPECT_EQ(r["timed_frames"], "5");
        EXPECT_GT(std::stod(r["frame_ms"]), 0.0);
        std::string stem = r["image"].substr(0, r["image"].size() - 4);
        const fs::path exr = dir / "out/images" / (stem + ".exr");
        ASSERT_TRUE(fs::exists(exr));
        ASSERT_TRUE(fs::exists(dir / "out/images" / r["heatmap"]));
        const fs::path js = dir / ("cmp_" + stem + ".json");
        std::string cmd = bin + " compare " + exr.string() + " " + ref.string() + " --json " + js.string() +
                          " > /dev/null 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        std::ifstream jf(js);
        std::stringstream ss;
        ss << jf.rdbuf();
        const std::string j = ss.str();
        auto field = [&](const std::string& key) {
            size_t p = j.find("\"" + key + "\"");
            EXPECT_NE(p, std::string::npos) << key;
            return std::stod(j.substr(j.find(':', p) + 1));
        };
        EXPECT_NEAR(std::stod(r["relmse_vis"]), field("relmse"), 1e-5 * field("relmse") + 1e-12);
        EXPECT_NEAR(std::stod(r["rmse_vis"]), field("rmse"), 1e-5 * field("rmse") + 1e-12);
        EXPECT_NEAR(std::stod(r["flip_vis"]), field("flip"), 1e-5);
        EXPECT_FALSE(r["path_noise"].empty());
        EXPECT_GT(std::stod(r["t_pairs"]), 0.0);
    }
    EXPECT_EQ(rows[0]["method"], "unshadowed");
    EXPECT_EQ(rows[1]["method"], "exact-visibility");
    EXPECT_DOUBLE_EQ(std::stod(rows[1]["t_mae"]), 0.0);
    EXPECT_DOUBLE_EQ(std::stod(rows[1]["relmse_vis"]), 0.0);
    EXPECT_DOUBLE_EQ(std::stod(rows[0]["t_bias"]), std::stod(rows[0]["t_mae"]));  // unshadowed only leaks
    // The bakes see the real crossings: closer to exact than no shadows at all. (Not a claim
    // about every method: on this sparse 256-strand groom the 32^3 volume over-darkens.)
    EXPECT_EQ(rows[2]["method"], "baked-sh");
    for (size_t i : {2, 3}) EXPECT_LT(std::stod(rows[i]["t_mae"]), std::stod(rows[0]["t_mae"]));
    EXPECT_NE(rows[2]["t_mae"], rows[3]["t_mae"]);  // order 2 and 3 are different functions
    EXPECT_GT(std::stod(rows[2]["method_ms"]), 0.0);
    EXPECT_DOUBLE_EQ(std::stod(rows[0]["method_ms"]), 0.0);

    // A re-run finds the references and bakes in the cache: none is rewritten.
    std::map<fs::path, fs::file_time_type> before;
    for (auto& e : fs::recursive_directory_iterator(dir / "cache")) before[e.path()] = fs::last_write_time(e.path());
    for (auto& e : fs::recursive_directory_iterator(dir / "refs"))
        if (e.is_regular_file()) before[e.path()] = fs::last_write_time(e.path());
    ASSERT_EQ(run_experiment(o), 5u);
    for (auto& [p, t] : before) EXPECT_EQ(fs::last_write_time(p), t) << p;
    fs::remove_all(dir);
}

// --prepare makes the exact table, the path reference and the bakes, and renders no row;
// the timing run after it then finds every one of them: nothing in the cache is added or
// rewritten, nor the path reference.
TEST(Experiment, PrepareMakesWhatTheRowsReadAndRendersNone) {
    install_offline_side();
    fs::path dir = fresh_dir("experiment-prepare");
    fs::copy_file(kSmall, dir / "small.json");
    {
        std::ofstream c(dir / "config.json");
        c << R"({
  "name": "test", "out": "out", "timed_frames": 2, "warmup_frames": 0,
  "set": ["resolution=32,32", "grooms[0].procedural.strands=128"],
  "references": { "dir": "refs", "cache": "cache",
                  "path": { "spp": 2, "batches": 2, "max_depth": 4, "resolution": [16, 16] } },
  "scenes": [ { "file": "small.json", "label": "small", "crop": [0, 0, 32, 32] } ],
  "methods": [ { "name": "unshadowed" }, { "name": "baked-sh", "sweep": { "rays": [4], "order": [2] } } ]
})";
    }
    ExperimentOptions o;
    o.config = dir / "config.json";
    o.plots = false;
    o.prepare = true;
    EXPECT_EQ(run_experiment(o), 0u);
    EXPECT_FALSE(fs::exists(dir / "out/results.csv"));
    std::map<fs::path, fs::file_time_type> made;
    for (const char* d : {"cache", "refs"})
        for (auto& e : fs::recursive_directory_iterator(dir / d))
            if (e.is_regular_file()) made[e.path()] = fs::last_write_time(e.path());
    auto count = [&](const std::string& part) {
        return std::count_if(made.begin(), made.end(),
                             [&](auto& kv) { return kv.first.filename().string().find(part) != std::string::npos; });
    };
    EXPECT_EQ(count("-visibility-"), 1);  // the exact table (its image needs a render: the timing run's)
    EXPECT_EQ(count("-path-"), 1);
    EXPECT_GE(made.size(), 3u);  // and the bake
    o.prepare = false;
    ASSERT_EQ(run_experiment(o), 2u);
    for (auto& [p, t] : made) EXPECT_EQ(fs::last_write_time(p), t) << p;
    for (auto& e : fs::recursive_directory_iterator(dir / "cache"))
        EXPECT_TRUE(made.count(e.path())) << "made by the timing run: " << e.path();
    // A config naming an unknown scene label fails in --prepare as in a run.
    o.prepare = true;
    o.scenes = {"nope"};
    EXPECT_THROW(run_experiment(o), Error);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace strandlab
