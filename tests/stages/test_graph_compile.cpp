// The pass graph's order and pruning (issue 12 item 1): PassGraph::compile orders the passes
// by the resources alone (a producer before the modifier, both before the readers; the add
// order does not matter), shares a producer, refuses two writers of one kind and a cycle, and
// drops passes whose outputs nothing kept reads.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pipeline/core/error.h"
#include "pipeline/graph.h"
#include "stages/fake_pass.h"

using namespace strandlab;

namespace {

using test::FakePass;

struct Graph {
    gpu::Context ctx{{"", true}};
    PassGraph g;
    void add(std::string name, std::vector<std::string> reads, std::vector<std::string> writes, bool modifier = false) {
        g.add(std::make_unique<FakePass>(ctx, std::move(name), std::move(reads), std::move(writes), modifier));
    }
};

}  // namespace

TEST(GraphCompile, OrdersByTheDataWhateverTheOrderPassesWereAddedIn) {
    // A frame's shape: independent chains that meet at compose.
    struct Spec {
        std::string name;
        std::vector<std::string> reads, writes;
    };
    const std::vector<Spec> specs{{"compose", {"mesh_color", "light_visibility", "atlas"}, {"out_color"}},
                                  {"method", {"density"}, {"light_visibility"}},
                                  {"density", {"density_grids"}, {"density"}},
                                  {"mesh_shade", {"skin_shadow"}, {"mesh_color"}},
                                  {"grids", {}, {"density_grids"}},
                                  {"skin_shadows", {"density"}, {"skin_shadow"}},
                                  {"clear", {}, {"atlas"}}};
    // Waves of independent passes (one barrier each), by name inside a wave.
    const std::vector<std::string> expected{"clear", "grids", "density", "method", "skin_shadows", "mesh_shade",
                                            "compose"};
    std::mt19937 rng(7);
    for (int trial = 0; trial < 8; ++trial) {
        std::vector<Spec> order = specs;
        std::shuffle(order.begin(), order.end(), rng);
        Graph t;
        for (auto& s : order) t.add(s.name, s.reads, s.writes);
        t.g.compile({"out_color"});
        EXPECT_EQ(t.g.pass_names(), expected) << "trial " << trial;
    }
}

TEST(GraphCompile, AProducerRunsBeforeTheModifierAndBothBeforeTheReaders) {
    Graph t;
    t.add("reads_state", {"cull_state"}, {"x"});
    t.add("modifies_state", {}, {}, true);  // cull_finalize: reads frame, reads and writes cull_state
    t.add("out", {"x"}, {"out_color"});
    t.add("produces_state", {"frame"}, {"cull_state"});
    t.g.compile({"out_color"});
    EXPECT_EQ(t.g.pass_names(), (std::vector<std::string>{"produces_state", "modifies_state", "reads_state", "out"}));
}

TEST(GraphCompile, RefusesTwoWritersOfOneKindNamingBoth) {
    for (bool modifiers : {false, true}) {
        Graph t;
        if (modifiers) {
            t.add("first", {}, {}, true);
            t.add("second", {}, {}, true);
        } else {
            t.add("first", {}, {"x"});
            t.add("second", {}, {"x"});
        }
        t.add("out", {modifiers ? "cull_state" : "x"}, {"out_color"});
        std::string what;
        try {
            t.g.compile({"out_color"});
        } catch (const Error& e) {
            what = e.what();
        }
        EXPECT_NE(what.find("'first (pipeline)' and 'second (pipeline)'"), std::string::npos) << what;
        EXPECT_NE(what.find(modifiers ? "read and write 'cull_state'" : "produce 'x'"), std::string::npos) << what;
    }
}

TEST(GraphCompile, DropsPassesWhoseOutputsNothingKeptReads) {
    Graph t;
    t.add("a", {}, {"x"});
    t.add("unread", {"x"}, {"debug"});
    t.add("b", {"x"}, {"out_color"});
    t.add("exported", {}, {"motion"});
    t.g.compile({"out_color", "motion"});
    EXPECT_EQ(t.g.pass_names(), (std::vector<std::string>{"a", "exported", "b"}));  // waves, then names
    EXPECT_EQ(t.g.dropped(), std::vector<std::string>{"unread"});
    EXPECT_EQ(t.g.pass_owners().size(), 3u);
}

TEST(GraphCompile, RefusesACycle) {
    Graph t;
    t.add("a", {"x"}, {"out_color"});
    t.add("b", {"y"}, {"x"});
    t.add("c", {"x"}, {"y"});
    EXPECT_THROW(t.g.compile({"out_color"}), Error);
}
