// Resources (issue 12 item 1): each buffer has one owner, recorded; only a shared resource
// (the density volume) may be provided by several owners, the last one's kept.
#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/stages/pass.h"

using namespace strandlab;

TEST(Resources, OneOwnerPerBufferUnlessShared) {
    gpu::Context ctx({"", true});
    Resources res(ctx);
    EXPECT_EQ(res.owner("atlas"), "");
    res.create("atlas", 64);
    EXPECT_EQ(res.owner("atlas"), "pipeline");  // the owner before any set_owner
    res.set_owner("effect:culling");
    res.create("cull_state", 64);
    res.create("cull_state", 128);  // its owner may create it again
    EXPECT_EQ(res.get("cull_state").size, 128u);
    res.set_owner("method");
    try {
        res.create("cull_state", 64);
        FAIL() << "a second owner must not replace the buffer";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'method' creates buffer 'cull_state', which 'effect:culling' created"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(res.get("cull_state").size, 128u);  // untouched
    // Shared: several owners provide it, the last one's stays.
    res.set_owner("effect:skin-shadows");
    res.create_shared("density", 64);
    res.set_owner("method");
    res.create_shared("density", 256);
    EXPECT_EQ(res.owner("density"), "method");
    EXPECT_EQ(res.get("density").size, 256u);
    res.set_owner("effect:lod");
    EXPECT_THROW(res.create("density", 64), Error);  // shared only through create_shared
}

TEST(Resources, EachBufferKeepsTheSizeRuleItWasCreatedWith) {
    gpu::Context ctx({"", true});
    Resources res(ctx);
    FrameSetup setup;
    setup.drawn_vertex_capacity = 1000;
    res.create("shaded", drawn_vertices(setup, 12));
    EXPECT_EQ(res.get("shaded").size, 12000u);
    EXPECT_EQ(res.size_rule("shaded").unit, SizeUnit::DrawnVertex);
    EXPECT_EQ(res.size_rule("shaded").count, 1000u);
    res.create("positions", BufferSize{SizeUnit::GroomVertex, 0, 16});  // an empty scene still gets one entry
    EXPECT_EQ(res.get("positions").size, 16u);
    res.create("frame", 300);
    EXPECT_EQ(res.size_rule("frame").unit, SizeUnit::Bytes);
    EXPECT_EQ(res.size_rule("frame").count, 300u);
    // Created again under another rule: the new rule, not the old one.
    res.create("shaded", 64);
    EXPECT_EQ(res.size_rule("shaded").unit, SizeUnit::Bytes);
    res.create_shared("density", 256);
    EXPECT_EQ(res.size_rule("density").count, 256u);
    EXPECT_STREQ(size_unit_name(SizeUnit::AtlasPixel), "atlas pixel");
}
