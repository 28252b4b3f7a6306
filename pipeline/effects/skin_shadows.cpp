#include "pipeline/effects/skin_shadows.h"

#include <cmath>

#include "pipeline/core/error.h"
#include "shared/push_constants.h"

namespace strandlab {

namespace {
class SkinShadowsPass : public Pass {
public:
    SkinShadowsPass(gpu::Context& ctx, const SkinShadowParams& p)
        : Pass(ctx),
          push_{p.start_offset, p.ao_distance},
          prog_(program("skin_shadows", {p.steps, p.ao_directions, p.ao_steps})) {}
    std::string name() const override { return "skin_shadows"; }
    void record(PassContext& pc) override {
        dispatch_named(pc, prog_, push_, gpu::groups_for(pc.setup.resolution.x, 8), gpu::groups_for(pc.setup.resolution.y, 8));
    }

private:
    shader::SkinShadowsPush push_;
    const gpu::Program& prog_;
};
}  // namespace

void SkinShadowsEffect::prepare(EffectSetup& s) {
    const std::string file = s.scene.path.string();
    // The scene parser checked the scene's values (pipeline/core/effect_params.cpp).
    params_ = s.scene.skin_shadows;
    res_ = &s.res;
    // A density volume of our own unless an effect prepared before us built one. Should the
    // method build one afterwards (volume-raymarch, probes), it re-creates the buffers and the
    // graph keeps its pass rather than ours (shared producers: PassGraph::compile).
    if (!s.res.has("density")) {
        own_ = std::make_unique<DensityVolume>();
        MethodSetup ms{s.gpu, s.res, s.scene, s.assets, s.setup};
        own_->prepare(ms, params_.grid_resolution);
    }
    uint64_t pixels = uint64_t(s.setup.resolution.x) * s.setup.resolution.y;
    bytes_ = std::max<uint64_t>(pixels, 1) * skin_shadow_words(s.setup.light_count) * 4;
    s.res.create("skin_shadow", bytes_);
}

std::vector<PassPtr> SkinShadowsEffect::passes(gpu::Context& ctx) {
    std::vector<PassPtr> out;
    if (!res_) return out;
    // Ours, or the simulation's or method's (shared producers: PassGraph::compile).
    if (own_) out.push_back(own_->make_pass(ctx));
    out.push_back(std::make_unique<SkinShadowsPass>(ctx, params_));
    return out;
}

void SkinShadowsEffect::update_frame(FrameUpdate& f) {
    nlohmann::json grid;
    if (owns_grid()) {
        grid = own_->report();
        grid["source"] = "own (no visibility method or effect builds a density volume)";
    } else {
        grid = {{"source", "shared: the density volume the visibility method or simulation builds"}};
    }
    f.report["skin-shadows"] = {
        {"steps", params_.steps},
        {"ao_directions", params_.ao_directions},
        {"ao_steps", params_.ao_steps},
        {"ao_distance", params_.ao_distance},
        {"start_offset_voxels", params_.start_offset},
        {"skin_shadow_bytes", bytes_},
        {"grid", grid},
        {"notes", "per mesh pixel: light transmittance (shadow-casting lights), AO on the shadow-casting "
                  "environment's term; SO stored but unused (Lambertian meshes have no view-dependent term); "
                  "hair only: the head casts no shadow on itself"}};
}

SkinShadowFactors download_skin_shadows(gpu::Context& ctx, Resources& res, const FrameSetup& setup) {
    SkinShadowFactors f;
    f.width = setup.resolution.x;
    f.height = setup.resolution.y;
    f.lights = setup.light_count;
    uint32_t words = skin_shadow_words(f.lights), stride = words - 1;
    auto raw = gpu::download<uint32_t>(ctx, res.get("skin_shadow"));
    size_t pixels = size_t(f.width) * f.height;
    if (raw.size() < pixels * words) fail("internal: skin_shadow holds {} words, {} needed", raw.size(), pixels * words);
    f.light.resize(pixels * f.lights);
    f.ao.resize(pixels);
    f.so.resize(pixels);
    for (size_t i = 0; i < pixels; ++i) {
        const uint32_t* w = &raw[i * words];
        for (uint32_t l = 0; l < f.lights; ++l) f.light[i * f.lights + l] = float((w[l / 4] >> (8 * (l % 4))) & 255u) / 255.f;
        f.ao[i] = float(w[stride] & 0xFFFFu) / 65535.f;
        f.so[i] = float(w[stride] >> 16) / 65535.f;
    }
    return f;
}

Image skin_shadow_debug_image(const SkinShadowFactors& f, uint32_t light) {
    if (light >= f.lights) fail("skin-shadows debug image: light {} of {}", light, f.lights);
    // Three grey panels side by side: the light's factor, AO, SO.
    Image img(int(f.width) * 3, int(f.height), 3);
    for (uint32_t y = 0; y < f.height; ++y)
        for (uint32_t x = 0; x < f.width; ++x) {
            size_t i = size_t(y) * f.width + x;
            float v[3] = {f.light[i * f.lights + light], f.ao[i], f.so[i]};
            for (int panel = 0; panel < 3; ++panel)
                for (int c = 0; c < 3; ++c) img.at(int(x + panel * f.width), int(y), c) = v[panel];
        }
    return img;
}

}  // namespace strandlab
