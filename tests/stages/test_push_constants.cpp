// Push constants (issue 12 item 2): every shader's block is a struct of
// shaders/shared/push_constants.h, the size reflected from its SPIR-V equals the C++ sizeof,
// and a dispatch pushing any other size is refused before anything is recorded. Also the
// reflected descriptor types (storage buffer or combined image sampler).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/gpu/buffer.h"
#include "pipeline/gpu/context.h"
#include "pipeline/gpu/program.h"
#include "shared/push_constants.h"
#include "stages/spirv_fixture.h"

using namespace strandlab;

using strandlab::test::reflect;

TEST(PushConstants, ReflectedSizeOfEveryBlockIsItsSharedStructsSize) {
    struct Case {
        const char* program;
        size_t bytes;
    };
    using namespace shader;
    const Case cases[] = {
        {"transform", sizeof(ModelPush)},
        {"cull", sizeof(ModelPush)},
        {"sort_scatter", sizeof(ModelPush)},
        {"vertex_list", sizeof(ModelPush)},
        {"shade", sizeof(ModelPush)},
        {"density_splat", sizeof(ModelPush)},
        {"raster", sizeof(RasterPush)},
        {"raster_sol", sizeof(RasterSolPush)},
        {"compose", sizeof(ComposePush)},
        {"motion", sizeof(MotionPush)},
        {"motion_store", sizeof(MotionStorePush)},
        {"skin", sizeof(SkinPush)},
        {"skin_shadows", sizeof(SkinShadowsPush)},
        {"density_resolve", sizeof(DensityResolvePush)},
        {"density_atlas", sizeof(DensityResolvePush)},
        {"volume_raymarch_lights", sizeof(RaymarchPush)},
        {"volume_raymarch_atlas", sizeof(RaymarchPush)},
        {"probes_trace", sizeof(ProbesTracePush)},
        {"probes_lookup", sizeof(ProbesLookupPush)},
        {"baked_sh_frames", sizeof(BakedShFramesPush)},
        {"baked_sh_visibility", sizeof(BakedShVisibilityPush)},
        {"baked_rebake_trace", sizeof(RebakeTracePush)},
        {"baked_rebake_bounds", sizeof(RebakeBoundsPush)},
        {"baked_rebake_count", sizeof(RebakeItemsPush)},
        {"baked_rebake_scatter", sizeof(RebakeItemsPush)},
        {"baked_rebake_scan", sizeof(RebakeScanPush)},
        {"deep_opacity_setup", sizeof(DomPush)},
        {"deep_opacity_depth", sizeof(DomPush)},
        {"deep_opacity_mesh", sizeof(DomPush)},
        {"deep_opacity_accumulate", sizeof(DomPush)},
        {"deep_opacity_prefix", sizeof(DomPush)},
        {"deep_opacity_lookup", sizeof(DomPush)},
        // Programs without push constants.
        {"cull_setup", 0},
        {"atlas_alloc", 0},
        {"mesh_raster", 0},
    };
    for (const Case& c : cases) EXPECT_EQ(reflect(c.program).push_bytes, c.bytes) << c.program;
    // The sizes themselves, so a struct and its shader cannot drift together unnoticed.
    EXPECT_EQ(reflect("deep_opacity_lookup").push_bytes, 112u);
    EXPECT_EQ(reflect("baked_rebake_trace").push_bytes, 48u);
    EXPECT_EQ(reflect("probes_trace").push_bytes, 20u);
}

