#include "pipeline/gpu/program.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <cstring>

#include "pipeline/core/error.h"
#include "pipeline/gpu/pipeline_stats.h"

namespace strandlab::gpu {

std::string shader_dir() {
    if (const char* e = std::getenv("STRANDLAB_SHADERS")) return e;
    std::error_code ec;
    auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        auto d = exe.parent_path() / "shaders";
        if (std::filesystem::exists(d)) return d.string();
    }
#ifdef STRANDLAB_SHADER_DIR
    return STRANDLAB_SHADER_DIR;
#else
    return "shaders";
#endif
}

namespace {

// The module's types, constants and layout decorations: enough to size the push-constant block.
struct SpirvTypes {
    struct Member {
        bool has_offset = false, row_major = false, non_writable = false, non_readable = false;
        uint32_t offset = 0, matrix_stride = 0;
    };
    std::map<uint32_t, std::pair<uint32_t, std::vector<uint32_t>>> types;  // id -> opcode, words after the id
    std::map<uint32_t, uint32_t> constants, array_stride;
    std::map<std::pair<uint32_t, uint32_t>, Member> members;  // (struct, member index)
};

// Bytes of a block member of type `id`: a struct's extent is its largest member offset plus
// that member's size (no trailing padding: what a C++ twin's sizeof gives with glm's 4-byte alignment).
uint32_t type_bytes(const SpirvTypes& t, uint32_t id, const SpirvTypes::Member& layout, int depth,
                    const std::string& where) {
    auto it = t.types.find(id);
    if (it == t.types.end() || depth > 16) fail_file(where, "push-constant block: cannot size type %{}", id);
    const auto& [op, a] = it->second;
    auto need = [&](size_t n) {
        if (a.size() < n) fail_file(where, "push-constant block: truncated type %{}", id);
    };
    switch (op) {
    case 21:  // OpTypeInt
    case 22:  // OpTypeFloat
        need(1);
        return a[0] / 8;
    case 23:  // OpTypeVector
        need(2);
        return a[1] * type_bytes(t, a[0], layout, depth + 1, where);
    case 24: {  // OpTypeMatrix: columns (rows when row-major) of MatrixStride bytes
        need(2);
        auto col = t.types.find(a[0]);
        if (layout.matrix_stride == 0 || col == t.types.end() || col->second.second.size() < 2)
            fail_file(where, "push-constant block: matrix type %{} without a MatrixStride", id);
        return (layout.row_major ? col->second.second[1] : a[1]) * layout.matrix_stride;
    }
    case 28: {  // OpTypeArray
        need(2);
        auto len = t.constants.find(a[1]);
        if (len == t.constants.end()) fail_file(where, "push-constant block: array %{} has no constant length", id);
        auto stride = t.array_stride.find(id);
        uint32_t s = stride != t.array_stride.end() ? stride->second : type_bytes(t, a[0], layout, depth + 1, where);
        return len->second * s;
    }
    case 30: {  // OpTypeStruct
        uint32_t end = 0;
        for (uint32_t m = 0; m < a.size(); ++m) {
            auto mi = t.members.find({id, m});
            if (mi == t.members.end() || !mi->second.has_offset)
                fail_file(where, "push-constant block: member {} of struct %{} has no Offset", m, id);
            end = std::max(end, mi->second.offset + type_bytes(t, a[m], mi->second, depth + 1, where));
        }
        return end;
    }
    }
    fail_file(where, "push-constant block: cannot size type %{} (opcode {})", id, op);
}

// A literal string operand (UTF-8, NUL-terminated, packed little-endian into words).
std::string literal_string(const uint32_t* words, size_t count) {
    std::string out;
    for (size_t i = 0; i < count; ++i)
        for (int b = 0; b < 4; ++b) {
            char c = char((words[i] >> (8 * b)) & 0xffu);
            if (c == 0) return out;
            out.push_back(c);
        }
    return out;
}

}  // namespace

std::string snake_case(const std::string& camel) {
    std::string out;
    for (size_t i = 0; i < camel.size(); ++i) {
        char c = camel[i];
        bool upper = c >= 'A' && c <= 'Z';
        if (upper && i > 0) {
            char p = camel[i - 1];
            if ((p >= 'a' && p <= 'z') || (p >= '0' && p <= '9')) out.push_back('_');
        }
        out.push_back(upper ? char(c - 'A' + 'a') : c);
    }
    return out;
}

