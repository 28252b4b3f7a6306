// Vulkan contexts: every Context of a process shares one VkInstance (the NVIDIA driver
// refused new instances after ~44 create/destroy cycles in one test process), and many
// contexts made and destroyed in a row each still run work.
#include <gtest/gtest.h>

#include <vector>

#include "pipeline/gpu/buffer.h"
#include "pipeline/gpu/context.h"

using namespace strandlab;

TEST(Context, ContextsShareOneInstancePerValidationSetting) {
    gpu::Context a({"", true});
    VkInstance first = a.instance;
    {
        gpu::Context b({"", true});
        EXPECT_EQ(b.instance, first);
        EXPECT_NE(b.device, a.device);
    }
    gpu::Context c({"", true});  // after a Context is gone, the instance is still the same
    EXPECT_EQ(c.instance, first);
}

TEST(Context, SixtyContextsInARowEachRunWork) {
    for (int i = 0; i < 60; ++i) {
        gpu::Context ctx({"", true});
        gpu::Buffer b = gpu::create_buffer(ctx, 64 * sizeof(uint32_t), "values");
        gpu::fill(ctx, b, 0x1000u + uint32_t(i));
        std::vector<uint32_t> got = gpu::download<uint32_t>(ctx, b);
        gpu::destroy_buffer(ctx, b);
        ASSERT_EQ(got.size(), 64u);
        ASSERT_EQ(got[63], 0x1000u + uint32_t(i)) << "context " << i;
        ASSERT_EQ(ctx.validation_messages.load(), 0) << "context " << i;
    }
}
