// Composition of one hair pixel (the talk, "Composition"), shared by the GPU compositor and
// the CPU one: the three front samples are alpha blended with their own coverages; the
// total alpha comes from the additive coverage through the fitted polynomial; the missing
// alpha is filled with radiance reconstructed from the samples, favouring the farthest.
#ifndef STRANDLAB_COMPOSE_MATH_H
#define STRANDLAB_COMPOSE_MATH_H
#include "shared/gpu_types.h"
#include "coverage_fit.h"
#ifdef __cplusplus
#include <algorithm>
#define SL_FN3 inline
SL_NAMESPACE_BEGIN
using glm::clamp; using glm::max; using glm::min;
#else
#define SL_FN3
#endif

SL_CONST uint ALPHA_QUADRATIC = 2;
SL_CONST uint ALPHA_QUINTIC = 5;

SL_FN3 float coverage_to_alpha(float additive, uint degree) {
    if (degree == ALPHA_QUINTIC) {
        float x = clamp(additive, 0.0f, float(COVERAGE_FIT_QUINTIC_XMAX));
        return clamp(float(COVERAGE_FIT_QUINTIC(x)), 0.0f, 1.0f);
    }
    float x = clamp(additive, 0.0f, float(COVERAGE_FIT_QUADRATIC_XMAX));
    return clamp(float(COVERAGE_FIT_QUADRATIC(x)), 0.0f, 1.0f);
}

// Weight of sample k (0 = nearest) in the reconstruction of the missing fragments.
SL_CONST float FAR_WEIGHT[3] = {1.0f, 2.0f, 4.0f};

// n: samples present (0..3), ordered near to far; cov[k], rad[k]: their coverage and
// radiance; additive: the pixel's additive coverage; background: what lies behind.
// Returns premultiplied hair colour in xyz and total hair alpha in w.
SL_FN3 vec4 compose_pixel(uint n, vec4 cov, vec3 rad0, vec3 rad1, vec3 rad2, float additive, uint degree) {
    vec3 color = vec3(0.0f);
    float transmit = 1.0f;
    vec3 rad[3] = {rad0, rad1, rad2};
    vec3 missing = vec3(0.0f);
    float wsum = 0.0f;
    for (uint k = 0; k < n; ++k) {
        float c = clamp(cov[k], 0.0f, 1.0f);
        color += transmit * c * rad[k];
        transmit *= 1.0f - c;
        float w = FAR_WEIGHT[k] * c;
        missing += w * rad[k];
        wsum += w;
    }
    float front_alpha = 1.0f - transmit;
    // With fewer than three fragments every fragment is in the layers: nothing is missing.
    float alpha = front_alpha;
    if (n == 3u) alpha = max(front_alpha, coverage_to_alpha(additive, degree));
    if (wsum > 0.0f) color += (alpha - front_alpha) * missing / wsum;
    return vec4(color, alpha);
}

// Stochastic sampling of a downscaled model (the talk: "to avoid visible pixelization on
// downscaling we stochastically sample our atlas on final composition", Poisson disk).
// Each screen pixel reads the atlas pixel under its centre moved by one of a fixed set of
// Poisson-disk offsets (minimum distance 4/16, radius 10/16 of a downscaled pixel), chosen
// by a hash of the pixel, so block edges dissolve into noise. Integer arithmetic: the GPU
// and CPU compositors pick the same atlas pixel.
SL_CONST uint POISSON_COUNT = 16;
SL_CONST int POISSON_X[16] = {-1, -5, 6, 5, 2, -3, -8, 2, 10, -9, -7, 7, 1, -4, -3, 2};
SL_CONST int POISSON_Y[16] = {5, 3, -1, 6, 2, -6, -3, -5, 0, 2, 7, -7, -9, -1, 9, 9};

SL_FN3 uint pixel_hash(uint x, uint y) {  // a 32-bit integer mix (lowbias32)
    uint h = x * 0x9E3779B1u ^ (y + 0x7F4A7C15u) * 0x85EBCA77u;
    h ^= h >> 16;
    h *= 0x7FEB352Du;
    h ^= h >> 15;
    h *= 0x846CA68Bu;
    h ^= h >> 16;
    return h;
}

// The model-space pixel that screen pixel `pix` samples, for downscale `shift`; `hi`: the
// largest model-space pixel allowed (the model's rectangle). shift 0 reads the pixel itself.
SL_FN3 uvec2 overflow_sample(uvec2 pix, uint shift, uvec2 lo, uvec2 hi) {
    uvec2 plain = uvec2(pix.x >> shift, pix.y >> shift);
    if (shift == 0u) return plain;
    uint k = pixel_hash(pix.x, pix.y) % POISSON_COUNT;
    // Pixel centre in 1/16 of a model-space pixel, plus the offset.
    int qx = int(((pix.x << 4) + 8u) >> shift) + POISSON_X[k];
    int qy = int(((pix.y << 4) + 8u) >> shift) + POISSON_Y[k];
    if (qx < 0 || qy < 0) return plain;
    uvec2 q = uvec2(uint(qx) >> 4, uint(qy) >> 4);
    if (q.x < lo.x || q.y < lo.y || q.x > hi.x || q.y > hi.y) return plain;
    return q;
}

#ifdef __cplusplus
SL_NAMESPACE_END
#endif
#endif
