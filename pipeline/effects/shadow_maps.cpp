#include "pipeline/effects/shadow_maps.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "pipeline/core/error.h"
#include "pipeline/core/frame_lights.h"
#include "pipeline/core/shadow_proxy.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

using namespace shader;

namespace {

class ShadowMapPass : public Pass {
public:
    ShadowMapPass(gpu::Context& ctx, std::shared_ptr<ShadowFrameGpu> frame)
        : Pass(ctx), frame_(std::move(frame)), prog_(program("shadow_map")) {
        touches({}, {"shadow_frame", "shadow_depth"});  // updated and cleared here
    }
    std::string name() const override { return "shadow_map"; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        // This frame's matrices (update_frame computed them) and empty maps, before the raster.
        vkCmdUpdateBuffer(pc.cmd, r.get("shadow_frame").buffer, 0, sizeof(ShadowFrameGpu), frame_.get());
        vkCmdFillBuffer(pc.cmd, r.get("shadow_depth").buffer, 0, VK_WHOLE_SIZE, SHADOW_EMPTY);
        gpu::compute_barrier(pc.cmd);
        const uint32_t tris = frame_->counts.y + frame_->counts.z;
        if (frame_->counts.x == 0 || tris == 0) return;
        dispatch_named(pc, prog_, NoPush{}, gpu::groups_for(tris, prog_.local_size[0]), frame_->counts.x);
    }

private:
    std::shared_ptr<ShadowFrameGpu> frame_;
    const gpu::Program& prog_;
};

}  // namespace

