// The compose pass with transparents (shaders/stages/compose.comp.glsl): the GPU follows the
// CPU compositor on the same items; a pane in front of everything blends the frame exactly;
// hair writes its depth for the soft particles drawn after it.
#include <cmath>

#include "raster_compare.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {
// Glass just in front of the camera of small.json (eye at z = 1, looking down -z), covering the view.
const char* kFrontGlass =
    R"(transparents=[{"name":"front","type":"glass","center":[0,1.45,0.9],"size":[1,1],"color":[0.2,0.6,0.9],"opacity":0.5}])";
// Glass behind the head, smoke around the hair (some particles behind it, some in front).
const char* kMixed =
    R"(transparents=[{"name":"back","type":"glass","center":[0,1.45,-0.3],"size":[1,1],"color":[0.1,0.2,0.5],"opacity":0.6},)"
    R"({"name":"smoke","type":"particles","center":[0,1.45,0.05],"extent":[0.15,0.12,0.15],"count":40,"radius":0.04,)"
    R"("softness":0.05,"opacity":0.5,"color":[0.5,0.5,0.5],"seed":3}])";
}  // namespace

TEST(ComposeTransparents, GpuFollowsTheCpuCompositor) {
    FrameRun run(scene_path("small.json"), {"resolution=128,128", kMixed});
    auto items = run.get<glm::uvec4>("compose_items");
    ASSERT_EQ(items[0].x, 3u);  // hair, glass and smoke
    auto c = strandlab::test::compare(run, 2);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LT(c.max_image_diff, 1e-4);
    // The report names what was drawn, back to front: the hair (about 1 m away, sorted 0.5 m
    // farther), the pane 1.3 m away (no sort_bias), the smoke around the head.
    const auto& order = run.renderer->composition_report();
    ASSERT_EQ(order.size(), 3u);
    EXPECT_EQ(order[0]["name"], "hair");
    EXPECT_EQ(order[0]["kind"], "hair");
    EXPECT_EQ(order[1]["name"], "back");
    EXPECT_EQ(order[1]["kind"], "glass");
    EXPECT_EQ(order[2]["name"], "smoke");
    EXPECT_EQ(order[2]["kind"], "particles");
    for (size_t i = 1; i < order.size(); ++i)
        EXPECT_GE(order[i - 1]["sort_distance"].get<float>(), order[i]["sort_distance"].get<float>());
}

TEST(ComposeTransparents, PaneInFrontBlendsTheWholeFrame) {
    FrameRun plain(scene_path("small.json"), {"resolution=96,96"});
    FrameRun glass(scene_path("small.json"), {"resolution=96,96", kFrontGlass});
    auto items = glass.get<glm::uvec4>("compose_items");
    ASSERT_EQ(items[0].x, 2u);
    EXPECT_EQ(items[2].x, shader::COMPOSE_TRANSPARENT);  // nearest, so drawn last
    Image a = plain.renderer->read_image(), b = glass.renderer->read_image();
    const glm::vec3 c(0.2f, 0.6f, 0.9f);
    double worst = 0;
    for (size_t i = 0; i < a.pixel_count(); ++i)
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, double(std::abs(b.data[i * 3 + k] - (0.5f * c[k] + 0.5f * a.data[i * 3 + k]))));
    EXPECT_LT(worst, 1e-5);
}

TEST(ComposeTransparents, HairWritesItsDepthWhereItIsDense) {
    // small.json's 2,048 strands are sparse: few pixels reach alpha 0.5, so the test lowers it.
    FrameRun run(scene_path("small.json"), {"resolution=128,128", R"(composition={"hair_depth_alpha":0.2})"});
    auto mesh = run.get<float>("mesh_depth"), out = run.get<float>("out_depth");
    auto models = run.get<shader::ModelGpu>("models");
    size_t nearer = 0;
    for (size_t i = 0; i < mesh.size(); ++i) {
        ASSERT_LE(out[i], mesh[i]);
        if (out[i] < mesh[i]) {
            ++nearer;
            EXPECT_GE(out[i], models[0].depth_range.x * 0.999f);
            EXPECT_LE(out[i], models[0].depth_range.y * 1.001f);
        }
    }
    EXPECT_GT(nearer, mesh.size() / 50);  // the hair covers part of the frame
    // With the threshold at full opacity almost nothing is written.
    FrameRun strict(scene_path("small.json"), {"resolution=128,128", R"(composition={"hair_depth_alpha":1})"});
    auto out2 = strict.get<float>("out_depth");
    size_t nearer2 = 0;
    for (size_t i = 0; i < mesh.size(); ++i) nearer2 += out2[i] < mesh[i];
    EXPECT_LT(nearer2, nearer / 2);
}

TEST(ComposeTransparents, SoftParticlesFadeAgainstHairDrawnBeforeThem) {
    // One big particle at the hair's depth: drawn after the hair (the 0.5 m bias), it fades
    // where the hair wrote its depth; with a hard depth test it is cut off there instead.
    const std::string p = R"(transparents=[{"name":"puff","type":"particles","center":[0,1.5,0],"extent":[0,0,0],)"
                          R"("count":1,"radius":0.15,"opacity":1,"color":[1,0,0],"softness":)";
    const std::string c = R"(composition={"hair_depth_alpha":0.2})";
    FrameRun soft(scene_path("small.json"), {"resolution=96,96", c, p + "0.1}]"});
    FrameRun hard(scene_path("small.json"), {"resolution=96,96", c, p + "0}]"});
    FrameRun none(scene_path("small.json"), {"resolution=96,96", c});
    auto depth = none.get<float>("out_depth"), mesh = none.get<float>("mesh_depth");
    Image s = soft.renderer->read_image(), h = hard.renderer->read_image(), n = none.renderer->read_image();
    // Red added by the particle, per pixel, in the pixels whose depth is within 5 cm behind it.
    double soft_red = 0, hard_red = 0;
    size_t counted = 0;
    auto items = soft.get<glm::uvec4>("compose_items");
    auto quads = soft.get<shader::TransparentGpu>("transparents");
    ASSERT_EQ(items[2].x, shader::COMPOSE_TRANSPARENT);  // after the hair
    const float particle_z = 1.0f;                       // eye at z = 1 looking down -z
    for (size_t i = 0; i < n.pixel_count(); ++i) {
        // Hair pixels (the hair's depth is in front of the mesh's), within 5 cm behind the particle.
        if (!(depth[i] < mesh[i] && depth[i] > particle_z + 0.002f && depth[i] < particle_z + 0.05f)) continue;
        ++counted;
        soft_red += s.data[i * 3] - n.data[i * 3];
        hard_red += h.data[i * 3] - n.data[i * 3];
    }
    std::printf("%zu hair pixels within 5 cm behind the particle: red added soft %.3f, hard %.3f\n", counted, soft_red,
                hard_red);
    ASSERT_GT(counted, 10u);
    EXPECT_GT(hard_red, 0.0);
    EXPECT_LT(soft_red, 0.7 * hard_red);  // within 5 cm of a 10 cm fade: at most half strength
    EXPECT_EQ(quads[0].axis_u.w, 0.1f);
}
