#include "methods/baked_sh_frame.h"

#include "pipeline/core/error.h"

namespace strandlab {

using namespace shader;

BakedShFrame parse_baked_sh_frame(const std::string& name) {
    if (name == "world") return BakedShFrame::World;
    if (name == "strand") return BakedShFrame::Strand;
    if (name == "root") return BakedShFrame::Root;
    fail("method 'baked-sh': parameter 'frame' = '{}' must be \"world\", \"strand\" or \"root\"", name);
}

const char* baked_sh_frame_name(BakedShFrame f) {
    return f == BakedShFrame::World ? "world" : f == BakedShFrame::Strand ? "strand" : "root";
}

uint32_t baked_sh_frame_flags(const Scene& scene, BakedShFrame frame) {
    if (frame == BakedShFrame::World) return 0;
    uint32_t flags = 0;
    const FrameTraits t = scene.traits();
    if (t.roots_skinned) flags |= FRAME_ROOT_SKIN;
    if (frame == BakedShFrame::Strand && t.hair_simulated) flags |= FRAME_TRANSPORT;
    return flags;
}

std::string baked_sh_frame_description(uint32_t flags) {
    switch (flags) {
        case 0: return "world";
        case FRAME_ROOT_SKIN: return "strand (root)";
        case FRAME_TRANSPORT: return "strand (transport)";
        case FRAME_ALL: return "strand (root + transport)";
        default: return fmt::format("unknown frame flags {}", flags);
    }
}

StrandFrameTable strand_frame_table(const Scene& scene, const SceneAssets& assets, uint32_t flags) {
    StrandFrameTable t;
    t.flags = flags;
    const bool skinned = flags & FRAME_ROOT_SKIN;
    uint32_t base = 0;
    for (size_t g = 0; g < assets.grooms.size(); ++g) {
        const Groom& gr = assets.grooms[g];
        int mesh = -1;
        SkinBinding binding;
        if (skinned) {
            // The skinning effect's binding (skinning.cpp), so the GPU's skin_roots are these records.
            const std::string& attach = g < scene.grooms.size() ? scene.grooms[g].attach_to : std::string();
            for (size_t i = 0; i < scene.meshes.size(); ++i)
                if (scene.meshes[i].name == attach) mesh = int(i);
            if (mesh < 0 || size_t(mesh) >= assets.meshes.size())
                fail_file(scene.path.string(), "baked-sh frame 'strand' under skinning: grooms[{}] ('{}') has no attach_to "
                                               "mesh to take its root frames from", g, gr.name);
            binding = bind_groom(gr, assets.meshes[size_t(mesh)]);
        }
        for (size_t s = 0; s < gr.strand_count(); ++s) {
            const uint32_t first = gr.strand_offsets[s], n = gr.strand_size(s);
            vec4 q = quat_identity();
            if (skinned) {
                const RootBinding& r = binding.lods[0].roots[s];
                const Mesh& m = assets.meshes[size_t(mesh)];
                q = quat_from_frame(root_frame(r, m, m.positions).frame);
                t.roots.push_back(r);
                t.root_mesh.push_back(uint32_t(mesh));
            }
            // The transport starts from the rest first segment, so at rest segment 0 has the root frame.
            vec3 a = skinned ? quat_rotate(q, vec3(0.f, 0.f, 1.f)) : vec3(0.f, 0.f, 1.f);  // fallback: the root normal
            if (n >= 2) {
                const vec3 d = gr.positions[first + 1] - gr.positions[first];
                if (length(d) > 1e-9f) a = normalize(d);
            }
            const vec3 ref = quat_rotate_inverse(q, a);
            StrandFrameGpu sf;
            sf.range = uvec4(base + first, n, 0u, 0u);
            sf.reference = vec4(ref, 0.f);
            t.strands.push_back(sf);
            t.root_rest.push_back(q);
        }
        base += uint32_t(gr.vertex_count());
    }
    return t;
}

std::vector<glm::vec4> strand_vertex_frames(const StrandFrameTable& table, const std::vector<glm::vec4>& roots,
                                            const std::vector<glm::vec3>& positions) {
    if (roots.size() != table.strands.size())
        fail("strand_vertex_frames: {} root frames for {} strands", roots.size(), table.strands.size());
    std::vector<vec4> out(positions.size(), quat_identity());
    for (size_t s = 0; s < table.strands.size(); ++s) {
        const uint32_t first = table.strands[s].range.x, n = table.strands[s].range.y;
        if (size_t(first) + n > positions.size())
            fail("strand_vertex_frames: strand {} ends at vertex {}, {} positions", s, first + n, positions.size());
        vec4 q = roots[s];
        if (!(table.flags & FRAME_TRANSPORT)) {
            for (uint32_t i = 0; i < n; ++i) out[first + i] = q;
            continue;
        }
        // As baked_sh_frames.comp.glsl does.
        vec3 t = quat_rotate(q, vec3(table.strands[s].reference));
        for (uint32_t i = 0; i < n; ++i) {
            if (i + 1 < n) q = strand_frame_step(q, t, positions[first + i], positions[first + i + 1]);
            out[first + i] = q;
        }
    }
    return out;
}

std::vector<glm::vec4> strand_rest_frames(const StrandFrameTable& table, const SceneAssets& assets) {
    std::vector<glm::vec3> pos;
    for (const Groom& g : assets.grooms) pos.insert(pos.end(), g.positions.begin(), g.positions.end());
    return strand_vertex_frames(table, table.root_rest, pos);
}

std::vector<glm::vec4> strand_current_roots(const StrandFrameTable& table, const SceneAssets& assets,
                                            const std::vector<std::vector<glm::vec3>>& mesh_positions) {
    if (!(table.flags & FRAME_ROOT_SKIN)) return std::vector<vec4>(table.strands.size(), quat_identity());
    std::vector<vec4> out;
    for (size_t s = 0; s < table.roots.size(); ++s) {
        const uint32_t m = table.root_mesh[s];
        if (m >= mesh_positions.size() || mesh_positions[m].size() != assets.meshes[m].positions.size())
            fail("strand_current_roots: no current positions for mesh {}", m);
        out.push_back(quat_from_frame(root_frame(table.roots[s], assets.meshes[m], mesh_positions[m]).frame));
    }
    return out;
}

}  // namespace strandlab