void ShadowMapsEffect::prepare(EffectSetup& s) {
    const std::string file = s.scene.path.string();
    settings_ = s.scene.shadow_maps;
    const ShadowMapSettings& st = settings_;

    // Maps for the shadow-casting directional lights (not the environment's directions: the
    // mesh shading integrates the environment analytically, unshadowed).
    auto lights = frame_lights(s.scene, 0.f);
    std::vector<std::string> unmapped;
    for (uint32_t l = 0; l < lights.size(); ++l) {
        uint32_t type = uint32_t(lights[l].direction_type.w);
        if (lights[l].radiance_shadows.w < 0.5f || (type & LIGHT_ENV_FLAG)) continue;
        if ((type & LIGHT_TYPE_MASK) == LIGHT_DIRECTIONAL)
            map_light_.push_back(l);
        else
            unmapped.push_back(fmt::format("lights[{}] ({})", l, (type & LIGHT_TYPE_MASK) == LIGHT_POINT ? "point" : "spot"));
    }
    maps_ = uint32_t(map_light_.size());
    for (auto& u : unmapped)
        spdlog::warn("{}: shadow-maps: {} casts shadows but gets no shadow map (only directional lights do); "
                     "its light on the meshes stays unshadowed",
                     file, u);
    if (maps_ == 0) spdlog::warn("{}: shadow-maps: no shadow-casting directional light, so no shadow map", file);

    // Casters: the meshes, and each groom's proxy (sculpted, or generated from its strands).
    for (auto& m : s.assets.meshes) {
        mesh_triangles_ += uint32_t(m.triangle_count());
        casters_.add(m.bounds());
    }
    std::vector<glm::vec4> proxy_pos;
    std::vector<uint32_t> proxy_idx;
    nlohmann::json proxies = nlohmann::json::array();
    if (st.hair == "proxy") {
        for (size_t g = 0; g < s.assets.grooms.size(); ++g) {
            const std::string& gname = s.scene.grooms[g].name;
            auto sculpted = std::find_if(st.proxies.begin(), st.proxies.end(),
                                         [&](const ShadowProxyDesc& d) { return d.groom == gname; });
            Mesh proxy;
            nlohmann::json rep = {{"groom", gname}};
            if (sculpted != st.proxies.end()) {
                const std::string key = fmt::format("shadow_maps.proxies[{}].file", sculpted - st.proxies.begin());
                std::error_code ec;
                if (!std::filesystem::is_regular_file(sculpted->file, ec))
                    fail_file(file, "{}: file '{}' does not exist", key, sculpted->file.string());
                proxy = load_mesh(sculpted->file);
                transform_mesh(proxy, sculpted->transform.matrix());
                proxy.validate(fmt::format("{}: {} '{}'", file, key, sculpted->file.string()));
                rep["source"] = sculpted->file.string();
            } else {
                ShadowProxyInfo info;
                proxy = make_shadow_proxy(s.assets.grooms[g], st.proxy_voxel, st.proxy_dilate, &info);
                rep["source"] = "generated from the strands' envelope";
                rep["voxel"] = info.voxel;
                rep["grid"] = {info.grid.x, info.grid.y, info.grid.z};
                if (info.voxel > st.proxy_voxel)
                    spdlog::info("{}: shadow-maps: groom '{}' proxy voxel coarsened from {} to {} ({} per axis at most)",
                                 file, gname, st.proxy_voxel, info.voxel, kShadowProxyMaxAxis);
            }
            rep["triangles"] = proxy.triangle_count();
            proxies.push_back(rep);
            casters_.add(proxy.bounds());
            uint32_t base = uint32_t(proxy_pos.size());
            for (auto& p : proxy.positions) proxy_pos.push_back(glm::vec4(p, 1.f));
            for (uint32_t i : proxy.indices) proxy_idx.push_back(base + i);
        }
    }
    proxy_triangles_ = uint32_t(proxy_idx.size() / 3);
    // Skinning moves the meshes from their rest bounds: pad the fit by a tenth of its size.
    if (!casters_.empty()) {
        glm::vec3 pad = glm::vec3(0.1f * glm::length(casters_.extent()) + 1e-4f);
        casters_.lo -= pad;
        casters_.hi += pad;
    }

    const uint64_t texels = uint64_t(st.resolution) * st.resolution;
    const uint64_t depth_bytes = std::max<uint64_t>(maps_, 1) * SHADOW_LAYERS * texels * 4;
    if (depth_bytes > s.gpu.props.limits.maxStorageBufferRange)
        fail_file(file, "shadow_maps.resolution {}: {} maps of {} layers take {} bytes, more than this device's largest "
                  "storage buffer ({} bytes)",
                  st.resolution, maps_, SHADOW_LAYERS, depth_bytes, s.gpu.props.limits.maxStorageBufferRange);
    s.res.create("shadow_frame", sizeof(ShadowFrameGpu));
    s.res.create("shadow_depth", depth_bytes);
    gpu::upload(s.gpu, s.res.create("shadow_proxy_positions", std::max<size_t>(proxy_pos.size(), 1) * 16), proxy_pos);
    gpu::upload(s.gpu, s.res.create("shadow_proxy_indices", std::max<size_t>(proxy_idx.size(), 1) * 4), proxy_idx);

    // Receivers: every mesh takes the proxies' shadow, except, with skin-shadows on, the
    // meshes grooms attach to (their skin gets the hair's shadow from the density volume).
    const bool skin = s.scene.traits().skin_shadows;
    std::vector<uint32_t> receiver;
    for (size_t m = 0; m < s.assets.meshes.size(); ++m) {
        const std::string& mname = s.scene.meshes[m].name;
        bool attached = std::any_of(s.scene.grooms.begin(), s.scene.grooms.end(),
                                    [&](const GroomDesc& g) { return g.attach_to == mname; });
        uint32_t flag = (skin && attached) ? 0u : SHADOW_RECEIVES_HAIR;
        receiver.insert(receiver.end(), s.assets.meshes[m].triangle_count(), flag);
    }
    gpu::upload(s.gpu, s.res.create("shadow_receiver", std::max<size_t>(receiver.size(), 1) * 4), receiver);

    report_ = {{"maps", maps_},
               {"resolution", st.resolution},
               {"pcf_taps", (2 * st.pcf_radius + 1) * (2 * st.pcf_radius + 1)},
               {"normal_offset_texels", st.normal_offset},
               {"hair", st.hair},
               {"proxies", proxies},
               {"mesh_triangles", mesh_triangles_},
               {"proxy_triangles", proxy_triangles_},
               {"shadow_depth_bytes", depth_bytes},
               {"lights_without_map", unmapped}};
}

