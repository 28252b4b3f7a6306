// The command line as a user meets it: reports with every pass timed, and bad input
// ending in a clear message naming the file and a non-zero exit (never a crash).
#include <gtest/gtest.h>

#include <array>
#include <set>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "methods/visibility_method.h"
#include "pipeline/app/render_command.h"
#include "pipeline/app/set_overrides.h"
#include "pipeline/core/error.h"
#include "pipeline/renderer.h"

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

// Runs a binary with stdout and stderr captured apart; returns the exit code.
int run_split(const std::string& binary, const std::string& args, const fs::path& out, const fs::path& err) {
    const std::string cmd = std::string(STRANDLAB_BIN_DIR) + "/" + binary + " " + args + " >" + out.string() + " 2>" +
                            err.string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("strandlab_cli_" + name + "_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

// A render of the small scene into `dir` at `resolution` ("W,H").
strandlab::RenderRequest small_render(const fs::path& dir, const std::string& resolution, int timed_frames) {
    strandlab::RenderRequest req;
    req.scene = kSmall;
    req.out_dir = dir;
    req.sets = {"resolution=" + resolution};
    req.timed_frames = timed_frames;
    return req;
}

}  // namespace

TEST(Cli, RenderWritesReportWithEveryPassTimed) {
    auto dir = temp_dir("render");
    strandlab::RenderRequest req = small_render(dir, "96,64", 2);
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
    EXPECT_EQ(disk["passes"].size(), 9u);  // the frame passes of a static scene, vertex_list among them
    EXPECT_NEAR(disk["frame_ms"].get<double>(), sum, 1e-6);
    EXPECT_GT(disk["memory"]["atlas"].get<uint64_t>(), 0u);
    EXPECT_EQ(disk["memory_owner"]["atlas"], "pipeline");
    EXPECT_EQ(disk["memory_owner"].size(), disk["memory"].size());
    // Each buffer's size rule, whose units times bytes each are its size.
    EXPECT_EQ(disk["memory_rule"]["clip_vertices"]["unit"], "drawn vertex");
    EXPECT_EQ(disk["memory_rule"]["positions"]["unit"], "groom vertex");
    EXPECT_EQ(disk["memory_rule"]["atlas"]["unit"], "atlas pixel");
    for (const char* b : {"clip_vertices", "shaded", "positions", "atlas", "out_color"})
        EXPECT_EQ(disk["memory_rule"][b]["count"].get<uint64_t>() * disk["memory_rule"][b]["bytes_each"].get<uint64_t>(),
                  disk["memory"][b].get<uint64_t>())
            << b;
    EXPECT_TRUE(disk["dropped_passes"].empty());
    EXPECT_EQ(disk["segments"].get<uint64_t>(), 2048u * 16u);
    // Every strand's vertices end a drawn segment: all of them are listed for shading.
    EXPECT_EQ(disk["shaded_vertices"]["listed"].get<uint64_t>(), 2048u * 17u);
    EXPECT_EQ(disk["shaded_vertices"]["of"].get<uint64_t>(), 2048u * 17u);
    EXPECT_FALSE(disk["device"].get<std::string>().empty());
    fs::remove_all(dir);
}

// --pipeline-stats: the driver's statistics of every pipeline the frame created, or (lavapipe
// has no VK_KHR_pipeline_executable_properties) the reason there are none; no key without it.
TEST(Cli, PipelineStatisticsAreReportedOrTheirAbsenceIsExplained) {
    auto dir = temp_dir("pipeline-stats");
    strandlab::RenderRequest req = small_render(dir, "64,64", 1);
    nlohmann::json plain = strandlab::run_render(req);
    EXPECT_FALSE(plain.contains("pipeline_statistics"));
    req.pipeline_stats = true;
    nlohmann::json j = strandlab::run_render(req)["pipeline_statistics"];
    ASSERT_TRUE(j["supported"].is_boolean());
    if (j["supported"].get<bool>()) {
        EXPECT_TRUE(j["why_not"].get<std::string>().empty());
        ASSERT_FALSE(j["programs"].empty());
        EXPECT_GE(j["programs"].size(), 5u);  // every frame pass's program at least
        for (auto& [key, stats] : j["programs"].items()) {
            EXPECT_NE(key.find('['), std::string::npos) << key;  // name[spec]
            EXPECT_FALSE(stats.empty()) << key;
        }
    } else {
        EXPECT_NE(j["why_not"].get<std::string>().find("VK_KHR_pipeline_executable_properties"), std::string::npos);
        EXPECT_TRUE(j["programs"].empty());
    }
    fs::remove_all(dir);
}

TEST(Cli, HelpOnEverySubcommand) {
    for (const char* sub : {"render", "info", "methods", "effects", "inspect", "fit-coverage"}) {
        CliRun r = run(std::string(sub) + " --help");
        EXPECT_EQ(r.code, 0) << sub;
        EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
    }
}

// One parameter table: `methods` and `effects` list every method, effect and pipeline option
// with its default and range, from the tables the validation uses.
TEST(Cli, MethodsAndEffectsListTheirParameterTables) {
    CliRun m = run("methods --json");
    ASSERT_EQ(m.code, 0) << m.output;
    nlohmann::json methods = nlohmann::json::parse(m.output);
    bool saw_range = false;
    for (auto& method : methods)
        for (auto& p : method["parameters"]) {
            EXPECT_FALSE(p["range"].get<std::string>().empty()) << method["name"] << "." << p["name"];
            saw_range |= method["name"] == "deep-opacity" && p["name"] == "map_size" && p["range"] == "8..4096";
        }
    EXPECT_TRUE(saw_range);
    CliRun e = run("effects --json");
    ASSERT_EQ(e.code, 0) << e.output;
    nlohmann::json effects = nlohmann::json::parse(e.output);
    std::set<std::string> names, sections;
    for (auto& effect : effects["effects"]) {
        names.insert(effect["name"].get<std::string>());
        EXPECT_FALSE(effect["description"].get<std::string>().empty()) << effect["name"];
        for (auto& sec : effect["sections"]) sections.insert(sec["section"].get<std::string>());
    }
    for (const char* n : {"simulation", "wind", "skinning", "lod", "occlusion-culling", "hat-culling", "motion-vectors",
                          "skin-shadows", "shadow-maps"})
        EXPECT_TRUE(names.count(n)) << n;
    EXPECT_EQ(sections, (std::set<std::string>{"hat", "lod", "motion_vectors", "shadow_maps", "simulation",
                                               "skin_shadows", "wind"}));
    // alpha_degree, atlas_tiles, every_vertex, alias_transients, raster_order, shaded_format
    ASSERT_EQ(effects["pipeline"].size(), 6u);
    EXPECT_EQ(effects["pipeline"][0]["name"], "alpha_degree");
    EXPECT_EQ(effects["pipeline"][3]["name"], "alias_transients");
    EXPECT_EQ(effects["pipeline"][4]["name"], "raster_order");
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

// Logs and errors go to stderr, stdout carries only the requested output: a failing
// `inspect --json > out.json` leaves out.json empty, and a verbose one leaves it parseable.
TEST(Cli, ErrorsAndLogsGoToStderrSoJsonOnStdoutStaysClean) {
    auto dir = temp_dir("streams");
    const fs::path broken = dir / "broken.tfx";
    {
        std::ofstream f(broken, std::ios::binary);
        const float version = 4.0f;
        f.write(reinterpret_cast<const char*>(&version), sizeof version);
        f << "truncated header";
    }
    const fs::path out = dir / "out.json", err = dir / "err.txt";
    std::vector<std::string> binaries = {"strandlab-rt"};
    if (fs::exists(fs::path(STRANDLAB_BIN_DIR) / "strandlab")) binaries.push_back("strandlab");
    for (const std::string& bin : binaries) {
        EXPECT_EQ(run_split(bin, "inspect " + broken.string() + " --json", out, err), 1) << bin;
        EXPECT_EQ(read_text(out), "") << bin << ": stdout must carry no error";
        const std::string e = read_text(err);
        EXPECT_NE(e.find(broken.string() + ": file is truncated"), std::string::npos) << bin << ": stderr: " << e;

        // Success with debug logging on (-v): this head names a material that no material
        // file defines (the OBJ loader reads none), which it logs at debug level. The log goes to stderr, and stdout
        // is exactly the JSON document.
        const fs::path head = fs::path(STRANDLAB_SHARED_DATA) / "digital-salon/female_head.obj";
        EXPECT_EQ(run_split(bin, "-v inspect " + head.string() + " --json", out, err), 0) << bin;
        const nlohmann::json d = nlohmann::json::parse(read_text(out), nullptr, false);
        ASSERT_FALSE(d.is_discarded()) << bin << ": stdout is not JSON: " << read_text(out);
        EXPECT_EQ(d["kind"], "mesh") << bin;
        EXPECT_EQ(d["source"], head.string()) << bin;
        const std::string log = read_text(err);
        EXPECT_NE(log.find("[debug] " + head.string() + ": material [ 'material_0' ] not found"), std::string::npos) << bin << ": " << log;
    }
    fs::remove_all(dir);
}

// `--set` is split in one place for render and bake: method parameters (by name or
// method.NAME), pipeline options (pipeline.NAME, checked by their table), scene key paths.
TEST(Cli, SetOverridesSplitOnceAndCheckThePipelineTable) {
    using namespace strandlab;
    auto method = create_method("volume-raymarch");
    const SetOverrides s = split_set_overrides(
        {"steps=8", "method.early_stop=false", "pipeline.every_vertex=1", "lod.tile_budget=5", "resolution=64,64"}, *method);
    EXPECT_EQ(s.method, (nlohmann::json{{"steps", 8}, {"early_stop", false}}));
    EXPECT_EQ(s.pipeline, (nlohmann::json{{"every_vertex", 1}}));
    EXPECT_EQ(s.scene, (std::vector<std::string>{"lod.tile_budget=5", "resolution=64,64"}));
    EXPECT_THROW(split_set_overrides({"pipeline.nope=1"}, *method), Error);
    EXPECT_THROW(split_set_overrides({"steps"}, *method), Error);
    RenderOptions o;
    apply_pipeline_params(o, s.pipeline);
    EXPECT_TRUE(o.every_vertex);
    EXPECT_EQ(o.alpha_degree, RenderOptions{}.alpha_degree);  // untouched: not set
    try {
        apply_pipeline_params(o, {{"atlas_tiles", -1}});
        ADD_FAILURE() << "atlas_tiles=-1 accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pipeline: parameter 'atlas_tiles'"), std::string::npos) << e.what();
    }
    // The table's defaults are RenderOptions' defaults.
    const RenderOptions d;
    EXPECT_EQ(find_param(pipeline_params(), "alpha_degree")->default_value, d.alpha_degree);
    EXPECT_EQ(find_param(pipeline_params(), "atlas_tiles")->default_value, d.atlas_tiles);
    EXPECT_EQ(find_param(pipeline_params(), "every_vertex")->default_value, d.every_vertex);
    // A method's own table refuses out-of-range values, naming the method.
    try {
        method->configure({{"steps", 0}});
        ADD_FAILURE() << "steps=0 accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("method 'volume-raymarch': parameter 'steps'"), std::string::npos) << e.what();
    }
}

