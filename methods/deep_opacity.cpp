#include "methods/deep_opacity.h"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "pipeline/core/error.h"
#include "pipeline/core/frame_lights.h"
#include "pipeline/stages/vertex_list.h"
#include "pipeline/gpu/buffer.h"
#include "shared/deep_opacity_types.h"
#include "shared/push_constants.h"

namespace strandlab {

namespace {

constexpr uint32_t kMaxGroups = 65535;         // per dispatch dimension (the guaranteed minimum)

using shader::DomPush;
static_assert(sizeof(shader::DomLight) == 96, "DomLight: six vec4, as std430 lays them out");

// What the passes need, copied into each (they may outlive a reconfigured method).
struct DomConfig {
    DomPush push{};
    uint32_t vertices = 0, triangles = 0;
};

// `items` lanes of 64, with `gy` in y; x groups beyond the limit spill into z (DOM_ITEM).
void dispatch_items(PassContext& pc, const gpu::Program& p, DomPush push, uint32_t items, uint32_t gy = 1) {
    if (items == 0) return;
    push.dims.w = items;
    uint32_t groups = gpu::groups_for(items, p.local_size[0]);
    uint32_t gx = std::min(groups, kMaxGroups), gz = (groups + gx - 1) / gx;
    dispatch_named(pc, p, push, gx, gy, gz);
}

class DomPass : public Pass {
public:
    DomPass(gpu::Context& ctx, const DomConfig& cfg) : Pass(ctx), cfg_(cfg) {}

protected:
    DomConfig cfg_;
};

// Clears the maps, fits each light's frame to the grooms' bounds, rasterizes the nearest
// hair depth and the mesh depth.
class DepthPass : public DomPass {
public:
    DepthPass(gpu::Context& ctx, const DomConfig& cfg)
        : DomPass(ctx, cfg),
          setup_(program("deep_opacity_setup")),
          depth_(program("deep_opacity_depth")),
          mesh_(program("deep_opacity_mesh")) {
        touches({}, {"dom_depth", "dom_mesh_depth", "dom_layers"});  // cleared here
    }
    std::string name() const override { return "dom_depth"; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        vkCmdFillBuffer(pc.cmd, r.get("dom_depth").buffer, 0, VK_WHOLE_SIZE, shader::DOM_EMPTY_DEPTH);
        vkCmdFillBuffer(pc.cmd, r.get("dom_mesh_depth").buffer, 0, VK_WHOLE_SIZE, shader::DOM_EMPTY_DEPTH);
        vkCmdFillBuffer(pc.cmd, r.get("dom_layers").buffer, 0, VK_WHOLE_SIZE, 0u);
        uint32_t maps = cfg_.push.dims.z;
        dispatch_named(pc, setup_, cfg_.push, gpu::groups_for(maps, setup_.local_size[0]));
        gpu::compute_barrier(pc.cmd);
        dispatch_items(pc, depth_, cfg_.push, cfg_.vertices, maps);
        dispatch_items(pc, mesh_, cfg_.push, cfg_.triangles, maps);
    }

private:
    const gpu::Program &setup_, &depth_, &mesh_;
};

// Splats every segment's crossings into its layer, then sums the layers front to back.
class AccumulatePass : public DomPass {
public:
    AccumulatePass(gpu::Context& ctx, const DomConfig& cfg)
        : DomPass(ctx, cfg), accumulate_(program("deep_opacity_accumulate")), prefix_(program("deep_opacity_prefix")) {}
    std::string name() const override { return "dom_accumulate"; }
    void record(PassContext& pc) override {
        uint32_t maps = cfg_.push.dims.z, n = cfg_.push.dims.x;
        dispatch_items(pc, accumulate_, cfg_.push, cfg_.vertices, maps);
        gpu::compute_barrier(pc.cmd);
        dispatch_items(pc, prefix_, cfg_.push, maps * n * n);
    }

private:
    const gpu::Program &accumulate_, &prefix_;
};

// Transmittance per vertex and light into light_visibility.
class LookupPass : public DomPass {
public:
    LookupPass(gpu::Context& ctx, const DomConfig& cfg) : DomPass(ctx, cfg), prog_(program("deep_opacity_lookup")) {}
    std::string name() const override { return "dom_lookup"; }
    void record(PassContext& pc) override {
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m) {
            DomPush push = cfg_.push;
            push.extra.x = m;
            dispatch_listed(pc, prog_, push, m);
        }
    }

private:
    const gpu::Program& prog_;
};

double mib(uint64_t bytes) { return double(bytes) / (1024.0 * 1024.0); }

}  // namespace

DeepOpacityMemory deep_opacity_memory(uint32_t map_size, uint32_t layers, uint32_t maps) {
    DeepOpacityMemory m;
    m.map_size = map_size;
    m.layers = layers;
    m.maps = maps;
    uint64_t texels = uint64_t(map_size) * map_size * maps;
    m.layer_bytes = texels * layers * 4;
    m.depth_bytes = texels * 4;
    return m;
}

std::vector<uint32_t> deep_opacity_light_maps(const std::vector<shader::LightGpu>& lights, bool environment) {
    std::vector<uint32_t> out;
    uint32_t next = 0;
    for (auto& l : lights) {
        bool env = (uint32_t(l.direction_type.w) & shader::LIGHT_ENV_FLAG) != 0;
        bool shadows = l.radiance_shadows.w > 0.5f;
        out.push_back(shadows && (environment || !env) ? next++ : shader::DOM_NO_MAP);
    }
    return out;
}