std::vector<PassPtr> ShadowMapsEffect::passes(gpu::Context& ctx) {
    std::vector<PassPtr> out;
    out.push_back(std::make_unique<ShadowMapPass>(ctx, frame_));
    return out;
}

void ShadowMapsEffect::update_frame(FrameUpdate& f) {
    ShadowFrameGpu& sf = *frame_;
    sf = ShadowFrameGpu{};
    sf.counts = glm::uvec4(maps_, mesh_triangles_, proxy_triangles_, settings_.resolution);
    const float res = float(settings_.resolution);
    nlohmann::json texels = nlohmann::json::array();
    for (uint32_t k = 0; k < maps_; ++k) {
        const uint32_t l = map_light_[k];
        sf.light_map[l / 4][l % 4] = k + 1;
        // An orthographic frame along the light's direction this frame, fitted to the casters'
        // box: square texels, the box's extent across the light plus one texel each side.
        const glm::vec3 d = glm::normalize(glm::vec3(f.frame_gpu.light[l].direction_type));
        const glm::vec3 up = std::abs(d.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
        const glm::vec3 ax = glm::normalize(glm::cross(up, d)), ay = glm::cross(d, ax);
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (int c = 0; c < 8; ++c) {
            glm::vec3 p((c & 1) ? casters_.hi.x : casters_.lo.x, (c & 2) ? casters_.hi.y : casters_.lo.y,
                        (c & 4) ? casters_.hi.z : casters_.lo.z);
            glm::vec3 q(glm::dot(p, ax), glm::dot(p, ay), glm::dot(p, d));
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
        float side = std::max(hi.x - lo.x, hi.y - lo.y) * res / (res - 2.f);
        side = std::max(side, 1e-6f);
        const float depth = std::max(hi.z - lo.z, 1e-6f);
        const glm::vec2 mid(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
        glm::mat4 m(0.f);  // rows: u, v, depth (column-major: m[column][row])
        for (int i = 0; i < 3; ++i) {
            m[i][0] = ax[i] / side;
            m[i][1] = ay[i] / side;
            m[i][2] = d[i] / depth;
        }
        m[3] = glm::vec4(0.5f - mid.x / side, 0.5f - mid.y / side, -lo.z / depth, 1.f);
        const float texel = side / res;
        ShadowMapGpu& g = sf.map[k];
        g.light_clip = m;
        g.direction = glm::vec4(d, texel);
        g.bias = glm::vec4(settings_.normal_offset * texel, 0.5f * texel / depth, 1.f / depth, 0.f);
        g.info = glm::uvec4(settings_.resolution, settings_.pcf_radius, l, 0u);
        texels.push_back(texel);
    }
    nlohmann::json r = report_;
    r["texel_size"] = texels;
    f.report["shadow-maps"] = r;
}

ShadowMapsReadback download_shadow_maps(gpu::Context& ctx, Resources& res) {
    ShadowMapsReadback out;
    gpu::download(ctx, res.get("shadow_frame"), &out.frame, sizeof(ShadowFrameGpu));
    out.maps = out.frame.counts.x;
    out.resolution = out.frame.counts.w;
    auto raw = gpu::download<uint32_t>(ctx, res.get("shadow_depth"));
    out.depth.resize(size_t(out.maps) * SHADOW_LAYERS * out.resolution * out.resolution);
    if (raw.size() < out.depth.size()) fail("internal: shadow_depth holds {} texels, {} needed", raw.size(), out.depth.size());
    for (size_t i = 0; i < out.depth.size(); ++i) {
        float v;
        std::memcpy(&v, &raw[i], 4);
        out.depth[i] = raw[i] == SHADOW_EMPTY ? 1.f : v;
    }
    return out;
}

}  // namespace strandlab
