// "Simulate only the effects a scene calls for": a static scene's graph has no simulation,
// skinning or motion pass; an animated scene's has them, in order.
#include <algorithm>

#include "frame_fixture.h"
#include "graph_order.h"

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

TEST(EffectsGraph, HeadTurnRunsSimulateThenSkinAndMotionAfterRaster) {
    FrameRun run(scene_path("head_turn.json"), {"resolution=32,32", "grooms[0].procedural.strands=128",
                                                "simulation.sdf_resolution=24",
                                                "effects=[\"motion-vectors\",\"skinning\",\"simulation\"]"});
    auto names = run.renderer->graph().pass_names();
    ASSERT_TRUE(has(names, "simulate") && has(names, "skin") && has(names, "motion"));
    EXPECT_LT(index_of(names, "simulate"), index_of(names, "skin"));  // whatever the scene's order
    EXPECT_LT(index_of(names, "skin"), index_of(names, "transform"));
    EXPECT_GT(index_of(names, "motion"), index_of(names, "raster"));  // it reads the atlas
    EXPECT_EQ(test::data_order_violation(run.renderer->graph()), "");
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

// Issue 12 item 1: the frame's order comes from the resources its passes read and write,
// not from the order they were declared in. Every effect but the hat's, with methods that
// add passes of their own: whatever order the passes reach the graph in, it compiles the same
// order, and the frame (two frames: the simulation and the motion vectors carry state) is
// the same to the bit.
TEST(EffectsGraph, TheOrderComesFromTheDataWhateverOrderThePassesArriveIn) {
    const std::vector<std::string> sets{
        "resolution=48,48", "grooms[0].procedural.strands=192", "simulation.sdf_resolution=24",
        "effects=[\"skinning\",\"simulation\",\"wind\",\"lod\",\"occlusion-culling\",\"motion-vectors\","
        "\"skin-shadows\",\"shadow-maps\"]",
        "wind={\"direction\":[1,0,0],\"strength\":2,\"turbulence\":0.3}"};
    for (const char* method : {"volume-raymarch", "probes", "deep-opacity"}) {
        std::vector<std::string> order;
        std::vector<float> image, motion;
        std::vector<uint32_t> visibility;
        for (uint32_t seed : {0u, 1u, 2u}) {
            RenderOptions opt;
            opt.graph_add_order_seed = seed;
            FrameRun run(scene_path("head_turn.json"), sets, opt, method);
            run.renderer->run_frame(1.f);
            const auto names = run.renderer->graph().pass_names();
            EXPECT_EQ(data_order_violation(run.renderer->graph()), "") << method;
            auto img = run.get<float>("out_color");
            auto mv = run.get<float>("motion");
            auto vis = run.get<uint32_t>("light_visibility");
            if (seed == 0) {
                ASSERT_TRUE(has(names, "cull") && has(names, "simulate") && has(names, "skin_shadows") &&
                            has(names, "shadow_map") && has(names, "motion"))
                    << method;
                order = names, image = img, motion = mv, visibility = vis;
                continue;
            }
            EXPECT_EQ(names, order) << method << ", seed " << seed;
            EXPECT_TRUE(img == image) << method << ", seed " << seed << ": the image changed";
            EXPECT_TRUE(mv == motion) << method << ", seed " << seed << ": the motion vectors changed";
            EXPECT_TRUE(vis == visibility) << method << ", seed " << seed << ": the visibility changed";
        }
    }
}
