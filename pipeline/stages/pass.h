// A pass of the frame: it owns compute programs and records their dispatches. What it reads
// and writes is not written by hand: it is its programs' bindings, named and marked read or
// write by their SPIR-V (pipeline/gpu/program.h), plus what it touches outside programs
// (fills, copies). The graph derives barriers from that; a dispatch binds by the same names.
#pragma once
#include <algorithm>
#include <deque>
#include <initializer_list>
#include <map>
#include <memory>
#include <set>
#include <type_traits>
#include <string>
#include <vector>

#include "pipeline/gpu/buffer.h"
#include "pipeline/core/math.h"
#include "pipeline/gpu/program.h"
#include "pipeline/stages/transient_alias.h"

namespace strandlab {

struct ModelInfo {
    uint32_t first_vertex = 0, vertex_count = 0, segment_count = 0;
};

// What the passes of one frame need to know on the CPU (sizes, counts); the per-frame
// constants themselves live in the `frame` and `models` buffers.
struct FrameSetup {
    glm::uvec2 resolution{0};
    uint32_t atlas_pixels = 0;
    uint32_t triangle_count = 0;
    uint32_t light_count = 0;
    uint32_t visibility_stride = 0;  // uints per vertex in `light_visibility`
    // Slots of the drawn-vertex buffers: the most vertices a frame draws (all of the
    // grooms', or fewer where an effect bounds them: LOD's global cap).
    uint64_t drawn_vertex_capacity = 0;
    std::vector<ModelInfo> models;
    // A culling effect sorts the visible segments into screen buckets for the raster (the
    // talk's order); false (pipeline.raster_order=cull): the raster draws the cull pass's list,
    // and neither the sort pass nor its buffers exist.
    bool sort_segments = true;
};

// What a buffer's size follows, declared where it is created and reported with it (the
// render JSON's `memory_rule`; the memory table of experiments/figures/targets_table.py).
// Drawn-vertex buffers and the atlas are the hair's render data, fixed by the caps (the
// talk's 62 / 90 MB); groom-vertex buffers follow the assets (the talk's "resource-dependent
// memory"); screen-pixel buffers are the frame's images.
enum class SizeUnit { Bytes, DrawnVertex, GroomVertex, ScreenPixel, AtlasPixel };
const char* size_unit_name(SizeUnit u);  // "bytes", "drawn vertex", "groom vertex", ...

struct BufferSize {
    SizeUnit unit = SizeUnit::Bytes;
    uint64_t count = 0;  // units (at least one is allocated)
    uint64_t each = 1;   // bytes per unit
    VkDeviceSize bytes() const { return std::max<uint64_t>(count, 1) * each; }
};
inline BufferSize drawn_vertices(const FrameSetup& s, uint64_t each) {
    return {SizeUnit::DrawnVertex, s.drawn_vertex_capacity, each};
}

// Named GPU buffers (and sampled images) of a renderer, each with the owner that created it
// last ("pipeline", "effect:NAME", "method": the owner tags of the pass graph) and its size rule.
class Resources {
public:
    explicit Resources(gpu::Context& ctx) : ctx_(ctx) {}
    ~Resources();
    // Who creates from now on (the renderer sets it around each effect's and the method's prepare).
    void set_owner(std::string owner) { owner_ = std::move(owner); }
    // The owner that created `name` last ("" if it does not exist).
    std::string owner(const std::string& name) const;
    // Each resource has one owner: creating one that another owner created fails (its owner
    // may create it again, e.g. larger). Only a shared resource, one that several owners can
    // provide (the density volume: create_shared), is replaced by the last owner to create it,
    // whose passes then produce it (PassGraph::compile).
    gpu::Buffer& create(const std::string& name, BufferSize size);
    gpu::Buffer& create(const std::string& name, VkDeviceSize bytes) { return create(name, BufferSize{SizeUnit::Bytes, bytes, 1}); }
    gpu::Buffer& create_shared(const std::string& name, VkDeviceSize bytes);
    // A sampled 3D image under `name` (gpu::create_image3d), replacing its owner's earlier one.
    gpu::Buffer& create_image3d(const std::string& name, VkExtent3D extent, VkFormat format, uint32_t texel_bytes,
                                uint32_t mip_levels = 1);
    gpu::Buffer& get(const std::string& name);
    bool has(const std::string& name) const { return buffers_.count(name) != 0; }
    // The 16-byte buffer `unused_binding`, bound where a specialization never touches a
    // binding (gpu::Program::unused): a push-descriptor layout needs every binding written.
    gpu::Buffer& unused_binding();
    std::map<std::string, VkDeviceSize> sizes() const;
    // The size rule `name` was created with (SizeUnit::Bytes for images and plain sizes).
    BufferSize size_rule(const std::string& name) const;
    VkDeviceSize size_of(const std::string& name) const;

