#version 460
// baked_sh_frames: the current local frame of every hair vertex for the baked-sh lookup
// (methods/baked_sh_frame.h; the arithmetic is shaders/methods/strand_frame.h, which the
// bake uses for the rest frames). One invocation per strand: the transport is a walk from
// the root. Output `baked_sh_frames`: per vertex a unit quaternion as 4 x snorm16 (2 uint).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/skin_frame.glsl"
#include "methods/strand_frame.h"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint ROOT_SKIN = 0;   // FRAME_ROOT_SKIN: the root frame follows the skinning
layout(constant_id = 1) const uint TRANSPORT = 0;   // FRAME_TRANSPORT: transport along the current segments

layout(std430, binding = 0) readonly buffer BakedShStrands { StrandFrameGpu strands[]; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 2) readonly buffer SkinRoots { uvec4 roots[]; };  // skin_roots, global strand order
layout(std430, binding = 3) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 4) readonly buffer MeshRestPositions { vec4 mesh_rest[]; };
layout(std430, binding = 5) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 6) writeonly buffer BakedShFrames { uvec2 frames[]; };
layout(push_constant) uniform Push { BakedShFramesPush pc; };

uvec2 pack_frame(vec4 q) { return uvec2(packSnorm2x16(q.xy), packSnorm2x16(q.zw)); }

void main() {
    uint s = gl_GlobalInvocationID.x;
    if (s >= pc.strands) return;
    StrandFrameGpu st = strands[s];
    vec4 q = quat_identity();
    if (ROOT_SKIN == 1u) {
        uvec4 r = roots[s];
        uint i0 = mesh_indices[3u * r.x], i1 = mesh_indices[3u * r.x + 1u], i2 = mesh_indices[3u * r.x + 2u];
        mat3 f = skin_current_frame(skin_stored_frame(r), mesh_positions[i0].xyz, mesh_positions[i1].xyz,
                                    mesh_positions[i2].xyz, mesh_rest[i0].xyz, mesh_rest[i1].xyz, mesh_rest[i2].xyz);
        q = quat_from_frame(f);
    }
    uint first = st.range.x, n = st.range.y;
    if (TRANSPORT == 0u) {
        uvec2 packed = pack_frame(q);
        for (uint i = 0u; i < n; ++i) frames[first + i] = packed;
        return;
    }
    vec3 t = quat_rotate(q, st.reference.xyz);
    for (uint i = 0u; i < n; ++i) {
        if (i + 1u < n) q = strand_frame_step(q, t, positions[first + i].xyz, positions[first + i + 1u].xyz);
        frames[first + i] = pack_frame(q);
    }
}
