// baked-sh under motion (issue 10): the frame arithmetic (shaders/methods/strand_frame.h), the
// GPU frame pass against its CPU twin, and the shadows of a rest bake on a head turned by 90
// degrees against a bake made in that pose, read back from `light_visibility`. small.json-based
// at 512 strands and 64x64 so it runs in seconds on lavapipe (validation on).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <glm/gtc/packing.hpp>
#include <glm/gtc/quaternion.hpp>

#include "methods/bake/baked_sh_bake.h"
#include "methods/offline_services.h"
#include "methods/reference/commands.h"
#include "methods/baked_sh.h"
#include "methods/baked_sh_frame.h"
#include "methods/reference/transmittance_error.h"
#include "pipeline/core/animation.h"
#include "pipeline/core/error.h"
#include "pipeline/core/skin_binding.h"
#include "pipeline/renderer.h"
#include "visibility_agreement.h"

namespace strandlab {
namespace {

using shader::quat_rotate;

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

std::filesystem::path temp_file(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / "strandlab_test_baked_sh_motion";
    std::filesystem::create_directories(dir);
    return dir / name;
}

// The angle between the rotations of two unit quaternions (q and -q are one rotation).
float quat_angle(const glm::vec4& a, const glm::vec4& b) {
    return 2.f * std::acos(std::min(1.f, std::abs(glm::dot(a, b))));
}

glm::vec4 to_vec4(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

// ---- the frame arithmetic (CPU; the shader compiles the same header) ----

TEST(BakedShFrameMath, QuaternionOfAFrameRotatesItsAxes) {
    for (glm::vec3 axis : {glm::vec3(1, 0, 0), glm::vec3(0.3f, -0.8f, 0.5f), glm::vec3(0, 0, -1)})
        for (float deg : {0.f, 37.f, 120.f, 179.f, 180.f}) {
            const glm::mat3 m = glm::mat3_cast(glm::angleAxis(glm::radians(deg), glm::normalize(axis)));
            const glm::vec4 q = shader::quat_from_frame(m);
            for (int c = 0; c < 3; ++c) {
                glm::vec3 e(0.f);
                e[c] = 1.f;
                EXPECT_LT(glm::length(quat_rotate(q, e) - m[c]), 1e-5f) << deg << " column " << c;
                EXPECT_LT(glm::length(shader::quat_rotate_inverse(q, m[c]) - e), 1e-5f) << deg;
            }
        }
}

TEST(BakedShFrameMath, MinimalRotationTakesOneTangentOntoTheOther) {
    const glm::vec3 a = glm::normalize(glm::vec3(0.2f, 1.f, -0.4f));
    for (glm::vec3 b : {glm::vec3(1, 0, 0), glm::normalize(glm::vec3(0.2f, 1.f, -0.39f)), -a, a}) {
        b = glm::normalize(b);
        const glm::vec4 q = shader::quat_between(a, b);
        EXPECT_NEAR(glm::length(q), 1.f, 1e-5f);
        EXPECT_LT(glm::length(quat_rotate(q, a) - b), 1e-5f);
        // Minimal: the axis a x b is left where it is.
        const glm::vec3 k = glm::cross(a, b);
        if (glm::length(k) > 1e-3f) EXPECT_LT(glm::length(quat_rotate(q, k) - k), 1e-5f);
    }
}

// One bent strand of 6 vertices starting at `o`, as a table with root frame `root`.
StrandFrameTable one_strand(const std::vector<glm::vec3>& p, const glm::vec4& root, uint32_t flags) {
    StrandFrameTable t;
    t.flags = flags;
    shader::StrandFrameGpu s;
    s.range = glm::uvec4(0, uint32_t(p.size()), 0, 0);
    s.reference = glm::vec4(shader::quat_rotate_inverse(root, glm::normalize(p[1] - p[0])), 0.f);
    t.strands.push_back(s);
    t.root_rest.push_back(root);
    return t;
}

std::vector<glm::vec3> bent_strand() {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 6; ++i) p.push_back({0.01f * std::sin(0.4f * i), -0.02f * i, 0.005f * i * i});
    return p;
}

TEST(BakedShFrameMath, TransportFollowsARigidMotionOfTheStrandAndItsRoot) {
    const std::vector<glm::vec3> p = bent_strand();
    const glm::vec4 root = to_vec4(glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3))));
    const StrandFrameTable t = one_strand(p, root, shader::FRAME_ALL);
    const std::vector<glm::vec4> rest = strand_vertex_frames(t, t.root_rest, p);
    // At rest the chain starts on the rest first segment: segment 0 keeps the root frame.
    EXPECT_LT(quat_angle(rest[0], root), 1e-3f);
    EXPECT_GT(quat_angle(rest[4], root), 0.1f);  // the strand bends: its frames turn
    const glm::quat Q = glm::angleAxis(glm::radians(90.f), glm::vec3(0, 1, 0));
    std::vector<glm::vec3> moved;
    for (auto& x : p) moved.push_back(Q * x + glm::vec3(0.3f, -0.1f, 2.f));
    const glm::vec4 q = to_vec4(Q);
    const std::vector<glm::vec4> now = strand_vertex_frames(t, {shader::quat_mul(q, root)}, moved);
    for (size_t i = 0; i < p.size(); ++i) EXPECT_LT(quat_angle(now[i], shader::quat_mul(q, rest[i])), 1e-3f) << i;
}