    // Transients (pipeline/stages/transient_alias.h): `name`'s contents are made every frame by
    // a pass before any pass reads them, and nothing reads them after the frame (no upload, no
    // state carried over, no readback but for debugging). Such buffers may share memory.
    void mark_transient(const std::string& name);
    bool transient(const std::string& name) const { return transient_.count(name) != 0; }
    // Recreates the plan's buffers at their offsets of one device-local allocation (their
    // contents are undefined after). Once per Resources, after every buffer is created.
    void apply_alias_plan(const AliasPlan& plan);
    // The buffers whose memory overlaps `name`'s (empty unless aliased).
    const std::vector<std::string>& aliases(const std::string& name) const;
    // Those of them whose lifetime starts after `name`'s ends: after a frame, `name`'s bytes are
    // theirs (empty: what the frame left in `name` can be read back).
    std::vector<std::string> overwritten_by(const std::string& name) const;
    // The shared allocation's bytes (0 without aliasing) and each aliased buffer's offset in it.
    VkDeviceSize alias_heap_bytes() const { return heap_bytes_; }
    const std::map<std::string, VkDeviceSize>& alias_offsets() const { return alias_offsets_; }

private:
    // Replaces (and destroys) one of that name; `shared`: any owner may.
    gpu::Buffer& put(const std::string& name, gpu::Buffer b, bool shared = false);
    gpu::Context& ctx_;
    std::map<std::string, gpu::Buffer> buffers_;
    std::map<std::string, std::string> owners_;
    std::map<std::string, bool> shared_;
    std::map<std::string, BufferSize> rules_;
    std::string owner_ = "pipeline";
    std::set<std::string> transient_;
    std::map<std::string, std::vector<std::string>> aliases_;
    std::map<std::string, VkDeviceSize> alias_offsets_;
    std::map<std::string, TransientUse> alias_uses_;
    VkDeviceMemory heap_ = VK_NULL_HANDLE;
    VkDeviceSize heap_bytes_ = 0;
};

struct PassContext {
    gpu::Context& gpu;
    VkCommandBuffer cmd;
    Resources& res;
    const FrameSetup& setup;
};

class Pass {
public:
    virtual ~Pass();
    virtual std::string name() const = 0;
    // The resources the pass reads and writes: its programs' bindings (less those a
    // specialization leaves unused) by the SPIR-V's access, and those named by touches().
    // Kept up to date by program(), adopt() and touches(): the graph reads them every frame.
    const std::vector<std::string>& inputs() const { return inputs_; }
    const std::vector<std::string>& outputs() const { return outputs_; }
    // True when the pass writes `resource` outside its programs (a fill, an update, a copy)
    // before they run: it produces it without reading an earlier value.
    bool clears(const std::string& resource) const;
    virtual void record(PassContext& pc) = 0;

protected:
    Pass() = default;  // a pass without programs (fills, copies)
    explicit Pass(gpu::Context& ctx) : ctx_(&ctx) {}
    // Creates a program the pass owns (gpu::create_program) and whose bindings it declares.
    const gpu::Program& program(const std::string& shader, const std::vector<uint32_t>& spec = {},
                                const std::vector<std::string>& unused = {});
    const gpu::Program& adopt(gpu::Program p);  // one created elsewhere, owned from now on
    // Resources read or written outside the programs (vkCmdFillBuffer, copies).
    void touches(std::vector<std::string> reads, std::vector<std::string> writes);

private:
    gpu::Context* ctx_ = nullptr;  // what the programs belong to
    std::deque<gpu::Program> programs_;  // a deque: the references handed out stay valid
    std::vector<std::string> reads_, writes_;
    std::vector<std::string> inputs_, outputs_;
    void declare();  // recomputes inputs_ and outputs_
};

using PassPtr = std::unique_ptr<Pass>;

// A buffer bound to a binding in place of the resource of the binding's name.
struct BindAs {
    const char* binding;
    const gpu::Buffer* buffer;
};
struct NoPush {};  // a dispatch of a program without push constants

// Binds every binding of `p` by name: the resource of that name, `unused_binding` where the
// specialization leaves it unused, or the buffer `as` gives it; then the push constants.
// Fails naming the program and binding when a resource is missing or `as` names no binding.
void bind_named_bytes(PassContext& pc, const gpu::Program& p, const void* push, size_t push_bytes,
                      const std::vector<BindAs>& as = {});
template <typename P>
void bind_named(PassContext& pc, const gpu::Program& p, const P& push, const std::vector<BindAs>& as = {}) {
    static_assert(sizeof(P) <= gpu::kPushConstantBytes && !std::is_pointer_v<P>);
    if constexpr (std::is_same_v<P, NoPush>) bind_named_bytes(pc, p, nullptr, 0, as);
    else bind_named_bytes(pc, p, &push, sizeof(P), as);
}
// bind_named, then vkCmdDispatch(gx, gy, gz) (nothing when a count is 0).
template <typename P>
void dispatch_named(PassContext& pc, const gpu::Program& p, const P& push, uint32_t gx, uint32_t gy = 1, uint32_t gz = 1,
                    const std::vector<BindAs>& as = {}) {
    bind_named(pc, p, push, as);
    if (gx && gy && gz) vkCmdDispatch(pc.cmd, gx, gy, gz);
}

}  // namespace strandlab