SpirvInfo reflect_spirv(const std::vector<uint32_t>& w, const std::string& where) {
    if (w.size() < 5 || w[0] != 0x07230203u) fail_file(where, "not a SPIR-V module (bad magic number)");
    SpirvInfo info;
    std::map<uint32_t, uint32_t> binding, set;
    SpirvTypes types;
    std::map<uint32_t, uint32_t> pointee;  // OpTypePointer id -> pointed-to type
    std::set<uint32_t> blocks;             // Block-decorated structs
    std::vector<uint32_t> push_pointers;   // types of the PushConstant variables
    std::map<uint32_t, uint32_t> variable_type;  // OpVariable id -> its pointer type
    std::map<uint32_t, uint32_t> storage_class;  // OpVariable id -> its storage class
    std::map<uint32_t, std::string> names;       // OpName
    std::set<uint32_t> non_writable, non_readable;  // decorated variables
    for (size_t i = 5; i < w.size();) {
        uint32_t op = w[i] & 0xffffu, len = w[i] >> 16;
        if (len == 0 || i + len > w.size()) fail_file(where, "truncated SPIR-V instruction at word {}", i);
        if (op == 5 /*OpName*/ && len >= 3) {
            names[w[i + 1]] = literal_string(&w[i + 2], len - 2);
        } else if (op == 71 /*OpDecorate*/ && len >= 3) {
            if (w[i + 2] == 2 /*Block*/) blocks.insert(w[i + 1]);
            if (w[i + 2] == 24 /*NonWritable*/) non_writable.insert(w[i + 1]);
            if (w[i + 2] == 25 /*NonReadable*/) non_readable.insert(w[i + 1]);
            if (len >= 4) {
                if (w[i + 2] == 33 /*Binding*/) binding[w[i + 1]] = w[i + 3];
                if (w[i + 2] == 34 /*DescriptorSet*/) set[w[i + 1]] = w[i + 3];
                if (w[i + 2] == 6 /*ArrayStride*/) types.array_stride[w[i + 1]] = w[i + 3];
            }
        } else if (op == 72 /*OpMemberDecorate*/ && len >= 4) {
            auto& m = types.members[{w[i + 1], w[i + 2]}];
            if (w[i + 3] == 4 /*RowMajor*/) m.row_major = true;
            if (w[i + 3] == 24 /*NonWritable*/) m.non_writable = true;
            if (w[i + 3] == 25 /*NonReadable*/) m.non_readable = true;
            if (len >= 5 && w[i + 3] == 35 /*Offset*/) {
                m.has_offset = true;
                m.offset = w[i + 4];
            }
            if (len >= 5 && w[i + 3] == 7 /*MatrixStride*/) m.matrix_stride = w[i + 4];
        } else if (op >= 20 && op <= 30 && len >= 2) {  // OpTypeBool .. OpTypeStruct
            types.types[w[i + 1]] = {op, std::vector<uint32_t>(w.begin() + i + 2, w.begin() + i + len)};
        } else if (op == 32 /*OpTypePointer*/ && len >= 4) {
            pointee[w[i + 1]] = w[i + 3];
        } else if (op == 43 /*OpConstant*/ && len >= 4) {
            types.constants[w[i + 2]] = w[i + 3];
        } else if (op == 59 /*OpVariable*/ && len >= 4) {
            if (w[i + 3] == 9 /*PushConstant*/) push_pointers.push_back(w[i + 1]);
            variable_type[w[i + 2]] = w[i + 1];
            storage_class[w[i + 2]] = w[i + 3];
        } else if (op == 16 /*OpExecutionMode*/ && len >= 6 && w[i + 2] == 17 /*LocalSize*/) {
            for (int k = 0; k < 3; ++k) info.local_size[k] = w[i + 3 + k];
        }
        i += len;
    }
    std::map<uint32_t, VkDescriptorType> type_of;  // binding -> descriptor type
    std::map<uint32_t, std::string> name_of;       // binding -> resource name
    std::map<uint32_t, Access> access_of;
    for (auto [id, b] : binding) {
        auto s = set.find(id);
        if (s != set.end() && s->second != 0) fail_file(where, "descriptor set {} used; only set 0 is supported", s->second);
        info.bindings.push_back(b);
        // A UniformConstant pointer to OpTypeSampledImage is a combined image sampler, to an
        // OpTypeImage of Sampled = 2 a storage image; any other image or sampler kind (or an
        // array of them) is refused. A block in the Uniform storage class is a uniform buffer
        // (read through the constant cache: on NVIDIA its members are instruction operands, no
        // loads), other buffers are storage buffers.
        VkDescriptorType t = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        auto var = variable_type.find(id);
        auto pt = var == variable_type.end() ? pointee.end() : pointee.find(var->second);
        auto ty = pt == pointee.end() ? types.types.end() : types.types.find(pt->second);
        if (ty != types.types.end()) {
            const uint32_t op = ty->second.first;
            auto sc = storage_class.find(id);
            if (op == 30 /*OpTypeStruct*/ && sc != storage_class.end() && sc->second == 2 /*Uniform*/)
                t = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
            else if (op == 27 /*OpTypeSampledImage*/) t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            else if (op == 25 /*OpTypeImage*/ && ty->second.second.size() >= 7 && ty->second.second[5] == 2)
                t = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
            else if (op == 25 /*OpTypeImage*/ || op == 26 /*OpTypeSampler*/ || op == 28 /*OpTypeArray*/ ||
                     op == 29 /*OpTypeRuntimeArray*/)
                fail_file(where, "binding {} is a separate image, sampler or an array of them; only storage buffers, "
                                 "storage images and single combined image samplers are supported", b);
        }
        type_of[b] = t;
        // The resource's name: an image's variable name; a buffer block's type name in snake case.
        std::string name;
        bool ro = non_writable.count(id) > 0, wo = non_readable.count(id) > 0;
        if (t == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER) {
            auto n = names.find(id);
            if (n != names.end()) name = n->second;
            ro = true;
        } else if (t == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE) {
            auto n = names.find(id);
            if (n != names.end()) name = n->second;  // access: the variable's NonWritable / NonReadable
        } else if (pt != pointee.end()) {
            auto n = names.find(pt->second);
            if (n != names.end()) name = snake_case(n->second);
            // A block is read-only (write-only) when every member is NonWritable (NonReadable).
            if (ty != types.types.end() && ty->second.first == 30 /*OpTypeStruct*/ && !ty->second.second.empty()) {
                bool all_ro = true, all_wo = true;
                for (uint32_t m = 0; m < ty->second.second.size(); ++m) {
                    auto mi = types.members.find({pt->second, m});
                    all_ro &= mi != types.members.end() && mi->second.non_writable;
                    all_wo &= mi != types.members.end() && mi->second.non_readable;
                }
                ro |= all_ro;
                wo |= all_wo;
            }
            ro |= t == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;  // uniform blocks are read-only
        }
        if (name.empty()) fail_file(where, "binding {} has no name (a buffer block needs a type name)", b);
        if (ro && wo) fail_file(where, "binding {} ('{}') is both readonly and writeonly", b, name);
        name_of[b] = name;
        access_of[b] = ro ? Access::Read : wo ? Access::Write : Access::ReadWrite;
    }
    std::sort(info.bindings.begin(), info.bindings.end());
    for (uint32_t b : info.bindings) {
        info.types.push_back(type_of[b]);
        info.names.push_back(name_of[b]);
        info.access.push_back(access_of[b]);
    }
    for (size_t i = 0; i < info.bindings.size(); ++i)
        if (info.bindings[i] != i) fail_file(where, "bindings must be 0..n-1 without gaps");
    // A dispatch binds by name: two bindings of one name would be ambiguous.
    for (size_t i = 0; i < info.names.size(); ++i)
        for (size_t j = i + 1; j < info.names.size(); ++j)
            if (info.names[i] == info.names[j])
                fail_file(where, "bindings {} and {} are both named '{}'", i, j, info.names[i]);
    for (uint32_t ptr : push_pointers) {
        auto block = pointee.find(ptr);
        if (block == pointee.end() || !blocks.count(block->second))
            fail_file(where, "the push-constant variable is not a Block-decorated struct");
        info.push_bytes = std::max(info.push_bytes, type_bytes(types, block->second, {}, 0, where));
    }
    return info;
}

