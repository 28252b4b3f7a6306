// clear: empties the visibility atlas (payload layers to EMPTY, coverage to 0) and the
// mesh visibility buffer before a frame.
#include "pipeline/gpu/buffer.h"
#include "pipeline/stages/stages.h"
#include "shared/gpu_types.h"

namespace strandlab {
namespace {
class ClearPass : public Pass {
public:
    ClearPass() { touches({}, {"atlas", "mesh_vis"}); }
    std::string name() const override { return "clear"; }
    void record(PassContext& pc) override {
        auto& atlas = pc.res.get("atlas");
        VkDeviceSize layers = VkDeviceSize(pc.setup.atlas_pixels) * 4 * shader::ATLAS_LAYERS;
        vkCmdFillBuffer(pc.cmd, atlas.buffer, 0, layers, shader::PAYLOAD_EMPTY);
        vkCmdFillBuffer(pc.cmd, atlas.buffer, layers, VkDeviceSize(pc.setup.atlas_pixels) * 4, 0u);
        vkCmdFillBuffer(pc.cmd, pc.res.get("mesh_vis").buffer, 0, VK_WHOLE_SIZE, 0xFFFFFFFFu);
    }
};
}  // namespace
PassPtr make_clear_pass() { return std::make_unique<ClearPass>(); }
}  // namespace strandlab
