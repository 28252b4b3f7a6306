#version 460
// deep-opacity, dom_depth: the meshes (the head) into a depth map per light, one lane per
// triangle, maps in y; hair behind it gets no light. Depth is linear along the light axis
// (perspective-correct interpolation for point and spot lights); a mesh in front of the
// groom's bounds has a negative depth, which the order-preserving keys keep.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "methods/deep_opacity_common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer DomLights { DomLight dom_lights[]; };
layout(std430, binding = 1) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 2) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 3) buffer DomMeshDepth { uint dom_mesh_depth[]; };

void main() {
    uint tri = DOM_ITEM, map = gl_WorkGroupID.y;
    if (tri >= pc.dims.w) return;
    DomLight L = dom_lights[map];
    bool persp = L.origin_kind.w > 0.5;
    vec2 sp[3];
    float zk[3];
    for (int k = 0; k < 3; ++k) {
        DomProj q = dom_project(L, mesh_positions[mesh_indices[3u * tri + uint(k)]].xyz);
        if (!q.valid) return;  // no clipping at the light: triangles behind a point light are dropped
        sp[k] = q.tex;
        zk[k] = persp ? 1.0 / max(q.depth, 1e-6) : q.depth;  // perspective: 1/z is linear on the map
    }
    float area = (sp[1].x - sp[0].x) * (sp[2].y - sp[0].y) - (sp[1].y - sp[0].y) * (sp[2].x - sp[0].x);
    if (abs(area) < 1e-12) return;
    float n = float(pc.dims.x);
    ivec2 lo = ivec2(max(floor(min(sp[0], min(sp[1], sp[2]))), vec2(0.0)));
    ivec2 hi = ivec2(min(ceil(max(sp[0], max(sp[1], sp[2]))), vec2(n - 1.0)));
    uint base = map * pc.dims.x * pc.dims.x;
    for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
            vec2 q = vec2(x, y) + 0.5;
            float w0 = ((sp[2].x - sp[1].x) * (q.y - sp[1].y) - (sp[2].y - sp[1].y) * (q.x - sp[1].x)) / area;
            float w1 = ((sp[0].x - sp[2].x) * (q.y - sp[2].y) - (sp[0].y - sp[2].y) * (q.x - sp[2].x)) / area;
            float w2 = 1.0 - w0 - w1;
            if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
            float z = w0 * zk[0] + w1 * zk[1] + w2 * zk[2];
            if (persp) z = 1.0 / max(z, 1e-12);
            atomicMin(dom_mesh_depth[base + uint(y) * pc.dims.x + uint(x)], dom_depth_key(z));
        }
}