ParamTable DeepOpacityMethod::parameters() const {
    return {
        integer("map_size", 512, 8, 4096, "texels per side of each light's map: map_size^2 texels per light"),
        integer("layers", 4, 1, 16, "opacity layers per texel"),
        real("layer_spacing", 0.1, 0.0, 1.0,
             "depth of each layer as a fraction of the groom's depth extent along the light; layers are uniform, "
             "the last one holds everything beyond",
             true),
        flag("environment", true, "give each of the environment's 8 directions its own map (false: unshadowed)"),
        integer("max_lights", 16, 1, shader::MAX_LIGHTS, "most maps allowed: a guard on memory, the scene is refused beyond it"),
        real("mesh_bias", 2.0, 0.0, kUnbounded, "depth bias of the head-mesh test, in texels"),
    };
}

void DeepOpacityMethod::prepare(MethodSetup& ms) {
    auto lights = frame_lights(ms.scene, 0.f);
    map_of_light_ = deep_opacity_light_maps(lights, params_.at("environment").get<bool>());
    uint32_t maps = 0;
    for (uint32_t m : map_of_light_) maps += m != shader::DOM_NO_MAP;
    auto map_size = params_.at("map_size").get<uint32_t>();
    auto layers = params_.at("layers").get<uint32_t>();
    memory_ = deep_opacity_memory(map_size, layers, maps);
    auto max_lights = params_.at("max_lights").get<uint32_t>();
    if (maps > max_lights)
        fail_file(ms.scene.path.string(),
                  "deep-opacity needs {} maps (shadow-casting lights; the environment counts {}), more than "
                  "max_lights={}: they would take {:.1f} MiB; raise max_lights, or set environment=false",
                  maps, shader::ENV_DIRECTIONS, max_lights, mib(memory_.total()));
    uint64_t limit = ms.gpu.props.limits.maxStorageBufferRange;
    if (memory_.layer_bytes > limit)
        fail_file(ms.scene.path.string(),
                  "deep-opacity: {} maps of {}^2 x {} layers need {:.1f} MiB in one buffer, more than this device's "
                  "{:.1f} MiB storage-buffer limit; lower map_size or layers, or set environment=false",
                  maps, map_size, layers, mib(memory_.layer_bytes), mib(limit));

    vertices_ = 0;
    for (auto& m : ms.setup.models) vertices_ += m.vertex_count;
    triangles_ = ms.setup.triangle_count;
    lights_ = ms.setup.light_count;
    if (lights_ != map_of_light_.size())
        fail("deep-opacity: the frame has {} lights, the scene's lights expand to {}", lights_, map_of_light_.size());
    visibility_bytes_ = std::max<uint64_t>(uint64_t(vertices_) * ms.setup.visibility_stride * 4, 16);
    ms.res.create("light_visibility", visibility_bytes_);
    uint32_t alloc_maps = std::max(maps, 1u);  // keep every buffer bindable when no light casts shadows
    ms.res.create("dom_lights", alloc_maps * sizeof(shader::DomLight));
    ms.res.create("dom_depth", uint64_t(map_size) * map_size * alloc_maps * 4);
    ms.res.create("dom_mesh_depth", uint64_t(map_size) * map_size * alloc_maps * 4);
    ms.res.create("dom_layers", uint64_t(map_size) * map_size * alloc_maps * layers * 4);
    spdlog::info("deep-opacity: {} maps of {}^2 x {} layers: {:.1f} MiB of opacity layers + {:.1f} MiB of depth maps "
                 "= {:.1f} MiB",
                 maps, map_size, layers, mib(memory_.layer_bytes), mib(2 * memory_.depth_bytes), mib(memory_.total()));
}

std::vector<PassPtr> DeepOpacityMethod::passes(gpu::Context& ctx) {
    DomConfig cfg;
    cfg.push.dims = glm::uvec4(memory_.map_size, memory_.layers, memory_.maps, 0);
    cfg.push.extra = glm::uvec4(0, lights_, 0, 0);
    cfg.push.knobs = glm::vec4(params_.at("layer_spacing").get<float>(), params_.at("mesh_bias").get<float>(), 0, 0);
    for (uint32_t l = 0; l < 16; ++l) cfg.push.map_of_light[l / 4][l % 4] = l < map_of_light_.size() ? map_of_light_[l] : shader::DOM_NO_MAP;
    cfg.vertices = vertices_;
    cfg.triangles = triangles_;
    std::vector<PassPtr> out;
    if (memory_.maps > 0) {
        out.push_back(std::make_unique<DepthPass>(ctx, cfg));
        out.push_back(std::make_unique<AccumulatePass>(ctx, cfg));
    }
    out.push_back(std::make_unique<LookupPass>(ctx, cfg));
    return out;
}

nlohmann::json DeepOpacityMethod::report() const {
    uint64_t lights_bytes = std::max(memory_.maps, 1u) * sizeof(shader::DomLight);
    return {{"offline_s", 0.0},
            {"map_memory_bytes", memory_.total()},
            {"map_memory_mib", mib(memory_.total())},
            {"memory_bytes", memory_.total() + lights_bytes + visibility_bytes_},
            {"memory", {{"dom_layers", memory_.layer_bytes},
                        {"dom_depth", memory_.depth_bytes},
                        {"dom_mesh_depth", memory_.depth_bytes},
                        {"dom_lights", lights_bytes},
                        {"light_visibility", visibility_bytes_}}},
            {"memory_formula", "map_size^2 * layers * maps * 4 (layers) + 2 * map_size^2 * maps * 4 (hair and mesh depth)"},
            {"maps", memory_.maps},
            {"notes", "the talk discarded deep opacity maps for this memory (it grows with map_size^2 * layers per "
                      "light) and for rasterizing the hair once per light; point and spot lights get one perspective "
                      "map aimed at the groom (no cube maps)"}};
}

}  // namespace strandlab