int find_binding(const Program& p, const std::string& name) {
    for (size_t i = 0; i < p.bindings.size(); ++i)
        if (p.bindings[i].name == name) return int(i);
    return -1;
}

Program create_program(Context& ctx, const std::string& name, const std::vector<uint32_t>& spec,
                       const std::vector<std::string>& unused) {
    std::string path = shader_dir() + "/" + name + ".spv";
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) fail_file(path, "cannot open compiled shader (set STRANDLAB_SHADERS to the folder of .spv files)");
    size_t bytes = size_t(f.tellg());
    if (bytes % 4) fail_file(path, "size is not a multiple of 4");
    std::vector<uint32_t> words(bytes / 4);
    f.seekg(0);
    f.read(reinterpret_cast<char*>(words.data()), std::streamsize(bytes));
    SpirvInfo info = reflect_spirv(words, path);

    Program p;
    p.name = name;
    for (size_t i = 0; i < info.bindings.size(); ++i) p.bindings.push_back({info.names[i], info.types[i], info.access[i]});
    for (auto& u : unused)
        if (find_binding(p, u) < 0) fail_file(path, "no binding named '{}' (named unused by its owner)", u);
    p.unused = unused;
    p.push_bytes = info.push_bytes;
    if (p.push_bytes > kPushConstantBytes)
        fail_file(path, "push-constant block of {} bytes; at most {} are supported", p.push_bytes, kPushConstantBytes);
    std::copy(info.local_size, info.local_size + 3, p.local_size);
    VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    mi.codeSize = bytes;
    mi.pCode = words.data();
    VK_CHECK(vkCreateShaderModule(ctx.device, &mi, nullptr, &p.module));

    std::vector<VkDescriptorSetLayoutBinding> lb(p.bindings.size());
    for (uint32_t i = 0; i < lb.size(); ++i) lb[i] = {i, p.bindings[i].type, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    li.bindingCount = uint32_t(lb.size());
    li.pBindings = lb.data();
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &li, nullptr, &p.set_layout));
    VkPushConstantRange pr{VK_SHADER_STAGE_COMPUTE_BIT, 0, kPushConstantBytes};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &p.set_layout;
    pli.pushConstantRangeCount = 1;
    pli.pPushConstantRanges = &pr;
    VK_CHECK(vkCreatePipelineLayout(ctx.device, &pli, nullptr, &p.layout));

    std::vector<VkSpecializationMapEntry> entries(spec.size());
    for (uint32_t i = 0; i < spec.size(); ++i) entries[i] = {i, i * 4, 4};
    VkSpecializationInfo si{uint32_t(entries.size()), entries.data(), spec.size() * 4, spec.data()};
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = p.module;
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = spec.empty() ? nullptr : &si;
    ci.layout = p.layout;
    if (ctx.capture_statistics) ci.flags |= VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
    VK_CHECK(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &ci, nullptr, &p.pipeline));
    if (ctx.capture_statistics) record_pipeline_statistics(ctx, statistics_key(name, spec), p.pipeline);
    return p;
}

