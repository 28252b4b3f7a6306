// Light evaluation shared by the shading shaders: direction towards the light and the
// irradiance it delivers perpendicular to that direction.
#ifndef STRANDLAB_LIGHTS_GLSL
#define STRANDLAB_LIGHTS_GLSL

struct LightSample {
    vec3 wi;          // unit vector towards the light
    vec3 irradiance;  // perpendicular irradiance at the point
    float distance;   // to the light (1e30 for directional)
    bool is_environment;
    bool shadows;
};

// One of the uniform environment's directions (pipeline/core/frame_lights.h).
bool is_environment_light(LightGpu l) { return (uint(l.direction_type.w) & LIGHT_ENV_FLAG) != 0u; }

LightSample sample_light(LightGpu l, vec3 p) {
    LightSample s;
    uint type = uint(l.direction_type.w);
    s.is_environment = is_environment_light(l);
    s.shadows = l.radiance_shadows.w > 0.5;
    type &= LIGHT_TYPE_MASK;
    if (type == LIGHT_DIRECTIONAL) {
        s.wi = -l.direction_type.xyz;
        s.irradiance = l.radiance_shadows.xyz;
        s.distance = 1e30;
    } else {
        vec3 d = l.position_cos.xyz - p;
        float d2 = max(dot(d, d), 1e-12);
        s.distance = sqrt(d2);
        s.wi = d / s.distance;
        s.irradiance = l.radiance_shadows.xyz / d2;
        if (type == LIGHT_SPOT && dot(-s.wi, l.direction_type.xyz) < l.position_cos.w) s.irradiance = vec3(0.0);
    }
    return s;
}
#endif
