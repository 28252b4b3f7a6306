// The items of the re-bake grid (count and scatter passes): item i < vertices is the segment
// (i, i+1) when vertex i has a next vertex (a capsule of the larger end radius), else
// nothing; item vertices + t is mesh triangle t. Needs the buffers positions, vertex_flags,
// mesh_positions and mesh_indices declared by the including shader.
#ifndef STRANDLAB_BAKED_REBAKE_ITEMS_GLSL
#define STRANDLAB_BAKED_REBAKE_ITEMS_GLSL

bool rebake_item_box(uint i, uint vertices, uint triangles, out vec3 bmin, out vec3 bmax) {
    bmin = bmax = vec3(0.0);
    if (i < vertices) {
        if ((vertex_flags[i] & VERTEX_HAS_NEXT) == 0u) return false;
        vec4 a = positions[i], b = positions[i + 1u];
        float r = max(a.w, b.w);
        bmin = min(a.xyz, b.xyz) - r;
        bmax = max(a.xyz, b.xyz) + r;
        return true;
    }
    uint t = i - vertices;
    if (t >= triangles) return false;
    vec3 p0 = mesh_positions[mesh_indices[3u * t]].xyz, p1 = mesh_positions[mesh_indices[3u * t + 1u]].xyz,
         p2 = mesh_positions[mesh_indices[3u * t + 2u]].xyz;
    bmin = min(p0, min(p1, p2));
    bmax = max(p0, max(p1, p2));
    return true;
}

uint rebake_item_ref(uint i, uint vertices) { return i < vertices ? i : REBAKE_REF_TRIANGLE | (i - vertices); }

#endif