void destroy_program(Context& ctx, Program& p) {
    if (p.pipeline) vkDestroyPipeline(ctx.device, p.pipeline, nullptr);
    if (p.layout) vkDestroyPipelineLayout(ctx.device, p.layout, nullptr);
    if (p.set_layout) vkDestroyDescriptorSetLayout(ctx.device, p.set_layout, nullptr);
    if (p.module) vkDestroyShaderModule(ctx.device, p.module, nullptr);
    p = Program{};
}

void bind_program(Context& ctx, VkCommandBuffer cmd, const Program& p, const Buffer* const* buffers, size_t count,
                  const void* push, size_t push_bytes) {
    if (count != p.bindings.size())
        fail("program '{}' has {} bindings but {} buffers were given", p.name, p.bindings.size(), count);
    if (push_bytes != p.push_bytes)
        fail("program '{}' declares {} bytes of push constants but {} were given (the C++ and GLSL push structs "
             "differ: share one from shaders/shared/push_constants.h)",
             p.name, p.push_bytes, push_bytes);
    std::vector<VkDescriptorBufferInfo> infos(count);
    std::vector<VkDescriptorImageInfo> images(count);
    std::vector<VkWriteDescriptorSet> writes(count);
    for (uint32_t i = 0; i < writes.size(); ++i) {
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = p.bindings[i].type;
        const bool sampled = p.bindings[i].type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        const bool image = sampled || p.bindings[i].type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        if (image != (buffers[i]->image != VK_NULL_HANDLE))
            fail("program '{}' binding {} ('{}') {} but '{}' is {}", p.name, i, p.bindings[i].name,
                 image ? "is an image" : "is a buffer", buffers[i]->name, buffers[i]->image ? "an image" : "a buffer");
        if (image) {  // images rest in GENERAL (create_image3d)
            // A storage image writes level 0 (a view of one level); a sampler reads every level.
            VkImageView view = !sampled && buffers[i]->level0_view ? buffers[i]->level0_view : buffers[i]->view;
            images[i] = {sampled ? buffers[i]->sampler : VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL};
            writes[i].pImageInfo = &images[i];
        } else {
            if (p.bindings[i].type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER &&
                buffers[i]->size > ctx.props.limits.maxUniformBufferRange)
                fail("program '{}' binding {} ('{}') is a uniform buffer, but '{}' has {} bytes, over the device's {}",
                     p.name, i, p.bindings[i].name, buffers[i]->name, buffers[i]->size,
                     ctx.props.limits.maxUniformBufferRange);
            infos[i] = {buffers[i]->buffer, 0, VK_WHOLE_SIZE};
            writes[i].pBufferInfo = &infos[i];
        }
    }
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    if (!writes.empty())
        ctx.push_descriptor_set(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, uint32_t(writes.size()), writes.data());
    if (push_bytes) {
        uint8_t block[kPushConstantBytes] = {};
        std::memcpy(block, push, push_bytes);
        vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, kPushConstantBytes, block);
    }
}

void dispatch_bytes(Context& ctx, VkCommandBuffer cmd, const Program& p, std::initializer_list<const Buffer*> buffers,
                    const void* push, size_t push_bytes, uint32_t gx, uint32_t gy, uint32_t gz) {
    bind_program(ctx, cmd, p, buffers.begin(), buffers.size(), push, push_bytes);
    if (gx && gy && gz) vkCmdDispatch(cmd, gx, gy, gz);
}

}  // namespace strandlab::gpu
