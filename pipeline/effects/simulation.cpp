#include "pipeline/effects/simulation.h"

#include "methods/offline_services.h"

#include <chrono>

#include <glm/gtc/packing.hpp>
#include <spdlog/spdlog.h>

#include "pipeline/core/animation.h"
#include "pipeline/core/error.h"
#include "pipeline/effects/model_bounds.h"
#include "pipeline/effects/wind.h"
#include "pipeline/stages/simulate.h"
#include "stages/effect_types.h"

namespace strandlab {

void SimulationEffect::prepare(EffectSetup& s) {
    gpu_ = &s.gpu;
    res_ = &s.res;
    scene_ = &s.scene;
    skinning_ = s.scene.traits().roots_skinned;
    const std::string file = s.scene.path.string();
    // One collision mesh: the mesh the grooms attach to (grooms attached to none still collide with it).
    for (size_t g = 0; g < s.scene.grooms.size(); ++g) {
        const std::string& a = s.scene.grooms[g].attach_to;
        if (a.empty()) continue;
        int m = -1;
        for (size_t i = 0; i < s.scene.meshes.size(); ++i)
            if (s.scene.meshes[i].name == a) m = int(i);
        if (collision_mesh_ >= 0 && m != collision_mesh_)
            fail_file(file, "simulation: grooms attach to meshes '{}' and '{}'; the simulation collides with one head",
                      s.scene.meshes[size_t(collision_mesh_)].name, a);
        collision_mesh_ = m;
    }

    // Head space is the head's rest pose in world coordinates: the assets as loaded.
    std::vector<glm::uvec2> ranges;
    std::vector<glm::vec4> rest;
    std::vector<float> radius;  // each vertex's, as `positions` holds it (Renderer::upload_static)
    for (size_t g = 0; g < s.assets.grooms.size(); ++g) {
        const Groom& gr = s.assets.grooms[g];
        float longest = 0.f;
        for (size_t st = 0; st < gr.strand_count(); ++st) {
            uint32_t first = uint32_t(rest.size());
            ranges.push_back({first, gr.strand_size(st)});
            float len = 0.f;
            for (uint32_t v = gr.strand_offsets[st]; v < gr.strand_offsets[st + 1]; ++v) {
                float l = v > gr.strand_offsets[st] ? glm::length(gr.positions[v] - gr.positions[v - 1]) : 0.f;
                len += l;
                rest.push_back(glm::vec4(gr.positions[v], l));
                radius.push_back(gr.radius(v, s.scene.grooms[g].material.radius));
            }
            longest = std::max(longest, len);
        }
        reach_.push_back(longest);
    }
    strands_ = uint32_t(ranges.size());
    longest_strand_ = 0;
    for (auto& r : ranges) longest_strand_ = std::max(longest_strand_, r.y);
    state_ = s.scene.simulation.state;
    if (state_ == SimState::Wavefront) {
        if (const std::string why = wavefront_unsupported(s.gpu); !why.empty()) {
            spdlog::warn("simulation: state wavefront: {}; the lanes' private arrays keep the state instead", why);
            state_ = SimState::Private;
        }
    }
    sdf_image_ = s.scene.simulation.sdf_image;
    vertices_ = uint32_t(rest.size());
    std::vector<glm::vec4> pos(2 * size_t(vertices_)), vel(2 * size_t(vertices_), glm::vec4(0.f));
    // sim_pos.w: the rest length to the previous vertex; sim_vel.w: the vertex's radius. The
    // wavefront reads both with the state and writes `positions` whole (one 16-byte store, not
    // three 4-byte ones; shaders/stages/simulate_wavefront.glsl); the other states read the
    // length from sim_rest and write positions.xyz.
    for (size_t v = 0; v < vertices_; ++v) {
        pos[v] = pos[v + vertices_] = rest[v];
        vel[v].w = vel[v + vertices_].w = radius[v];
    }
    gpu::upload(s.gpu, s.res.create("sim_ranges", std::max<size_t>(ranges.size(), 1) * 8), ranges);
    gpu::upload(s.gpu, s.res.create("sim_rest", std::max<size_t>(rest.size(), 1) * 16), rest);
    gpu::upload(s.gpu, s.res.create("sim_pos", std::max<size_t>(pos.size(), 1) * 16), pos);
    gpu::upload(s.gpu, s.res.create("sim_vel", std::max<size_t>(vel.size(), 1) * 16), vel);
    s.res.create("sim_params", sizeof(shader::SimParamsGpu));

    const SimulationParams& p = s.scene.simulation;
    auto t0 = std::chrono::steady_clock::now();
    if (collision_mesh_ >= 0) {
        const Mesh& head = s.assets.meshes[size_t(collision_mesh_)];
        if (!p.sdf_file.empty()) {
            sdf_ = read_sdf(p.sdf_file);
        } else {
            sdf_ = build_sdf(head, sdf_layout(head.bounds(), p.sdf_resolution), offline_services().sdf_builder);
        }
    } else {
        sdf_.dims = glm::uvec3(2);
        sdf_.values.assign(8, 1.f);
        sdf_.source = "none";
    }
    double sdf_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // One float a voxel, or four with the gradient (the shader's SDF_GRADIENT).
    sdf_gradient_ = p.sdf_gradient;
    std::vector<float> texels = sdf_.values;
    if (sdf_gradient_) {
        const std::vector<glm::vec4> g = sdf_.with_gradient();
        texels.assign(&g[0][0], &g[0][0] + 4 * g.size());
    }
    gpu::Buffer& sdf_buffer = s.res.create("head_sdf", texels.size() * 4);
    gpu::upload(s.gpu, sdf_buffer, texels);
    const VkExtent3D e{sdf_.dims.x, sdf_.dims.y, sdf_.dims.z};
    const bool half = p.sdf_half && sdf_image_;
    if (p.sdf_half && !sdf_image_) spdlog::warn("simulation: sdf_half has no effect without sdf_image (the buffer holds floats)");
    const VkFormat format = sdf_gradient_ ? (half ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT)
                                          : (half ? VK_FORMAT_R16_SFLOAT : VK_FORMAT_R32_SFLOAT);
    const uint32_t texel_bytes = (sdf_gradient_ ? 4 : 1) * (half ? 2 : 4);
    if (sdf_image_) {
        // As the density's image: a device that cannot hold it reads the buffer instead.
        const std::string why = gpu::image3d_unsupported(s.gpu, e, format);
        if (!why.empty()) {
            spdlog::warn("simulation: sdf_image: {}; it reads the SDF buffer instead", why);
            sdf_image_ = false;
        }
    }
    sdf_half_ = sdf_image_ && half;
    if (sdf_image_) {  // a copy in a 3D image, once (the SDF is in head space: it never changes)
        gpu::Buffer& image = s.res.create_image3d("head_sdf_image", e, format, texel_bytes);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = e;
        // 16-bit texels come from a staging buffer of halves (the copy does not convert).
        gpu::Buffer staged{};
        if (half) {
            std::vector<uint16_t> halves(texels.size());
            for (size_t i = 0; i < texels.size(); ++i) halves[i] = uint16_t(glm::packHalf1x16(texels[i]));
            staged = gpu::create_buffer(s.gpu, std::max<size_t>(halves.size() * 2, 4), "head_sdf_halves");
            gpu::upload(s.gpu, staged, halves);
        }
        VkCommandBuffer cmd = gpu::begin_commands(s.gpu);
        gpu::copy_buffer_to_image(cmd, half ? staged : sdf_buffer, image, {region});
        gpu::end_submit_wait(s.gpu, cmd);
        if (half) gpu::destroy_buffer(s.gpu, staged);
    }

    if (p.density_resolution > 0) {
        density_ = std::make_unique<DensityVolume>();
        MethodSetup ms{s.gpu, s.res, s.scene, s.assets, s.setup};
        density_->prepare(ms, p.density_resolution);
    }
    info_ = {{"strands", strands_},
             {"state", kSimStateNames[uint32_t(state_)]},
             {"vertices", vertices_},
             {"substeps", p.substeps},
             {"dt_s", 1.0 / (p.frame_rate * p.substeps)},
             {"damping", p.damping},
             {"air_drag", p.air_drag},
             {"collision", collision_mesh_ >= 0},
             {"sdf", {{"source", sdf_.source},
                      {"dims", {sdf_.dims.x, sdf_.dims.y, sdf_.dims.z}},
                      {"voxel", sdf_.voxel},
                      {"band", sdf_.band},
                      {"seconds", sdf_s},
                      {"bytes", texels.size() * 4},
                      {"gradient", sdf_gradient_},
                      {"image", sdf_image_},
                      {"image_half", sdf_half_}}},
             {"state_bytes", uint64_t(vertices_) * 16 * 4}};
}

std::vector<PassPtr> SimulationEffect::passes(gpu::Context& ctx) {
    std::vector<PassPtr> out;
    SimulateSetup setup;
    setup.strands = strands_;
    setup.writes_positions = !skinning_;
    setup.longest = longest_strand_;
    setup.substeps = scene_->simulation.substeps;
    setup.wavefront_lanes = scene_->simulation.wavefront_lanes;
    setup.state = state_;
    setup.sdf_image = sdf_image_;
    setup.sdf_gradient = sdf_gradient_;
    out.push_back(make_simulate_pass(ctx, setup));
    // The density grid after skinning (world space). If the visibility method prepared its
    // own density volume later (it re-created the buffers), the graph keeps the method's pass
    // and drops this one (shared producers: PassGraph::compile).
    if (density_) out.push_back(density_->make_pass(ctx));
    return out;
}

void SimulationEffect::update_frame(FrameUpdate& f) {
    const SimulationParams& p = f.scene.simulation;
    glm::mat4 joint = collision_mesh_ >= 0 ? head_joint(f.scene.meshes[size_t(collision_mesh_)], f.frame) : glm::mat4(1.f);
    uint32_t commit = 0;
    if (!started_) {
        started_ = true;
        joint_committed_ = joint;
    } else if (f.frame != last_frame_) {
        commit = 1;
        joint_committed_ = joint_last_;
    }
    last_frame_ = f.frame;
    joint_last_ = joint;
    glm::mat4 inv = glm::inverse(joint);
    glm::mat3 to_head = glm::mat3(inv);

    shader::SimParamsGpu prm{};
    prm.frame_change = inv * joint_committed_;
    prm.gravity_dt = glm::vec4(to_head * p.gravity, 1.f / (p.frame_rate * float(p.substeps)));
    glm::vec3 wind = to_head * wind_at(f.scene, f.frame);
    prm.wind = glm::vec4(wind, f.scene.wind ? f.scene.wind->turbulence : 0.f);
    prm.wind_time = glm::vec4(f.scene.wind ? f.scene.wind->frequency : 0.f, f.frame / p.frame_rate, p.damping, p.air_drag);
    prm.sdf_origin_voxel = glm::vec4(sdf_.origin, sdf_.voxel);
    prm.sdf_dims = glm::uvec4(sdf_.dims, collision_mesh_ >= 0 ? 1u : 0u);
    prm.collision = glm::vec4(p.collision_margin, p.collision_margin * (1.f - p.collision_tolerance), float(p.collision_steps), 0.f);
    prm.counts = glm::uvec4(strands_, vertices_, p.substeps, commit);
    // An unmoved head joint (a still head, a repeated frame) changes no vertex: skip the product
    // (the same result for finite values, which x * 1 + y * 0 + z * 0 + 0 returns as x).
    const bool moved = prm.frame_change != glm::mat4(1.f);
    prm.flags = glm::uvec4(skinning_ ? 0u : 1u, moved ? 1u : 0u, p.collision_skip ? 1u : 0u, 0u);
    gpu::upload(*gpu_, res_->get("sim_params"), &prm, sizeof(prm));

    // The hair may swing anywhere within reach of its roots (half its longest strand is a
    // generous envelope in practice); the depth range follows.
    for (size_t slot = 0; slot < f.models.size(); ++slot) {
        Bounds b = model_bounds(f.models[slot]);
        float pad = 0.5f * reach_[f.model_groom[slot]];
        b.lo -= glm::vec3(pad);
        b.hi += glm::vec3(pad);
        set_model_bounds(f.models[slot], b, f.frame_gpu.view, f.scene.camera.near);
    }
    nlohmann::json info = info_;
    info["committed"] = commit == 1;
    f.report["simulation"] = info;
}

}  // namespace strandlab
