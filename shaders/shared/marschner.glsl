// Per-vertex Marschner hair shading (Marschner et al. 2003): three lobes R, TT, TRT, each
// a longitudinal Gaussian M_p times an azimuthal term N_p times an attenuation A_p.
//  - R after Karis 2016 ("Physically Based Hair Shading in Unreal"): N_R = cos(phi/2)/4,
//    A_R = Fresnel at the half angle.
//  - TT and TRT after Tafuri 2019 ("Strand-based Hair Rendering in Frostbite"): attenuation
//    from the fibre's absorption along the refracted path at one representative offset h
//    (h_TT from Karis's fit, h_TRT = sqrt(3)/2), and an azimuthal lobe with azimuthal
//    roughness: a trimmed logistic around the lobe's exit angle (the logistic of Chiang 2016).
// Roughness maps as in Chiang 2016 (beta_m -> longitudinal variance, beta_n -> logistic
// scale), with Marschner's ratios between lobes (beta_TT = beta/2, beta_TRT = 2 beta) and
// shifts (alpha, -alpha/2, -3alpha/2). The result S satisfies L_o = S * E * cos(theta_i)
// for a light of perpendicular irradiance E.
#ifndef STRANDLAB_MARSCHNER_GLSL
#define STRANDLAB_MARSCHNER_GLSL

float fresnel_dielectric(float eta, float cos_i) {
    cos_i = clamp(cos_i, 0.0, 1.0);
    float sin_t2 = (1.0 - cos_i * cos_i) / (eta * eta);
    if (sin_t2 >= 1.0) return 1.0;
    float cos_t = sqrt(1.0 - sin_t2);
    float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    float rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

float gaussian(float sigma, float x) { return exp(-x * x / (2.0 * sigma * sigma)) / (sqrt(2.0 * PI) * sigma); }

float logistic(float x, float s) {
    x = abs(x);
    float e = exp(-x / s);
    return e / (s * sq(1.0 + e));
}
float logistic_cdf(float x, float s) { return 1.0 / (1.0 + exp(-x / s)); }
// Logistic in phi trimmed to [-pi, pi] (normalized there).
float trimmed_logistic(float x, float s) {
    x = mod(x + PI, 2.0 * PI) - PI;
    return logistic(x, s) / (logistic_cdf(PI, s) - logistic_cdf(-PI, s));
}

struct HairShadingParams {
    float sigma_long;  // longitudinal standard deviation of R (radians)
    float s_azimuth;   // logistic scale for TT/TRT
    float alpha;       // cuticle tilt (radians)
    float eta;
    vec3 sigma_a;
    vec3 lobe_scale;
};

HairShadingParams hair_params(vec4 material0, vec4 material1, vec4 lobe_scale) {
    HairShadingParams p;
    float bm = clamp(material0.y, 0.01, 1.0), bn = clamp(material0.z, 0.01, 1.0);
    float b2 = bm * bm, b4 = b2 * b2, b20 = b4 * b4 * b4 * b4 * b4;
    p.sigma_long = 0.726 * bm + 0.812 * b2 + 3.7 * b20;  // sqrt of Chiang's variance
    float n2 = bn * bn, n22 = pow(bn, 22.0);
    p.s_azimuth = sqrt(PI / 8.0) * (0.265 * bn + 1.194 * n2 + 5.372 * n22);
    p.alpha = material0.w;
    p.eta = material1.w;
    p.sigma_a = material1.xyz;
    p.lobe_scale = lobe_scale.xyz;
    return p;
}

// t: unit tangent; wo: towards the viewer; wi: towards the light.
vec3 hair_shading(HairShadingParams p, vec3 t, vec3 wo, vec3 wi) {
    float sin_i = clamp(dot(wi, t), -1.0, 1.0), sin_o = clamp(dot(wo, t), -1.0, 1.0);
    float theta_i = asin(sin_i), theta_o = asin(sin_o);
    float cos_d = max(cos(0.5 * (theta_i - theta_o)), 1e-3);
    vec3 ip = wi - t * sin_i, op = wo - t * sin_o;
    float cos_phi = clamp(dot(ip, op) * inversesqrt(max(dot(ip, ip) * dot(op, op), 1e-12)), -1.0, 1.0);
    float phi = acos(cos_phi);
    float cos_half_phi = sqrt(clamp(0.5 + 0.5 * cos_phi, 0.0, 1.0));
    float theta_h = 0.5 * (theta_i + theta_o);
    // Modified index for the refracted path inside the fibre (Bravais).
    float eta_p = sqrt(max(p.eta * p.eta - sin_o * sin_o, 1e-6)) / max(sqrt(1.0 - sin_o * sin_o), 1e-3);
    float cos_theta_t = sqrt(max(1.0 - sq(sin_o / p.eta), 1e-6));

    // R
    float m_r = gaussian(p.sigma_long, theta_h - p.alpha);
    float n_r = 0.25 * cos_half_phi;
    float a_r = fresnel_dielectric(p.eta, sqrt(clamp(0.5 + 0.5 * dot(wi, wo), 0.0, 1.0)));
    vec3 s = vec3(p.lobe_scale.x * m_r * n_r * a_r);

    // TT: h from Karis's fit of the transmitted offset.
    float h_tt = clamp(cos_half_phi * (1.0 + (0.6 - 0.8 * cos_phi) / eta_p), -0.999, 0.999);
    float gt_tt = asin(clamp(h_tt / eta_p, -1.0, 1.0)), go_tt = asin(h_tt);
    float f_tt = fresnel_dielectric(p.eta, cos_d * sqrt(1.0 - h_tt * h_tt));
    vec3 t_tt = exp(-p.sigma_a * 2.0 * cos(gt_tt) / cos_theta_t);
    float m_tt = gaussian(0.5 * p.sigma_long, theta_h + 0.5 * p.alpha);
    float phi_tt = 2.0 * gt_tt - 2.0 * go_tt + PI;
    float n_tt = trimmed_logistic(phi - phi_tt, p.s_azimuth);
    s += p.lobe_scale.y * m_tt * n_tt * sq(1.0 - f_tt) * t_tt;

    // TRT at h = sqrt(3)/2.
    const float h_trt = 0.8660254;
    float gt_trt = asin(h_trt / eta_p), go_trt = asin(h_trt);
    float f_trt = fresnel_dielectric(p.eta, cos_d * 0.5);
    vec3 t_trt = exp(-p.sigma_a * 2.0 * cos(gt_trt) / cos_theta_t);
    float m_trt = gaussian(2.0 * p.sigma_long, theta_h + 1.5 * p.alpha);
    float phi_trt = 4.0 * gt_trt - 2.0 * go_trt + 2.0 * PI;
    float n_trt = trimmed_logistic(phi - phi_trt, p.s_azimuth);
    s += p.lobe_scale.z * m_trt * n_trt * sq(1.0 - f_trt) * f_trt * t_trt * t_trt;

    return s / (cos_d * cos_d);
}
#endif
