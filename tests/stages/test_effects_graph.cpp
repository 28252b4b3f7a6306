// "Simulate only the effects a scene calls for": a static scene's graph has no simulation,
// skinning or motion pass; an animated scene's has them, in order.
#include <algorithm>

#include "frame_fixture.h"

using namespace strandlab;
using namespace strandlab::test;

namespace {
bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }
long index_of(const std::vector<std::string>& v, const std::string& s) {
    return long(std::find(v.begin(), v.end(), s) - v.begin());
}
}  // namespace

TEST(EffectsGraph, StaticSceneHasNoSimulationSkinningOrMotion) {
    FrameRun run(scene_path("small.json"), {"resolution=32,32"});
    auto names = run.renderer->graph().pass_names();
    for (const char* p : {"simulate", "skin", "motion", "density"}) EXPECT_FALSE(has(names, p)) << p;
}

TEST(EffectsGraph, WindSceneSimulatesButHasNoMotionUnlessListed) {
    FrameRun run(scene_path("wind.json"), {"resolution=32,32", "grooms[0].procedural.strands=128",
                                           "simulation.sdf_resolution=24"});
    auto names = run.renderer->graph().pass_names();
    EXPECT_TRUE(has(names, "simulate"));
    EXPECT_FALSE(has(names, "skin"));
    EXPECT_FALSE(has(names, "motion"));
    EXPECT_LT(index_of(names, "simulate"), index_of(names, "transform"));
    auto effects = run.renderer->graph().effect_names();
    EXPECT_TRUE(has(effects, "simulation"));  // required by wind
}

TEST(EffectsGraph, HeadTurnRunsSimulateThenSkinAndMotionAfterCompose) {
    FrameRun run(scene_path("head_turn.json"), {"resolution=32,32", "grooms[0].procedural.strands=128",
                                                "simulation.sdf_resolution=24",
                                                "effects=[\"motion-vectors\",\"skinning\",\"simulation\"]"});
    auto names = run.renderer->graph().pass_names();
    ASSERT_TRUE(has(names, "simulate") && has(names, "skin") && has(names, "motion"));
    EXPECT_LT(index_of(names, "simulate"), index_of(names, "skin"));  // whatever the scene's order
    EXPECT_LT(index_of(names, "skin"), index_of(names, "transform"));
    EXPECT_GT(index_of(names, "motion"), index_of(names, "compose"));
}

TEST(EffectsGraph, AnUnreadDensityVolumeIsDropped) {
    // The simulation's density volume feeds nothing an unshadowed frame keeps.
    FrameRun run(scene_path("wind.json"), {"resolution=32,32", "grooms[0].procedural.strands=128",
                                           "simulation.sdf_resolution=24", "simulation.density_resolution=32"});
    auto names = run.renderer->graph().pass_names();
    EXPECT_FALSE(has(names, "density"));
    EXPECT_EQ(run.renderer->graph().dropped(), std::vector<std::string>{"density"});
    FrameRun vr(scene_path("wind.json"), {"resolution=32,32", "grooms[0].procedural.strands=128",
                                          "simulation.sdf_resolution=24", "simulation.density_resolution=32"},
                {}, "volume-raymarch");
    // With a method that builds its own volume, that one runs, once: the simulation's is a
    // shared producer the graph drops (it once ran too, when the driver reused the buffer's
    // handle and the simulation's handle test missed the method's new buffer).
    auto vr_names = vr.renderer->graph().pass_names();
    ASSERT_EQ(std::count(vr_names.begin(), vr_names.end(), "density"), 1);
    EXPECT_EQ(vr.renderer->graph().pass_owners()[size_t(index_of(vr_names, "density"))], "method");
    EXPECT_EQ(vr.renderer->graph().dropped(),
              std::vector<std::string>{"density (effect:simulation: shared producer)"});
}
