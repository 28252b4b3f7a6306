#include "pipeline/gpu/program.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <cstring>

#include "pipeline/core/error.h"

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

SpirvInfo reflect_spirv(const std::vector<uint32_t>& w, const std::string& where) {
    if (w.size() < 5 || w[0] != 0x07230203u) fail_file(where, "not a SPIR-V module (bad magic number)");
    SpirvInfo info;
    std::map<uint32_t, uint32_t> binding, set;
    for (size_t i = 5; i < w.size();) {
        uint32_t op = w[i] & 0xffffu, len = w[i] >> 16;
        if (len == 0 || i + len > w.size()) fail_file(where, "truncated SPIR-V instruction at word {}", i);
        if (op == 71 /*OpDecorate*/ && len >= 4) {
            if (w[i + 2] == 33 /*Binding*/) binding[w[i + 1]] = w[i + 3];
            if (w[i + 2] == 34 /*DescriptorSet*/) set[w[i + 1]] = w[i + 3];
        } else if (op == 16 /*OpExecutionMode*/ && len >= 6 && w[i + 2] == 17 /*LocalSize*/) {
            for (int k = 0; k < 3; ++k) info.local_size[k] = w[i + 3 + k];
        }
        i += len;
    }
    for (auto [id, b] : binding) {
        auto s = set.find(id);
        if (s != set.end() && s->second != 0) fail_file(where, "descriptor set {} used; only set 0 is supported", s->second);
        info.bindings.push_back(b);
    }
    std::sort(info.bindings.begin(), info.bindings.end());
    for (size_t i = 0; i < info.bindings.size(); ++i)
        if (info.bindings[i] != i) fail_file(where, "bindings must be 0..n-1 without gaps");
    return info;
}

Program create_program(Context& ctx, const std::string& name, const std::vector<uint32_t>& spec) {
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
    p.bindings = uint32_t(info.bindings.size());
    std::copy(info.local_size, info.local_size + 3, p.local_size);
    VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    mi.codeSize = bytes;
    mi.pCode = words.data();
    VK_CHECK(vkCreateShaderModule(ctx.device, &mi, nullptr, &p.module));

    std::vector<VkDescriptorSetLayoutBinding> lb(p.bindings);
    for (uint32_t i = 0; i < p.bindings; ++i)
        lb[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    li.bindingCount = p.bindings;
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
    VK_CHECK(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &ci, nullptr, &p.pipeline));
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
    if (count != p.bindings)
        fail("program '{}' has {} bindings but {} buffers were given", p.name, p.bindings, count);
    std::vector<VkDescriptorBufferInfo> infos;
    infos.reserve(count);
    for (size_t i = 0; i < count; ++i) infos.push_back({buffers[i]->buffer, 0, VK_WHOLE_SIZE});
    std::vector<VkWriteDescriptorSet> writes(count);
    for (uint32_t i = 0; i < writes.size(); ++i) {
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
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