TEST(BakedShFrameMath, TransportFollowsAStrandSwingingAboutAStillRoot) {
    // Wind: the root frame stays (no skinning), the strand swings about an axis across its
    // first segment; the frames must swing with it (they would stay put without the
    // reference tangent the chain starts from).
    const std::vector<glm::vec3> p = bent_strand();
    const StrandFrameTable t = one_strand(p, shader::quat_identity(), shader::FRAME_TRANSPORT);
    const std::vector<glm::vec4> rest = strand_vertex_frames(t, t.root_rest, p);
    const glm::vec3 axis = glm::normalize(glm::cross(p[1] - p[0], glm::vec3(1, 0, 0)));
    const glm::quat Q = glm::angleAxis(glm::radians(40.f), axis);
    std::vector<glm::vec3> swung;
    for (auto& x : p) swung.push_back(p[0] + Q * (x - p[0]));
    const std::vector<glm::vec4> now = strand_vertex_frames(t, t.root_rest, swung);
    for (size_t i = 0; i < p.size(); ++i)
        EXPECT_LT(quat_angle(now[i], shader::quat_mul(to_vec4(Q), rest[i])), 1e-3f) << i;
    // Without transport every vertex keeps the root frame, whatever the strand does.
    const StrandFrameTable still = one_strand(p, shader::quat_identity(), 0);
    for (auto& f : strand_vertex_frames(still, still.root_rest, swung)) EXPECT_EQ(f, shader::quat_identity());
}

