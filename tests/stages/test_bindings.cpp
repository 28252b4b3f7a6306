// Bindings by name (issue 12 item 1): each program's bindings are named and marked read or
// write by its SPIR-V, a pass's inputs and outputs are its programs' bindings, and a
// dispatch binds resources by those names.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/gpu/program.h"
#include "shared/push_constants.h"
#include "stages/frame_fixture.h"
#include "stages/spirv_fixture.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::reflect;
using strandlab::test::scene_path;
using strandlab::test::spirv_words;

namespace {

// A hand-assembled module: one storage-buffer block per entry {struct name, member
// decoration (0: none, 24 NonWritable, 25 NonReadable)}, each a runtime array of uint at
// binding i. Only what the reflection reads is emitted.
std::vector<uint32_t> module_of(const std::vector<std::pair<std::string, uint32_t>>& blocks) {
    std::vector<uint32_t> w{0x07230203u, 0x00010500u, 0, 100, 0};
    auto op = [&](uint32_t code, std::vector<uint32_t> operands) {
        w.push_back(uint32_t(operands.size() + 1) << 16 | code);
        w.insert(w.end(), operands.begin(), operands.end());
    };
    auto name = [&](uint32_t id, const std::string& s) {
        std::vector<uint32_t> o{id};
        std::vector<uint32_t> str((s.size() + 4) / 4, 0u);
        for (size_t i = 0; i < s.size(); ++i) str[i / 4] |= uint32_t(uint8_t(s[i])) << (8 * (i % 4));
        o.insert(o.end(), str.begin(), str.end());
        op(5, o);
    };
    const uint32_t uint_t = 1, array_t = 2;
    for (uint32_t i = 0; i < blocks.size(); ++i) {
        const uint32_t s = 10 + 3 * i, var = s + 2;
        if (!blocks[i].first.empty()) name(s, blocks[i].first);
        op(71, {s, 2});          // Block
        op(71, {var, 33, i});    // Binding i
        op(71, {var, 34, 0});    // DescriptorSet 0
        op(72, {s, 0, 35, 0});   // member 0 Offset 0
        if (blocks[i].second) op(72, {s, 0, blocks[i].second});
    }
    op(21, {uint_t, 32, 0});   // OpTypeInt
    op(29, {array_t, uint_t});  // OpTypeRuntimeArray
    for (uint32_t i = 0; i < blocks.size(); ++i) {
        const uint32_t s = 10 + 3 * i, ptr = s + 1, var = s + 2;
        op(30, {s, array_t});      // OpTypeStruct
        op(32, {ptr, 12, s});      // OpTypePointer StorageBuffer
        op(59, {ptr, var, 12});    // OpVariable
    }
    return w;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

const Pass* find_pass(const PassGraph& g, const std::string& name) {
    for (auto& p : g.passes())
        if (p->name() == name) return p.get();
    return nullptr;
}

}  // namespace

TEST(Bindings, BlockNamesInSnakeCase) {
    EXPECT_EQ(gpu::snake_case("LightVisibility"), "light_visibility");
    EXPECT_EQ(gpu::snake_case("Frame"), "frame");
    EXPECT_EQ(gpu::snake_case("HeadSdf"), "head_sdf");
    EXPECT_EQ(gpu::snake_case("VertexListArgs"), "vertex_list_args");
    EXPECT_EQ(gpu::snake_case("density_atlas"), "density_atlas");  // a sampler's variable name stays
}

TEST(Bindings, ReflectedNamesAndAccessOfTheShadeProgram) {
    const gpu::SpirvInfo s = reflect("shade");
    const std::vector<std::string> names{"frame",  "models",          "positions", "vertex_flags",    "light_visibility",
                                         "shaded", "dual_scattering", "vertex_list", "vertex_list_args"};
    ASSERT_EQ(s.names, names);
    for (size_t i = 0; i < names.size(); ++i)
        EXPECT_EQ(s.access[i], names[i] == "shaded" ? gpu::Access::Write : gpu::Access::Read) << names[i];
    // Read and written (atomics): the atlas in raster; a sampler is read.
    const gpu::SpirvInfo r = reflect("raster");
    auto at = [](const gpu::SpirvInfo& i, const std::string& n) {
        return i.access[size_t(std::find(i.names.begin(), i.names.end(), n) - i.names.begin())];
    };
    EXPECT_EQ(at(r, "atlas"), gpu::Access::ReadWrite);
    EXPECT_EQ(at(reflect("volume_raymarch_atlas"), "density_atlas"), gpu::Access::Read);
    // A storage image is named by its variable and written where it is writeonly.
    const gpu::SpirvInfo a = reflect("density_atlas");
    ASSERT_EQ(a.names, (std::vector<std::string>{"density_grids", "density", "density_atlas"}));
    EXPECT_EQ(a.types[2], VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
    EXPECT_EQ(a.access[2], gpu::Access::Write);
    const gpu::SpirvInfo v = reflect("volume_raymarch_atlas");
    const size_t sampler = size_t(std::find(v.names.begin(), v.names.end(), "density_atlas") - v.names.begin());
    ASSERT_LT(sampler, v.types.size());
    EXPECT_EQ(v.types[sampler], VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
}

TEST(Bindings, AUniformBlockIsAReadOnlyUniformBuffer) {
    // simulate's parameters are a uniform block (the constant cache), its state storage buffers.
    for (const char* name : {"simulate", "simulate_sdf_image"}) {
        const gpu::SpirvInfo s = reflect(name);
        ASSERT_FALSE(s.names.empty()) << name;
        EXPECT_EQ(s.names[0], "sim_params") << name;
        EXPECT_EQ(s.types[0], VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER) << name;
        EXPECT_EQ(s.access[0], gpu::Access::Read) << name;
        const size_t pos = size_t(std::find(s.names.begin(), s.names.end(), "sim_pos") - s.names.begin());
        ASSERT_LT(pos, s.names.size()) << name;
        EXPECT_EQ(s.types[pos], VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) << name;
        EXPECT_EQ(s.access[pos], gpu::Access::ReadWrite) << name;
    }
}

TEST(Bindings, EveryProgramNamesEachBindingOnce) {
    int programs = 0;
    for (auto& e : std::filesystem::directory_iterator(gpu::shader_dir())) {
        if (e.path().extension() != ".spv") continue;
        ++programs;
        gpu::SpirvInfo info;
        EXPECT_NO_THROW(info = gpu::reflect_spirv(spirv_words(e.path().string()), e.path().string())) << e.path();
        for (auto& n : info.names) EXPECT_FALSE(n.empty()) << e.path();
    }
    EXPECT_GT(programs, 30);
}

TEST(Bindings, HandBuiltModulesRefuseAmbiguousOrNamelessBindings) {
    const gpu::SpirvInfo ok = gpu::reflect_spirv(module_of({{"SortHist", 24}, {"OutColor", 25}, {"Atlas", 0}}), "ok");
    EXPECT_EQ(ok.names, (std::vector<std::string>{"sort_hist", "out_color", "atlas"}));
    EXPECT_EQ(ok.access, (std::vector<gpu::Access>{gpu::Access::Read, gpu::Access::Write, gpu::Access::ReadWrite}));
    auto error_of = [](const std::vector<uint32_t>& w) {
        try {
            gpu::reflect_spirv(w, "m.spv");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(error_of(module_of({{"Atlas", 0}, {"Atlas", 24}})).find("both named 'atlas'"), std::string::npos);
    EXPECT_NE(error_of(module_of({{"", 0}})).find("binding 0 has no name"), std::string::npos);
}

TEST(Bindings, UnusedBindingsMustExist) {
    gpu::Context ctx({"", true});
    EXPECT_THROW(gpu::create_program(ctx, "shade", {0u}, {"no_such_binding"}), Error);
    gpu::Program p = gpu::create_program(ctx, "shade", {0u}, {"light_visibility"});
    EXPECT_EQ(p.unused, std::vector<std::string>{"light_visibility"});
    gpu::destroy_program(ctx, p);
}

TEST(Bindings, PassesDeclareTheirProgramsBindingsLessTheUnused) {
    // Unshadowed: shade never reads light_visibility, mesh_shade never reads skin_shadow.
    FrameRun un(scene_path("small.json"), {"resolution=64,48"});
    const PassGraph& g = un.renderer->graph();
    EXPECT_TRUE(g.dropped().empty());  // every pass of the frame feeds the image
    const Pass* shade = find_pass(g, "shade");
    ASSERT_NE(shade, nullptr);
    EXPECT_FALSE(contains(shade->inputs(), "light_visibility"));
    EXPECT_TRUE(contains(shade->inputs(), "vertex_list"));
    EXPECT_TRUE(contains(shade->inputs(), "dual_scattering"));
    EXPECT_EQ(shade->outputs(), std::vector<std::string>{"shaded"});
    const Pass* mesh_shade = find_pass(g, "mesh_shade");
    ASSERT_NE(mesh_shade, nullptr);
    EXPECT_FALSE(contains(mesh_shade->inputs(), "skin_shadow"));
    EXPECT_TRUE(contains(mesh_shade->outputs(), "mesh_color"));
    // Fills outside programs are declared too.
    const Pass* clear = find_pass(g, "clear");
    ASSERT_NE(clear, nullptr);
    EXPECT_TRUE(contains(clear->outputs(), "atlas"));
    // Every resource a pass declares exists: the GLSL block names are the resources' names.
    for (auto& p : g.passes()) {
        for (auto& n : p->inputs()) EXPECT_TRUE(un.renderer->resources().has(n)) << p->name() << " reads " << n;
        for (auto& n : p->outputs()) EXPECT_TRUE(un.renderer->resources().has(n)) << p->name() << " writes " << n;
    }

    FrameRun vr(scene_path("small.json"), {"resolution=64,48"}, {}, "volume-raymarch");
    const Pass* shade2 = find_pass(vr.renderer->graph(), "shade");
    ASSERT_NE(shade2, nullptr);
    EXPECT_TRUE(contains(shade2->inputs(), "light_visibility"));
    const Pass* march = find_pass(vr.renderer->graph(), "volume_raymarch");
    ASSERT_NE(march, nullptr);
    EXPECT_TRUE(contains(march->outputs(), "light_visibility"));
    // The buffer or, where the device filters 3D images, its atlas image.
    EXPECT_TRUE(contains(march->inputs(), "density") || contains(march->inputs(), "density_atlas"));
    for (auto& p : vr.renderer->graph().passes())
        for (auto& n : p->inputs()) EXPECT_TRUE(vr.renderer->resources().has(n)) << p->name() << " reads " << n;
}

TEST(Bindings, ByNameDispatchNamesAMissingResource) {
    gpu::Context ctx({"", true});
    Resources res(ctx);
    FrameSetup setup;
    gpu::Program p = gpu::create_program(ctx, "atlas_alloc");
    VkCommandBuffer cmd = gpu::begin_commands(ctx);
    PassContext pc{ctx, cmd, res, setup};
    std::string what;
    try {
        bind_named(pc, p, NoPush{});
    } catch (const Error& e) {
        what = e.what();
    }
    EXPECT_NE(what.find("program 'atlas_alloc' binds 'frame', which no pass"), std::string::npos) << what;
    res.create("frame", 256);
    res.create("models", 256);
    res.create("model_screen", 256);
    res.create("cull_state", 256);
    res.create("model_atlas", 256);
    EXPECT_NO_THROW(bind_named(pc, p, NoPush{}));
    gpu::Buffer& other = res.create("other", 256);
    EXPECT_NO_THROW(bind_named(pc, p, NoPush{}, {{"model_screen", &other}}));
    EXPECT_THROW(bind_named(pc, p, NoPush{}, {{"no_such_binding", &other}}), Error);
    // A binding the specialization leaves unused gets the 16-byte stand-in, not a resource.
    gpu::Program shade = gpu::create_program(ctx, "shade", {0u}, {"light_visibility"});
    for (auto* n : {"positions", "vertex_flags", "shaded", "dual_scattering", "vertex_list", "vertex_list_args"})
        res.create(n, 256);
    EXPECT_FALSE(res.has("light_visibility"));
    EXPECT_NO_THROW(bind_named(pc, shade, shader::ModelPush{0}));
    ASSERT_TRUE(res.has("unused_binding"));
    EXPECT_EQ(res.get("unused_binding").size, 16u);
    gpu::end_submit_wait(ctx, cmd);
    gpu::destroy_program(ctx, shade);
    gpu::destroy_program(ctx, p);
    EXPECT_EQ(ctx.validation_messages.load(), 0);
}