TEST(PushConstants, AWrongSizeIsRefusedNamingTheProgramAndBothSizes) {
    gpu::Context ctx({"", true});
    gpu::Program transform = gpu::create_program(ctx, "transform");
    gpu::Program alloc = gpu::create_program(ctx, "atlas_alloc");
    EXPECT_EQ(transform.push_bytes, sizeof(shader::ModelPush));
    EXPECT_EQ(alloc.push_bytes, 0u);
    gpu::Buffer b = gpu::create_buffer(ctx, 256, "push_test");
    VkCommandBuffer cmd = gpu::begin_commands(ctx);
    // gx = 0: bind and push only, nothing is dispatched.
    EXPECT_NO_THROW(gpu::dispatch_push(ctx, cmd, transform, {&b, &b, &b, &b, &b}, shader::ModelPush{0}, 0));
    EXPECT_NO_THROW(gpu::dispatch(ctx, cmd, alloc, {&b, &b, &b, &b}, 0));
    std::string what;
    try {
        gpu::dispatch_push(ctx, cmd, transform, {&b, &b, &b, &b, &b}, shader::RasterPush{0, 0}, 0);
    } catch (const Error& e) {
        what = e.what();
    }
    EXPECT_NE(what.find("'transform'"), std::string::npos) << what;
    EXPECT_NE(what.find("declares 4 bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("but 8 were given"), std::string::npos) << what;
    EXPECT_THROW(gpu::dispatch(ctx, cmd, transform, {&b, &b, &b, &b, &b}, 0), Error);  // its block needs a push
    EXPECT_THROW(gpu::dispatch_push(ctx, cmd, alloc, {&b, &b, &b, &b}, shader::ModelPush{0}, 0), Error);  // none declared
    gpu::end_submit_wait(ctx, cmd);
    gpu::destroy_buffer(ctx, b);
    gpu::destroy_program(ctx, transform);
    gpu::destroy_program(ctx, alloc);
    EXPECT_EQ(ctx.validation_messages.load(), 0);
}

// The descriptor types come from the SPIR-V too: the density atlas is a combined image
// sampler in the atlas variant of the ray-march and a storage buffer in the buffer variant,
// and binding either to the other kind of resource is refused naming both.
TEST(Descriptors, ReflectedTypesAndABufferForASamplerIsRefused) {
    const gpu::SpirvInfo a = reflect("volume_raymarch_atlas"), b = reflect("volume_raymarch_lights");
    ASSERT_EQ(a.types.size(), 8u);  // 6 and 7: the vertex list
    ASSERT_EQ(b.types.size(), 8u);
    for (uint32_t i = 0; i < 8; ++i) {
        EXPECT_EQ(a.types[i], i == 4 ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) << i;
        EXPECT_EQ(b.types[i], VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) << i;
    }
    gpu::Context ctx({"", true});
    gpu::Program atlas = gpu::create_program(ctx, "volume_raymarch_atlas");
    gpu::Buffer buf = gpu::create_buffer(ctx, 256, "buf");
    gpu::Buffer img = gpu::create_image3d(ctx, {4, 4, 4}, VK_FORMAT_R32_SFLOAT, 4, "img");
    EXPECT_EQ(img.size, 256u);
    VkCommandBuffer cmd = gpu::begin_commands(ctx);
    const shader::RaymarchPush push{0, 0.f};
    EXPECT_NO_THROW(gpu::dispatch_push(ctx, cmd, atlas, {&buf, &buf, &buf, &buf, &img, &buf, &buf, &buf}, push, 0));
    std::string what;
    try {
        gpu::dispatch_push(ctx, cmd, atlas, {&buf, &buf, &buf, &buf, &buf, &buf, &buf, &buf}, push, 0);
    } catch (const Error& e) {
        what = e.what();
    }
    EXPECT_NE(what.find("binding 4 ('density_atlas') is an image but 'buf' is a buffer"), std::string::npos) << what;
    EXPECT_THROW(gpu::dispatch_push(ctx, cmd, atlas, {&buf, &buf, &buf, &img, &img, &buf, &buf, &buf}, push, 0), Error);
    gpu::end_submit_wait(ctx, cmd);
    EXPECT_THROW(gpu::download<float>(ctx, img), Error);  // an image is not read back as a buffer
    EXPECT_THROW(gpu::create_image3d(ctx, {ctx.props.limits.maxImageDimension3D + 1, 1, 1}, VK_FORMAT_R32_SFLOAT, 4, "big"),
                 Error);
    EXPECT_EQ(gpu::image3d_unsupported(ctx, {4, 4, 4}, VK_FORMAT_R32_SFLOAT), "");
    EXPECT_NE(gpu::image3d_unsupported(ctx, {1, 1, ctx.props.limits.maxImageDimension3D + 1}, VK_FORMAT_R32_SFLOAT)
                  .find("maxImageDimension3D"),
              std::string::npos);
    gpu::destroy_buffer(ctx, img);
    gpu::destroy_buffer(ctx, buf);
    gpu::destroy_program(ctx, atlas);
    EXPECT_EQ(ctx.validation_messages.load(), 0);
}
