// The offline side's services (issue 12 item 5): one object, installed once, the same for
// the CLI and the tests, and `strandlab bake` dispatching on what a method declares it can
// bake rather than on its name.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "methods/baked_sh.h"
#include "methods/baked_sh_file.h"
#include "methods/offline_services.h"
#include "methods/reference/commands.h"
#include "pipeline/core/error.h"

using namespace strandlab;
namespace fs = std::filesystem;

TEST(OfflineServices, InstalledOnceWithEveryService) {
    install_offline_side();
    install_offline_side();  // later calls do nothing
    ASSERT_TRUE(offline_services_installed());
    const OfflineServices& s = offline_services();
    EXPECT_TRUE(s.ply_loader);
    EXPECT_TRUE(s.image_writer);
    EXPECT_TRUE(s.vdb_writer);
    EXPECT_TRUE(s.sdf_builder) << "the OpenVDB SDF builder no longer depends on registering `bake-sdf`";
    EXPECT_TRUE(s.baked_sh_baker);
    EXPECT_EQ(s.bakes.count(kBakedVisibilityBake), 1u);
    EXPECT_THROW(install_offline_services({}), Error) << "a second, different set is refused";
    // The registered offline method is there.
    EXPECT_NO_THROW(create_method("exact-visibility"));
}

TEST(OfflineServices, OnlyMethodsThatDeclareABakeHaveOne) {
    install_offline_side();
    for (const std::string& name : method_names()) {
        const std::string kind = create_method(name)->offline_bake();
        EXPECT_EQ(!kind.empty(), name == "baked-sh") << name;
        if (!kind.empty()) EXPECT_EQ(offline_services().bakes.count(kind), 1u) << name;
    }
}

TEST(OfflineServices, TheBakeOfACapabilityWritesTheFileAndItsStatistics) {
    install_offline_side();
    const fs::path dir = fs::temp_directory_path() / ("strandlab_bake_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string scene = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";
    auto sh = [&](const std::string& args, const fs::path& err) {
        const std::string cmd = std::string(STRANDLAB_BIN_DIR) + "/strandlab bake " + scene + " " + args + " >/dev/null 2>" +
                                err.string();
        const int status = std::system(cmd.c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    const fs::path out = dir / "small.bsh";
    ASSERT_EQ(sh("--out " + out.string() + " --set rays=4 --set grooms[0].procedural.strands=64", dir / "ok.txt"), 0);
    const BakedSh b = read_baked_sh(out);
    EXPECT_EQ(b.rays, 4u);
    std::ifstream js(out.string() + ".json");
    const auto j = nlohmann::json::parse(js);
    EXPECT_EQ(j["bake"], kBakedVisibilityBake);
    EXPECT_EQ(j["method"], "baked-sh");
    EXPECT_EQ(j["vertices"].get<uint64_t>(), b.vertex_count());
    EXPECT_GT(j["rays"].get<uint64_t>(), 0u);
    // A method without a bake is refused, naming those that have one.
    const fs::path err = dir / "err.txt";
    EXPECT_NE(sh("--method volume-raymarch --out " + (dir / "x.bsh").string(), err), 0);
    std::ifstream e(err);
    const std::string text((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("method 'volume-raymarch' has no offline bake (bakeable: baked-sh)"), std::string::npos) << text;
    fs::remove_all(dir);
}
