// The spherical bases of the `probes` method (methods/probes.h), shared by its shaders and
// C++ (the tests project and reconstruct with exactly this code):
//  - ray directions: a spherical Fibonacci set of n points (stratified, equal areas) turned
//    by a per-probe random rotation (Shoemake's uniform quaternion from a hash of the probe
//    and the seed), so neighbouring probes do not alias; the same every frame;
//  - bases: "sh2" (real SH l <= 1, 4 coefficients), "sh3" (l <= 2, 9; the polynomials of
//    baked_sh_visibility.comp.glsl), "sg" (a constant plus 8 spherical Gaussians
//    exp(lambda (mu.w - 1)) with axes mu on a Fibonacci sphere, 9 coefficients);
//  - projection: the continuous L2 fit c = G^-1 b, b_i = integral of B_i V, with b_i
//    estimated by the rays with the mean visibility as control variate:
//    b_i = m I_i + 4 pi / n * sum_j B_i(w_j) (V_j - m), I_i = integral of B_i, m = mean V_j.
//    A constant visibility is reproduced exactly; SH is orthonormal (G = identity), the SG
//    Gram matrix is analytic (methods/probes.cpp).
#ifndef STRANDLAB_PROBES_BASIS_H
#define STRANDLAB_PROBES_BASIS_H
#include "shared/prelude.h"
#ifdef __cplusplus
#include <cmath>
#define SL_FN5 inline
#define PROBES_OUT
SL_NAMESPACE_BEGIN
using glm::clamp; using glm::cross; using glm::dot; using glm::normalize;
using std::cos; using std::exp; using std::sin; using std::sqrt;
#else
#define SL_FN5
#define PROBES_OUT out
#endif

SL_CONST uint PROBES_SH2 = 0;
SL_CONST uint PROBES_SH3 = 1;
SL_CONST uint PROBES_SG = 2;
SL_CONST uint PROBES_MAX_COEFFS = 9;
SL_CONST uint PROBES_SG_LOBES = 8;
SL_CONST float PROBES_PI = 3.14159265358979f;
SL_CONST uint PROBES_TRACE_GROUP = 64;  // probes_trace's lanes a group (its indirect dispatch: probes_list)
// The listed trace's indirect dispatch: rows of this many groups (every Vulkan device
// dispatches 65535 along x and y), as many rows as it needs (probes_list.comp.glsl).
SL_CONST uint PROBES_LIST_ROW = 65535;

SL_FN5 uint probes_coeff_count(uint basis) { return basis == PROBES_SH2 ? 4u : 9u; }

SL_FN5 uint probes_hash(uint x) {  // lowbias32 integer mix
    x ^= x >> 16;
    x *= 0x7FEB352Du;
    x ^= x >> 15;
    x *= 0x846CA68Bu;
    x ^= x >> 16;
    return x;
}

SL_FN5 float probes_unit(uint h) { return float(h >> 8) * (1.0f / 16777216.0f); }  // [0, 1)

// Point i of a spherical Fibonacci set of n points (z strata of equal area, golden angle).
SL_FN5 vec3 probes_fibonacci(uint i, uint n) {
    float z = 1.0f - (2.0f * float(i) + 1.0f) / float(n);
    float r = sqrt(clamp(1.0f - z * z, 0.0f, 1.0f));
    float phi = 2.39996322972865f * float(i);  // pi (3 - sqrt 5)
    return vec3(r * cos(phi), r * sin(phi), z);
}

// A uniformly distributed random rotation (Shoemake 1992) for probe `probe` and `seed`.
SL_FN5 vec4 probes_rotation(uint probe, uint seed) {
    uint h = probes_hash(probe ^ probes_hash(seed + 0x9E3779B9u));
    float u1 = probes_unit(h), u2 = probes_unit(probes_hash(h + 1u)), u3 = probes_unit(probes_hash(h + 2u));
    float a = sqrt(1.0f - u1), b = sqrt(u1);
    return vec4(a * sin(2.0f * PROBES_PI * u2), a * cos(2.0f * PROBES_PI * u2), b * sin(2.0f * PROBES_PI * u3),
                b * cos(2.0f * PROBES_PI * u3));
}

SL_FN5 vec3 probes_rotate(vec4 q, vec3 v) {  // q = (x, y, z, w), unit
    vec3 u = vec3(q.x, q.y, q.z);
    vec3 t = 2.0f * cross(u, v);
    return v + q.w * t + cross(u, t);
}

// Direction of ray j of n of a probe.
SL_FN5 vec3 probes_ray_direction(vec4 rotation, uint j, uint n) {
    return normalize(probes_rotate(rotation, probes_fibonacci(j, n)));
}

// The basis functions at unit direction d; unused entries are 0.
SL_FN5 void probes_basis_eval(uint basis, float sharpness, vec3 d, PROBES_OUT float b[9]) {
    for (uint i = 0u; i < PROBES_MAX_COEFFS; ++i) b[i] = 0.0f;
    if (basis == PROBES_SG) {
        b[0] = 1.0f;
        for (uint k = 0u; k < PROBES_SG_LOBES; ++k)
            b[k + 1u] = exp(sharpness * (dot(probes_fibonacci(k, PROBES_SG_LOBES), d) - 1.0f));
        return;
    }
    b[0] = 0.282094792f;
    b[1] = 0.488602512f * d.y;
    b[2] = 0.488602512f * d.z;
    b[3] = 0.488602512f * d.x;
    if (basis == PROBES_SH3) {
        b[4] = 1.092548431f * d.x * d.y;
        b[5] = 1.092548431f * d.y * d.z;
        b[6] = 0.315391565f * (3.0f * d.z * d.z - 1.0f);
        b[7] = 1.092548431f * d.x * d.z;
        b[8] = 0.546274215f * (d.x * d.x - d.y * d.y);
    }
}

// Integral of basis function i over the sphere.
SL_FN5 float probes_basis_integral(uint basis, float sharpness, uint i) {
    if (basis != PROBES_SG) return i == 0u ? 3.544907702f : 0.0f;  // sqrt(4 pi) * Y_0
    if (i == 0u) return 4.0f * PROBES_PI;
    return 2.0f * PROBES_PI * (1.0f - exp(-2.0f * sharpness)) / sharpness;
}

// b of the projection from the sums over n rays: S_i = sum B_i(w_j) V_j, Q_i = sum B_i(w_j),
// M = sum V_j (see the top of the file). The SG coefficients are then G^-1 b.
SL_FN5 void probes_projection(uint basis, float sharpness, float S[9], float Q[9], float M, uint n,
                              PROBES_OUT float b[9]) {
    float m = M / float(n), w = 4.0f * PROBES_PI / float(n);
    for (uint i = 0u; i < PROBES_MAX_COEFFS; ++i)
        b[i] = m * probes_basis_integral(basis, sharpness, i) + w * (S[i] - m * Q[i]);
}

// Visibility in direction d from coefficients c, clamped to [0, 1] (SH and SG ring).
SL_FN5 float probes_evaluate(uint basis, float sharpness, float c[9], vec3 d) {
    float b[9];
    probes_basis_eval(basis, sharpness, d, b);
    float v = 0.0f;
    for (uint i = 0u; i < PROBES_MAX_COEFFS; ++i) v += c[i] * b[i];
    return clamp(v, 0.0f, 1.0f);
}

#ifdef __cplusplus
SL_NAMESPACE_END
#endif
#endif
