// Shadow-map lookup with percentage-closer filtering (Reeves et al. 1987): the fraction of
// (2r+1)^2 nearest texels around the receiver whose stored depth is not nearer the light.
// Include after declaring `uint shadow_depth[]` (the maps, shaders/shared/shadow_map.h).
#ifndef STRANDLAB_SHADOW_LOOKUP_GLSL
#define STRANDLAB_SHADOW_LOOKUP_GLSL
#include "shared/shadow_map.h"

float shadow_layer_lit(uint map, uint layer, uint res, int r, vec3 q, float depth_bias) {
    uint base = (map * SHADOW_LAYERS + layer) * res * res;
    ivec2 c = ivec2(floor(q.xy * float(res)));
    float lit = 0.0;
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            ivec2 t = c + ivec2(dx, dy);
            // The map covers every caster: outside it nothing is in the way.
            if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, ivec2(res)))) {
                lit += 1.0;
                continue;
            }
            uint d = shadow_depth[base + uint(t.y) * res + uint(t.x)];
            lit += (d == SHADOW_EMPTY || q.z - depth_bias <= uintBitsToFloat(d)) ? 1.0 : 0.0;
        }
    return lit / float((2 * r + 1) * (2 * r + 1));
}

// Light reaching `pos` (normal `n` on the light's side, cos_theta = dot(n, wi) > 0) through
// map `map`: the meshes' layer, times the hair proxies' layer where the receiver takes it.
// The receiver moves off its surface along n (normal offset, in texels) and its depth gets a
// slope-scaled bias over the PCF footprint, against self-shadowing acne.
float shadow_factor(ShadowMapGpu m, uint map, vec3 pos, vec3 n, float cos_theta, bool receives_hair) {
    vec3 q = (m.light_clip * vec4(pos + n * m.bias.x, 1.0)).xyz;
    int r = int(m.info.y);
    float tan_theta = min(sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / max(cos_theta, 1e-4), 8.0);
    float bias = m.bias.y + float(r + 1) * m.direction.w * tan_theta * m.bias.z;
    float f = shadow_layer_lit(map, 0u, m.info.x, r, q, bias);
    if (receives_hair) f *= shadow_layer_lit(map, 1u, m.info.x, r, q, bias);
    return f;
}
#endif