TEST(BakedShFrameMath, FlagsFollowTheScenesEffects) {
    const Scene plain = load_scene(kSmall);
    EXPECT_EQ(baked_sh_frame_flags(plain, BakedShFrame::Strand), 0u);  // static: the identity, = world
    EXPECT_EQ(baked_sh_frame_flags(plain, BakedShFrame::World), 0u);
    const Scene skinned = load_scene(kSmall, {"effects=[\"skinning\"]"});
    EXPECT_EQ(baked_sh_frame_flags(skinned, BakedShFrame::Strand), shader::FRAME_ROOT_SKIN);
    EXPECT_EQ(baked_sh_frame_flags(skinned, BakedShFrame::World), 0u);
    const Scene both = load_scene(kSmall, {"effects=[\"skinning\",\"simulation\"]"});
    EXPECT_EQ(baked_sh_frame_flags(both, BakedShFrame::Strand), shader::FRAME_ALL);
    const Scene wind = load_scene(std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/wind.json");
    EXPECT_EQ(baked_sh_frame_flags(wind, BakedShFrame::Strand), shader::FRAME_TRANSPORT);
    EXPECT_EQ(baked_sh_frame_flags(both, BakedShFrame::Root), shader::FRAME_ROOT_SKIN);  // no transport
    EXPECT_EQ(baked_sh_frame_flags(wind, BakedShFrame::Root), 0u);  // no skinning: the world frame
    EXPECT_EQ(parse_baked_sh_frame("root"), BakedShFrame::Root);
    EXPECT_THROW(parse_baked_sh_frame("local"), Error);
}

// ---- renders ----

// small.json with skinning and a head joint that turns by `deg` about y between frames 0
// and 1, rigidly (blend [0, 0]: every head vertex has weight 1), about the head's centre.
std::vector<std::string> turning_head(float deg, bool simulation = false) {
    return {"resolution=64,64",
            "grooms[0].procedural.strands=512",
            simulation ? "effects=[\"skinning\",\"simulation\"]" : "effects=[\"skinning\"]",
            fmt::format("meshes[0].animation={{\"pivot\":[0,1.5,0],\"blend\":[0,0],"
                        "\"rotate_deg\":{{\"keys\":[[0,[0,0,0]],[1,[0,{},0]]]}}}}",
                        deg)};
}

struct Frame {
    std::vector<uint32_t> visibility;
    std::vector<glm::vec4> positions;
    std::vector<uint32_t> frames;  // baked_sh_frames (2 uint per vertex), when present
};

Frame render_frames(const Scene& scene, const SceneAssets& assets, VisibilityMethod& m,
                    const std::vector<float>& times) {
    gpu::Context ctx({"", true});
    RenderOptions opt;
    Renderer r(ctx, scene, assets, m, opt);
    for (float t : times) r.run_frame(t);
    Frame f;
    f.visibility = gpu::download<uint32_t>(ctx, r.resources().get("light_visibility"));
    f.positions = gpu::download<glm::vec4>(ctx, r.resources().get("positions"));
    if (r.resources().has("baked_sh_frames")) f.frames = gpu::download<uint32_t>(ctx, r.resources().get("baked_sh_frames"));
    EXPECT_EQ(ctx.validation_messages, 0);
    return f;
}

std::vector<uint32_t> render_with_file(const Scene& scene, const SceneAssets& assets, const BakedSh& b,
                                       const std::string& name, float time) {
    const auto file = temp_file(name);
    write_baked_sh(file, b);
    BakedShMethod m;
    m.configure({{"file", file.string()}, {"frame", b.frame ? "strand" : "world"}});
    return render_frames(scene, assets, m, {time}).visibility;
}

using test::Agreement;
using test::compare_visibility;

// The head (and with it, through the skinning's CPU twin, the hair) in the pose of `time`.
SceneAssets posed_assets(const Scene& scene, const SceneAssets& rest, float time) {
    SceneAssets posed = rest;
    for (size_t m = 0; m < rest.meshes.size(); ++m)
        posed.meshes[m].positions = animate_mesh(scene.meshes[m], rest.meshes[m], time, &posed.meshes[m].normals);
    for (size_t g = 0; g < rest.grooms.size(); ++g) {
        const Mesh& head = rest.meshes[0];
        posed.grooms[g].positions =
            skin_positions(bind_groom(rest.grooms[g], head).lods[0], rest.grooms[g], head, posed.meshes[0].positions);
    }
    return posed;
}

TEST(BakedShMotion, RestBakeOnAHeadTurnedBy90DegreesMatchesABakeInThatPose) {
    const Scene scene = load_scene(kSmall, turning_head(90.f));
    const SceneAssets rest = load_assets(scene);
    const SceneAssets posed = posed_assets(scene, rest, 1.f);
    // The pose really is the head turned by 90 degrees about the pivot.
    const glm::quat Q = glm::angleAxis(glm::radians(90.f), glm::vec3(0, 1, 0));
    const glm::vec3 pivot(0, 1.5f, 0);
    for (size_t v = 0; v < rest.grooms[0].vertex_count(); v += 97)
        ASSERT_LT(glm::length(posed.grooms[0].positions[v] - (pivot + Q * (rest.grooms[0].positions[v] - pivot))), 1e-5f);

    BakedShSettings s;
    s.rays = 32;
    const BakedSh rest_bake = bake_baked_sh(scene, rest, s, nullptr, 0, false);
    ASSERT_EQ(rest_bake.frame, shader::FRAME_ROOT_SKIN);
    const BakedSh pose_bake = bake_baked_sh_posed(scene, rest, posed, s);
    ASSERT_EQ(pose_bake.frame, 0u);  // world space: its lookup needs no frame
    BakedShSettings sw = s;
    sw.frame = BakedShFrame::World;
    const BakedSh world_bake = bake_baked_sh(scene, rest, sw, nullptr, 0, false);
    ASSERT_EQ(world_bake.frame, 0u);
    // The pose changes what the hair sees from a fixed world direction: the turned bake differs.
    ASSERT_NE(rest_bake.coeffs, world_bake.coeffs);

    const auto truth = render_with_file(scene, rest, pose_bake, "pose.bsh", 1.f);
    const auto turned = render_with_file(scene, rest, rest_bake, "rest-strand.bsh", 1.f);
    const auto world = render_with_file(scene, rest, world_bake, "rest-world.bsh", 1.f);
    const Agreement strand = compare_visibility(turned, truth, scene, 1.f), fixed = compare_visibility(world, truth, scene, 1.f);
    // The pose bake traces the rest bake's rays turned with the head, so the two see the same
    // crossings except on a ray or two that graze a fibre or the scalp, which float rounding of
    // the posed positions (skinned, ~1e-7 m) sends the other way; a ray that flips between a
    // mesh hit (+8 crossings) and a miss (-6) moves its vertex by tens of steps, hence the max.
    // Elsewhere they differ by the half-float rounding of coefficients kept in two frames.
    std::printf("[ measured ] 90 deg head turn, %llu (vertex, light) pairs: strand frame max %d/255, %.4f%% within "
                "1/255, MAE %.6f; world frame max %d/255, %.2f%% within 1/255, MAE %.4f\n",
                (unsigned long long)strand.pairs, strand.max_steps, 100.0 * strand.within_one, strand.mae,
                fixed.max_steps, 100.0 * fixed.within_one, fixed.mae);
    RecordProperty("strand_max_steps", strand.max_steps);
    RecordProperty("world_max_steps", fixed.max_steps);
    EXPECT_GE(strand.within_one, 0.995);
    EXPECT_LE(strand.mae, 0.5 / 255.0);
    // The world-space bake keeps the rest pose's shadows: clearly worse.
    EXPECT_LT(fixed.within_one, 0.7);
    EXPECT_GT(fixed.mae, 10.0 * std::max(strand.mae, 1e-4));
}

TEST(BakedShMotion, GpuFramesMatchTheCpuTwinUnderSkinningAndSimulation) {
    const Scene scene = load_scene(kSmall, turning_head(60.f, true));
    const SceneAssets assets = load_assets(scene);
    install_offline_side();
    BakedShMethod m;
    m.configure({{"rays", 4}});
    // Frames 0, 0.5, 1: the simulation integrates, so the strands bend away from a rigid turn.
    const Frame f = render_frames(scene, assets, m, {0.f, 0.5f, 1.f});
    ASSERT_EQ(m.baked().frame, shader::FRAME_ALL);
    const StrandFrameTable table = strand_frame_table(scene, assets, shader::FRAME_ALL);
    std::vector<glm::vec3> pos;
    for (auto& p : f.positions) pos.push_back(glm::vec3(p));
    const auto roots = strand_current_roots(table, assets, {animate_mesh(scene.meshes[0], assets.meshes[0], 1.f)});
    const std::vector<glm::vec4> cpu = strand_vertex_frames(table, roots, pos);
    ASSERT_EQ(f.frames.size(), 2 * cpu.size());
    float worst = 0.f, turned = 0.f;
    const std::vector<glm::vec4> rest = strand_rest_frames(table, assets);
    for (size_t v = 0; v < cpu.size(); ++v) {
        const glm::vec2 xy = glm::unpackSnorm2x16(f.frames[2 * v]), zw = glm::unpackSnorm2x16(f.frames[2 * v + 1]);
        const glm::vec4 gpu = glm::normalize(glm::vec4(xy, zw));
        worst = std::max(worst, quat_angle(gpu, cpu[v]));
        turned = std::max(turned, quat_angle(gpu, rest[v]));
    }
    std::printf("[ measured ] frames after a 60 deg turn with simulation: GPU vs CPU at most %.2e rad apart, turned "
                "up to %.1f deg from rest\n", worst, glm::degrees(turned));
    EXPECT_LT(worst, 2e-3f);          // radians: float rounding along the chain and snorm16 storage
    EXPECT_GT(turned, glm::radians(45.f));  // and the frames did turn with the head
}

TEST(BakedShMotion, RootFrameFileNeedsASkinnedScene) {
    const Scene scene = load_scene(kSmall, turning_head(90.f));
    const SceneAssets assets = load_assets(scene);
    BakedShSettings s;
    s.rays = 2;
    const auto file = temp_file("skinned.bsh");
    write_baked_sh(file, bake_baked_sh(scene, assets, s, nullptr, 0, false));
    const Scene still = load_scene(kSmall, {"resolution=64,64", "grooms[0].procedural.strands=512"});
    const SceneAssets still_assets = load_assets(still);
    BakedShMethod m;
    m.configure({{"file", file.string()}});
    try {
        render_frames(still, still_assets, m, {0.f});
        ADD_FAILURE() << "a root-frame bake rendered without skinning";
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(file.string(), 0), 0u) << msg;
        EXPECT_NE(msg.find("skinning"), std::string::npos) << msg;
    }
}

}  // namespace
}  // namespace strandlab
