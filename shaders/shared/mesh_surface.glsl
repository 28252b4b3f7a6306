// The mesh surface seen through a pixel: the camera ray through the pixel centre
// intersected with the visible triangle's plane, with the interpolated (two-sided) normal.
// Shared by mesh_shade and skin_shadows so both shade exactly the same point.
#ifndef STRANDLAB_MESH_SURFACE_GLSL
#define STRANDLAB_MESH_SURFACE_GLSL

struct MeshSurface {
    vec3 pos;
    vec3 normal;
    vec3 dir;  // camera ray direction
};

MeshSurface mesh_surface(mat4 inv_view_proj, vec3 eye, uvec2 screen, uvec2 pix, vec3 p0, vec3 p1, vec3 p2, vec3 n0,
                         vec3 n1, vec3 n2) {
    MeshSurface s;
    vec2 ndc = (vec2(pix) + 0.5) / vec2(screen) * 2.0 - 1.0;
    vec4 far_h = inv_view_proj * vec4(ndc, 1.0, 1.0);
    s.dir = normalize(far_h.xyz / far_h.w - eye);
    vec3 e1 = p1 - p0, e2 = p2 - p0, pv = cross(s.dir, e2);
    float det = dot(e1, pv);
    vec3 tv = eye - p0, qv = cross(tv, e1);
    float b1 = clamp(dot(tv, pv) / det, 0.0, 1.0), b2 = clamp(dot(s.dir, qv) / det, 0.0, 1.0 - b1);
    s.pos = p0 + b1 * e1 + b2 * e2;
    s.normal = normalize((1.0 - b1 - b2) * n0 + b1 * n1 + b2 * n2);
    if (dot(s.normal, s.dir) > 0.0) s.normal = -s.normal;  // two-sided
    return s;
}
#endif
