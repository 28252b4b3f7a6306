#include "pipeline/effects/skinning.h"

#include <chrono>

#include "pipeline/core/animation.h"
#include "pipeline/core/error.h"
#include "pipeline/effects/model_bounds.h"

namespace strandlab {

void SkinningEffect::prepare(EffectSetup& s) {
    gpu_ = &s.gpu;
    res_ = &s.res;
    assets_ = &s.assets;
    from_simulation_ = s.scene.traits().hair_simulated;
    auto t0 = std::chrono::steady_clock::now();
    // Global layouts, as the renderer uploads them: vertices groom after groom; mesh
    // vertices and triangles mesh after mesh.
    std::vector<uint32_t> mesh_vertex_base, mesh_triangle_base;
    std::vector<glm::vec4> rest;
    uint32_t tris = 0;
    for (const Mesh& m : s.assets.meshes) {
        mesh_vertex_base.push_back(uint32_t(rest.size()));
        mesh_triangle_base.push_back(tris);
        tris += uint32_t(m.triangle_count());
        for (auto& p : m.positions) rest.push_back(glm::vec4(p, 1.f));
    }
    std::vector<glm::uvec4> roots;
    std::vector<uint32_t> vertex_strand;
    std::vector<glm::vec4> local;
    for (size_t g = 0; g < s.assets.grooms.size(); ++g) {
        const GroomDesc& d = s.scene.grooms[g];
        int mesh = -1;
        for (size_t i = 0; i < s.scene.meshes.size(); ++i)
            if (s.scene.meshes[i].name == d.attach_to) mesh = int(i);
        if (mesh < 0)
            fail_file(s.scene.path.string(), "skinning: grooms[{}] ('{}') has no attach_to mesh to bind its roots to", g,
                      d.name);
        const Groom& gr = s.assets.grooms[g];
        SkinBinding b = bind_groom(gr, s.assets.meshes[size_t(mesh)]);
        const SkinLod& lod = b.lods[0];  // the runtime's meshes have one LOD
        for (size_t st = 0; st < gr.strand_count(); ++st) {
            const RootBinding& r = lod.roots[st];
            uint32_t global_strand = uint32_t(roots.size());
            roots.push_back({r.triangle + mesh_triangle_base[size_t(mesh)], r.bary, r.normal, r.tangent});
            for (uint32_t v = gr.strand_offsets[st]; v < gr.strand_offsets[st + 1]; ++v) {
                vertex_strand.push_back(global_strand);
                local.push_back(glm::vec4(lod.local[v], 0.f));
            }
        }
        bindings_.push_back(std::move(b));
        groom_mesh_.push_back(mesh);
    }
    double bind_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    vertices_ = uint32_t(local.size());
    gpu::upload(s.gpu, s.res.create("skin_roots", std::max<size_t>(roots.size(), 1) * 16), roots);
    gpu::upload(s.gpu, s.res.create("skin_vertex_strand", std::max<size_t>(vertex_strand.size(), 1) * 4), vertex_strand);
    gpu::upload(s.gpu, s.res.create("skin_local", std::max<size_t>(local.size(), 1) * 16), local);
    gpu::upload(s.gpu, s.res.create("mesh_rest_positions", std::max<size_t>(rest.size(), 1) * 16), rest);
    info_ = {{"roots", roots.size()},
             {"bytes_per_root", sizeof(RootBinding)},
             {"lods", 1},
             {"bind_s", bind_s},
             {"from_simulation", from_simulation_},
             {"notes", "root record: triangle, 2 x unorm16 barycentrics, octahedral normal and tangent (2 x snorm16 "
                       "each); stored per mesh LOD (these meshes have one)"}};
}

std::vector<PassPtr> SkinningEffect::passes(gpu::Context& ctx) {
    std::vector<PassPtr> out;
    out.push_back(make_skin_pass(ctx, vertices_, from_simulation_));
    return out;
}

void SkinningEffect::update_frame(FrameUpdate& f) {
    // The pre-skinned head: every animated mesh deformed on the CPU and uploaded.
    bool animated = false;
    for (auto& m : f.scene.meshes) animated |= m.animation.has_value();
    if (animated) {
        std::vector<glm::vec4> pos, nrm;
        for (size_t i = 0; i < assets_->meshes.size(); ++i) {
            std::vector<glm::vec3> n;
            auto p = animate_mesh(f.scene.meshes[i], assets_->meshes[i], f.frame, &n);
            for (size_t v = 0; v < p.size(); ++v) {
                pos.push_back(glm::vec4(p[v], 1.f));
                nrm.push_back(glm::vec4(n[v], 0.f));
            }
        }
        gpu::upload(*gpu_, res_->get("mesh_positions"), pos);
        gpu::upload(*gpu_, res_->get("mesh_normals"), nrm);
    }
    // Hair bounds follow the head joint (the neck bend moves roots by less than that).
    nlohmann::json joints = nlohmann::json::object();
    for (size_t slot = 0; slot < f.models.size(); ++slot) {
        const MeshDesc& m = f.scene.meshes[size_t(groom_mesh_[f.model_groom[slot]])];
        if (!m.animation) continue;
        glm::mat4 j = head_joint(m, f.frame);
        set_model_bounds(f.models[slot], transform_bounds(model_bounds(f.models[slot]), j), f.frame_gpu.view,
                         f.scene.camera.near);
        glm::vec3 r = m.animation->rotate_deg.at(f.frame);
        joints[m.name] = {r.x, r.y, r.z};
    }
    nlohmann::json info = info_;
    info["joint_rotate_deg"] = joints;
    f.report["skinning"] = info;
}

}  // namespace strandlab
