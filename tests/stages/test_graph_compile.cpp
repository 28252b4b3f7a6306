// The pass graph's order and pruning (issue 12 item 1): PassGraph::compile keeps the order
// passes were added in, moves a producer ahead of an earlier reader (once, with what it
// needs), leaves a modifier of an uploaded resource where it was added, drops passes whose
// outputs nothing kept reads, and refuses a cycle.
#include <gtest/gtest.h>

#include <algorithm>

#include "pipeline/core/error.h"
#include "pipeline/graph.h"

using namespace strandlab;

namespace {

// Reads `reads`, produces `writes` (as a fill would); with `modifier`, also runs the
// atlas_alloc program (reads frame, reads and writes models).
class FakePass : public Pass {
public:
    FakePass(gpu::Context& ctx, std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
             bool modifier = false)
        : Pass(ctx), name_(std::move(name)) {
        touches(std::move(reads), std::move(writes));
        if (modifier) program("atlas_alloc");
    }
    std::string name() const override { return name_; }
    void record(PassContext&) override {}

private:
    std::string name_;
};

struct Graph {
    gpu::Context ctx{{"", true}};
    PassGraph g;
    void add(std::string name, std::vector<std::string> reads, std::vector<std::string> writes, bool modifier = false) {
        g.add(std::make_unique<FakePass>(ctx, std::move(name), std::move(reads), std::move(writes), modifier));
    }
};

}  // namespace

TEST(GraphCompile, KeepsTheOrderPassesWereAddedIn) {
    Graph t;
    t.add("a", {}, {"x"});
    t.add("b", {"x"}, {"y"});
    t.add("c", {"y"}, {"out_color"});
    t.g.compile({"out_color"});
    EXPECT_EQ(t.g.pass_names(), (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_TRUE(t.g.dropped().empty());
}

TEST(GraphCompile, AProducerMovesAheadOfAnEarlierReaderWithWhatItNeeds) {
    Graph t;
    t.add("clear", {}, {"atlas"});
    t.add("skin_shadows", {"density"}, {"skin_shadow"});
    t.add("mesh_shade", {"skin_shadow"}, {"mesh_color"});
    t.add("grids", {}, {"density_grids"});
    t.add("density", {"density_grids"}, {"density"});
    t.add("method", {"density"}, {"light_visibility"});
    t.add("compose", {"mesh_color", "light_visibility", "atlas"}, {"out_color"});
    t.g.compile({"out_color"});
    // density (and the grids it reads) run before skin_shadows, once.
    EXPECT_EQ(t.g.pass_names(), (std::vector<std::string>{"clear", "grids", "density", "skin_shadows", "mesh_shade",
                                                          "method", "compose"}));
}

TEST(GraphCompile, AModifierOfAnUploadedResourceStaysWhereItWasAdded) {
    Graph t;
    // `models` is uploaded by the CPU; the reader before the modifier reads the upload.
    t.add("reads_models", {"models"}, {"x"});
    t.add("modifies_models", {}, {}, true);
    t.add("out", {"x", "models"}, {"out_color"});
    t.g.compile({"out_color"});
    EXPECT_EQ(t.g.pass_names(), (std::vector<std::string>{"reads_models", "modifies_models", "out"}));
}

TEST(GraphCompile, DropsPassesWhoseOutputsNothingKeptReads) {
    Graph t;
    t.add("a", {}, {"x"});
    t.add("unread", {"x"}, {"debug"});
    t.add("b", {"x"}, {"out_color"});
    t.add("exported", {}, {"motion"});
    t.g.compile({"out_color", "motion"});
    EXPECT_EQ(t.g.pass_names(), (std::vector<std::string>{"a", "b", "exported"}));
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
