#include "pipeline/stages/pass.h"

#include <algorithm>

#include "pipeline/core/error.h"

namespace strandlab {

Resources::~Resources() {
    for (auto& [name, b] : buffers_) gpu::destroy_buffer(ctx_, b);
    if (heap_) vkFreeMemory(ctx_.device, heap_, nullptr);
}

VkDeviceSize Resources::size_of(const std::string& name) const {
    auto it = buffers_.find(name);
    return it == buffers_.end() ? 0 : it->second.size;
}

void Resources::mark_transient(const std::string& name) {
    auto it = buffers_.find(name);
    if (it == buffers_.end()) fail("internal: transient buffer '{}' was never created", name);
    if (it->second.image) fail("internal: '{}' is an image; only buffers can be transient", name);
    transient_.insert(name);
}

void Resources::apply_alias_plan(const AliasPlan& plan) {
    if (heap_) fail("internal: the transients are already aliased");
    if (plan.placements.empty()) return;
    heap_ = gpu::allocate_buffer_heap(ctx_, plan.heap_bytes, "transient heap");
    heap_bytes_ = plan.heap_bytes;
    for (const TransientPlacement& p : plan.placements) {
        auto it = buffers_.find(p.use.name);
        if (it == buffers_.end() || !transient(p.use.name) || it->second.size != p.use.bytes)
            fail("internal: the alias plan places '{}' ({} bytes), which is not a transient of that size", p.use.name,
                 p.use.bytes);
        // In place: passes hold references to the map's entries.
        gpu::destroy_buffer(ctx_, it->second);
        it->second = gpu::create_buffer_in(ctx_, p.use.bytes, p.use.name, heap_, p.offset);
        alias_offsets_[p.use.name] = p.offset;
        alias_uses_[p.use.name] = p.use;
    }
    for (const TransientPlacement& a : plan.placements)
        for (const TransientPlacement& b : plan.placements)
            if (&a != &b && a.offset < b.offset + b.use.bytes && b.offset < a.offset + a.use.bytes)
                aliases_[a.use.name].push_back(b.use.name);
}

std::vector<std::string> Resources::overwritten_by(const std::string& name) const {
    std::vector<std::string> out;
    for (auto& a : aliases(name))
        if (alias_uses_.at(a).first > alias_uses_.at(name).last) out.push_back(a);
    return out;
}

const std::vector<std::string>& Resources::aliases(const std::string& name) const {
    static const std::vector<std::string> none;
    auto it = aliases_.find(name);
    return it == aliases_.end() ? none : it->second;
}

std::string Resources::owner(const std::string& name) const {
    auto it = owners_.find(name);
    return it == owners_.end() ? std::string() : it->second;
}

gpu::Buffer& Resources::put(const std::string& name, gpu::Buffer b, bool shared) {
    auto o = owners_.find(name);
    if (o != owners_.end() && o->second != owner_ && !(shared && shared_[name])) {
        gpu::destroy_buffer(ctx_, b);
        fail("internal: '{}' creates buffer '{}', which '{}' created (one owner per resource; a resource several "
             "owners provide is created with create_shared)",
             owner_, name, o->second);
    }
    owners_[name] = owner_;
    shared_[name] = shared;
    rules_.erase(name);  // create() declares its rule after
    auto it = buffers_.find(name);
    if (it != buffers_.end()) gpu::destroy_buffer(ctx_, it->second);
    return buffers_[name] = b;
}

const char* size_unit_name(SizeUnit u) {
    switch (u) {
        case SizeUnit::Bytes: return "bytes";
        case SizeUnit::DrawnVertex: return "drawn vertex";
        case SizeUnit::GroomVertex: return "groom vertex";
        case SizeUnit::ScreenPixel: return "screen pixel";
        case SizeUnit::AtlasPixel: return "atlas pixel";
    }
    return "bytes";
}

gpu::Buffer& Resources::create(const std::string& name, BufferSize size) {
    gpu::Buffer& b = put(name, gpu::create_buffer(ctx_, size.bytes(), name));
    rules_[name] = size;
    return b;
}

BufferSize Resources::size_rule(const std::string& name) const {
    auto it = rules_.find(name);
    if (it != rules_.end()) return it->second;
    auto b = buffers_.find(name);
    return {SizeUnit::Bytes, b == buffers_.end() ? 0 : b->second.size, 1};
}

gpu::Buffer& Resources::create_shared(const std::string& name, VkDeviceSize bytes) {
    return put(name, gpu::create_buffer(ctx_, bytes, name), true);
}

gpu::Buffer& Resources::create_image3d(const std::string& name, VkExtent3D extent, VkFormat format,
                                       uint32_t texel_bytes, uint32_t mip_levels) {
    return put(name, gpu::create_image3d(ctx_, extent, format, texel_bytes, name, mip_levels));
}

gpu::Buffer& Resources::get(const std::string& name) {
    auto it = buffers_.find(name);
    if (it == buffers_.end()) fail("internal: buffer '{}' was never created", name);
    return it->second;
}

gpu::Buffer& Resources::unused_binding() {
    auto it = buffers_.find("unused_binding");
    return it != buffers_.end() ? it->second : create("unused_binding", 16);
}

std::map<std::string, VkDeviceSize> Resources::sizes() const {
    std::map<std::string, VkDeviceSize> out;
    for (auto& [name, b] : buffers_) out[name] = b.size;
    return out;
}

Pass::~Pass() {
    for (auto& p : programs_) gpu::destroy_program(*ctx_, p);
}

const gpu::Program& Pass::program(const std::string& shader, const std::vector<uint32_t>& spec,
                                  const std::vector<std::string>& unused) {
    if (!ctx_) fail("internal: pass '{}' was built without a device and cannot create programs", shader);
    return adopt(gpu::create_program(*ctx_, shader, spec, unused));
}

const gpu::Program& Pass::adopt(gpu::Program p) {
    if (!ctx_) fail("internal: pass without a device cannot own program '{}'", p.name);
    programs_.push_back(std::move(p));
    declare();
    return programs_.back();
}

void Pass::touches(std::vector<std::string> reads, std::vector<std::string> writes) {
    reads_.insert(reads_.end(), reads.begin(), reads.end());
    writes_.insert(writes_.end(), writes.begin(), writes.end());
    declare();
}

namespace {
std::vector<std::string> declared(const std::deque<gpu::Program>& programs, const std::vector<std::string>& extra,
                                  bool (*has)(gpu::Access)) {
    std::vector<std::string> out;
    auto add = [&](const std::string& n) {
        if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    };
    for (auto& p : programs)
        for (auto& b : p.bindings)
            if (has(b.access) && std::find(p.unused.begin(), p.unused.end(), b.name) == p.unused.end()) add(b.name);
    for (auto& n : extra) add(n);
    return out;
}
}  // namespace

bool Pass::clears(const std::string& resource) const {
    return std::find(writes_.begin(), writes_.end(), resource) != writes_.end();
}

void Pass::declare() {
    inputs_ = declared(programs_, reads_, gpu::reads);
    outputs_ = declared(programs_, writes_, gpu::writes);
}

void bind_named_bytes(PassContext& pc, const gpu::Program& p, const void* push, size_t push_bytes,
                      const std::vector<BindAs>& as) {
    for (auto& a : as)
        if (gpu::find_binding(p, a.binding) < 0) fail("internal: program '{}' has no binding named '{}'", p.name, a.binding);
    std::vector<const gpu::Buffer*> buffers;
    for (auto& b : p.bindings) {
        const gpu::Buffer* buf = nullptr;
        for (auto& a : as)
            if (b.name == a.binding) buf = a.buffer;
        if (!buf && std::find(p.unused.begin(), p.unused.end(), b.name) != p.unused.end()) {
            if (b.type != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER && b.type != VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
                fail("internal: program '{}' leaves image binding '{}' unused; only buffer bindings can be", p.name,
                     b.name);
            buf = &pc.res.unused_binding();
        }
        if (!buf) {
            if (!pc.res.has(b.name))
                fail("internal: program '{}' binds '{}', which no pass, effect or method created", p.name, b.name);
            buf = &pc.res.get(b.name);
        }
        buffers.push_back(buf);
    }
    gpu::bind_program(pc.gpu, pc.cmd, p, buffers.data(), buffers.size(), push, push_bytes);
}

}  // namespace strandlab
