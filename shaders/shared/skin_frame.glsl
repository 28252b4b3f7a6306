// GLSL only: a strand root's skinned frame, as the skin pass computes it (stages/skin.comp.glsl)
// and the baked-sh frame pass follows it (methods/baked_sh_frames.comp.glsl). The C++ twin is
// root_frame() in pipeline/core/skin_binding.cpp.
#ifndef STRANDLAB_SKIN_FRAME_GLSL
#define STRANDLAB_SKIN_FRAME_GLSL

float skin_from_snorm(uint b) { return max(float(int(b << 16) >> 16) / 32767.0, -1.0); }

vec3 skin_decode_oct(uint p) {
    vec2 e = vec2(skin_from_snorm(p & 0xFFFFu), skin_from_snorm(p >> 16));
    vec3 v = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    if (v.z < 0.0) v.xy = vec2((1.0 - abs(e.y)) * (e.x >= 0.0 ? 1.0 : -1.0), (1.0 - abs(e.x)) * (e.y >= 0.0 ? 1.0 : -1.0));
    return normalize(v);
}

// Columns: tangent along edge 0-1, bitangent, normal.
mat3 skin_tri_frame(vec3 a, vec3 b, vec3 c) {
    vec3 n = normalize(cross(b - a, c - a));
    vec3 t = normalize(b - a);
    return mat3(t, cross(n, t), n);
}

// The rest frame stored in a root record (uvec4: triangle, bary, normal, tangent), re-orthonormalized.
mat3 skin_stored_frame(uvec4 r) {
    vec3 n = skin_decode_oct(r.z), t = skin_decode_oct(r.w);
    t = normalize(t - n * dot(n, t));
    return mat3(t, cross(n, t), n);
}

// The stored frame turned by its triangle's rotation from rest (a0, b0, c0) to now (a, b, c).
mat3 skin_current_frame(mat3 stored, vec3 a, vec3 b, vec3 c, vec3 a0, vec3 b0, vec3 c0) {
    return skin_tri_frame(a, b, c) * transpose(skin_tri_frame(a0, b0, c0)) * stored;
}

#endif
