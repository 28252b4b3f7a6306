#version 460
// skin: strands follow the pre-skinned head triangles (the talk, "skinning"). Each root's
// frame is its stored rest frame (octahedral normal + tangent) rotated by its triangle's
// rotation from rest to now; positions = origin + frame * local. From the simulation, the
// head-space position is first taken into the rest root frame (local = F_rest^T (x - o_rest)).
// C++ twin: pipeline/core/skin_binding.cpp (root_frame, skin_positions).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/skin_frame.glsl"
layout(local_size_x = 256) in;
layout(constant_id = 0) const uint FROM_SIMULATION = 0;

layout(std430, binding = 0) readonly buffer SkinRoots { uvec4 roots[]; };        // per strand: tri, bary, n, t
layout(std430, binding = 1) readonly buffer SkinVertexStrand { uint vertex_strand[]; };
layout(std430, binding = 2) readonly buffer SkinLocal { vec4 local_pos[]; };     // rest, in the root frame
layout(std430, binding = 3) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 4) readonly buffer MeshRestPositions { vec4 mesh_rest[]; };
layout(std430, binding = 5) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 6) readonly buffer SimPos { vec4 sim_pos[]; };
layout(std430, binding = 7) buffer Positions { vec4 positions[]; };
layout(push_constant) uniform Push { SkinPush pc; };

void main() {
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertices) return;
    uvec4 r = roots[vertex_strand[v]];
    uint i0 = mesh_indices[3u * r.x], i1 = mesh_indices[3u * r.x + 1u], i2 = mesh_indices[3u * r.x + 2u];
    vec3 a = mesh_positions[i0].xyz, b = mesh_positions[i1].xyz, c = mesh_positions[i2].xyz;
    vec3 a0 = mesh_rest[i0].xyz, b0 = mesh_rest[i1].xyz, c0 = mesh_rest[i2].xyz;
    mat3 stored = skin_stored_frame(r);
    mat3 frame = skin_current_frame(stored, a, b, c, a0, b0, c0);
    vec2 uv = vec2(float(r.y & 0xFFFFu), float(r.y >> 16)) / 65535.0;
    vec3 origin = a + uv.x * (b - a) + uv.y * (c - a);
    vec3 local;
    if (FROM_SIMULATION == 1u) {
        vec3 origin0 = a0 + uv.x * (b0 - a0) + uv.y * (c0 - a0);
        local = transpose(stored) * (sim_pos[pc.sim_offset + v].xyz - origin0);
    } else {
        local = local_pos[v].xyz;
    }
    positions[v].xyz = origin + frame * local;
}
