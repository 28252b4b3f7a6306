#include "methods/baked_sh.h"

#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "pipeline/core/error.h"

namespace strandlab {

namespace {

BakedShBaker& baker() {
    static BakedShBaker b;
    return b;
}

struct Push {
    uint32_t model, order;
};

class BakedShVisibilityPass : public Pass {
public:
    BakedShVisibilityPass(gpu::Context& ctx, uint32_t order)
        : ctx_(ctx), order_(order), prog_(gpu::create_program(ctx, "baked_sh_visibility")) {}
    ~BakedShVisibilityPass() override { gpu::destroy_program(ctx_, prog_); }
    std::string name() const override { return "baked_sh_visibility"; }
    std::vector<std::string> inputs() const override { return {"frame", "models", "positions", "baked_sh"}; }
    std::vector<std::string> outputs() const override { return {"light_visibility"}; }
    void record(PassContext& pc) override {
        auto& r = pc.res;
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            gpu::dispatch_push(ctx_, pc.cmd, prog_,
                               {&r.get("frame"), &r.get("models"), &r.get("positions"), &r.get("baked_sh"),
                                &r.get("light_visibility")},
                               Push{m, order_}, gpu::groups_for(pc.setup.models[m].vertex_count, prog_.local_size[0]));
    }

private:
    gpu::Context& ctx_;
    uint32_t order_;
    gpu::Program prog_;
};

}  // namespace

void set_baked_sh_baker(BakedShBaker b) { baker() = std::move(b); }
bool has_baked_sh_baker() { return bool(baker()); }

BakedShSettings baked_sh_settings(const nlohmann::json& p) {
    BakedShSettings s;
    auto integer = [&](const char* key, int64_t lo, int64_t hi) {
        int64_t v = p.at(key).get<int64_t>();
        if (v < lo || v > hi) fail("method 'baked-sh': parameter '{}' = {} must be in [{}, {}]", key, v, lo, hi);
        return v;
    };
    auto real = [&](const char* key, float lo, float hi) {
        float v = p.at(key).get<float>();
        if (!std::isfinite(v) || v < lo || v > hi)
            fail("method 'baked-sh': parameter '{}' = {} must be in [{}, {}]", key, v, lo, hi);
        return v;
    };
    s.rays = uint32_t(integer("rays", 1, 1 << 16));
    s.order = uint32_t(integer("order", 1, kBakedShMaxOrder));
    s.miss_bias = real("miss_bias", 0.f, 1e4f);
    s.mesh_crossings = real("mesh_crossings", 0.f, 1e4f);
    s.seed = uint64_t(integer("seed", 0, INT64_MAX));
    return s;
}

std::vector<MethodParam> BakedShMethod::parameters() const {
    return {
        {"file", "", "baked file from `strandlab bake`; empty: bake in-process (full binary only)"},
        {"rays", 64, "stratified rays per vertex (bake)"},
        {"order", 2, "SH order: 1 = 1 coefficient, 2 = 4 (L0+L1), 3 = 9 (bake)"},
        {"miss_bias", 6.0, "a ray that hits nothing stores -miss_bias crossings: less overshadowing at glancing "
                           "angles, backlit glow kept (bake; 6 minimised the transmittance error on the training scenes)"},
        {"mesh_crossings", 8.0, "crossings a head-mesh hit counts: large, so t^n ~ 0 (bake)"},
        {"seed", 1, "seed of the per-vertex ray directions (bake)"},
    };
}

void BakedShMethod::prepare(MethodSetup& ms) {
    const BakedShSettings s = baked_sh_settings(params_);
    const std::string file = params_.at("file").get<std::string>();
    auto t0 = std::chrono::steady_clock::now();
    if (file.empty()) {
        if (!has_baked_sh_baker())
            fail("method 'baked-sh': no baked file given and this binary cannot bake (strandlab-rt has no Embree); run "
                 "`strandlab bake SCENE --method baked-sh --out FILE` and render with --set file=FILE");
        baked_ = baker()(ms.scene, ms.assets, s);
        source_ = "in-process bake";
    } else {
        baked_ = read_baked_sh(file);
        check_baked_sh(baked_, ms.scene, ms.assets, file);
        source_ = file;
        if (baked_.rays != s.rays || baked_.order != s.order || baked_.miss_bias != s.miss_bias ||
            baked_.mesh_crossings != s.mesh_crossings || baked_.seed != s.seed)
            spdlog::info("{}: using the file's bake settings (rays {}, order {}, miss_bias {}, mesh_crossings {}, seed "
                         "{}); the rays/order/miss_bias/mesh_crossings/seed parameters only apply to a bake",
                         file, baked_.rays, baked_.order, baked_.miss_bias, baked_.mesh_crossings, baked_.seed);
    }
    offline_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const uint64_t vertices = baked_.vertex_count();
    if (vertices != [&] { uint64_t n = 0; for (auto& m : ms.setup.models) n += m.vertex_count; return n; }())
        fail("method 'baked-sh': {} baked vertices, the frame has a different count", vertices);

    std::vector<uint16_t> half = baked_.coeffs;
    if (half.size() % 2) half.push_back(0);
    if (half.empty()) half.assign(2, 0);
    sh_bytes_ = half.size() * sizeof(uint16_t);
    gpu::upload(ms.gpu, ms.res.create("baked_sh", sh_bytes_), half);
    visibility_bytes_ = std::max<uint64_t>(vertices * ms.setup.visibility_stride * 4, 4);
    ms.res.create("light_visibility", visibility_bytes_);
}

std::vector<PassPtr> BakedShMethod::passes(gpu::Context& ctx) {
    std::vector<PassPtr> p;
    p.push_back(std::make_unique<BakedShVisibilityPass>(ctx, baked_.order));
    return p;
}

nlohmann::json BakedShMethod::report() const {
    return {{"offline_s", offline_s_},
            {"source", source_},
            {"bake_s", baked_.bake_s},
            {"baked", {{"rays", baked_.rays}, {"order", baked_.order}, {"miss_bias", baked_.miss_bias},
                       {"mesh_crossings", baked_.mesh_crossings}, {"seed", baked_.seed},
                       {"scene_hash", baked_.scene_hash}}},
            {"memory_bytes", sh_bytes_ + visibility_bytes_},
            {"bytes_per_vertex", baked_.bytes_per_vertex()},
            {"notes", "static scenes: directions are world (rest) space; baked on the unreduced groom (LOD keeps the "
                      "removed strands' shadows)"}};
}

}  // namespace strandlab