// bench raster's "atlas vs first row" compares each variant's own atlas: under the hat the
// cull pass removes hair that the no-culling row draws (it must differ), while the culled rows
// draw the same fragments in other orders (identical). It once read the atlas after the
// speed-of-light replay, which made every row "identical".
TEST(Cli, BenchRasterComparesEachVariantsOwnAtlas) {
    const std::string hat = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/hat.json";
    CliRun r = run("bench raster " + hat + " --set resolution=96,96 --repeat 1 --only 'no culling'");
    ASSERT_EQ(r.code, 0) << r.output;
    auto row = [&](const std::string& label) {
        size_t at = r.output.find("\n" + label);
        return at == std::string::npos ? std::string() : r.output.substr(at + 1, r.output.find('\n', at + 1) - at - 1);
    };
    const std::string first = row("rule64, flattened, sorted + Morton"), unsorted = row("rule64, flattened, unsorted");
    const std::string all = row("rule64, flattened, no culling");
    ASSERT_FALSE(first.empty() || unsorted.empty() || all.empty()) << r.output;
    EXPECT_NE(first.find("identical"), std::string::npos) << first;
    EXPECT_NE(unsorted.find("identical"), std::string::npos) << unsorted;
    EXPECT_NE(all.find("differs"), std::string::npos) << "the hat culls hair the no-culling row draws: " << all;
}
