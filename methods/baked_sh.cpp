#include "methods/baked_sh.h"

#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "methods/baked_sh_rebake.h"
#include "methods/offline_services.h"
#include "pipeline/core/error.h"
#include "pipeline/stages/vertex_list.h"
#include "shared/push_constants.h"

namespace strandlab {

namespace {

// The current frame of every vertex (shaders/methods/baked_sh_frames.comp.glsl), one
// invocation per strand, from the current `positions` and, with FRAME_ROOT_SKIN, the
// skinning's root records and head triangles.
class BakedShFramesPass : public Pass {
public:
    BakedShFramesPass(gpu::Context& ctx, uint32_t flags, uint32_t strands)
        : Pass(ctx),
          skinned_(flags & shader::FRAME_ROOT_SKIN),
          strands_(strands),
          prog_(program("baked_sh_frames", {skinned_ ? 1u : 0u, (flags & shader::FRAME_TRANSPORT) ? 1u : 0u},
                        // Without skinning the roots are not read.
                        skinned_ ? std::vector<std::string>{}
                                 : std::vector<std::string>{"skin_roots", "mesh_positions", "mesh_rest_positions",
                                                            "mesh_indices"})) {}
    std::string name() const override { return "baked_sh_frames"; }
    void record(PassContext& pc) override {
        dispatch_named(pc, prog_, shader::BakedShFramesPush{strands_}, gpu::groups_for(strands_, prog_.local_size[0]));
    }

private:
    bool skinned_;
    uint32_t strands_;
    const gpu::Program& prog_;
};

class BakedShVisibilityPass : public Pass {
public:
    // The basis is a specialization constant (one branch compiled); its size and sharpness
    // are push constants. Zonal reads `vertex_flags` for the current tangent.
    BakedShVisibilityPass(gpu::Context& ctx, const BakedSh& b, bool local_frame)
        : Pass(ctx),
          size_(b.basis_size()),
          sharpness_(b.sharpness),
          prog_(program("baked_sh_visibility", {local_frame ? 1u : 0u, b.basis}, unused(local_frame, b.basis))) {}
    std::string name() const override { return "baked_sh_visibility"; }
    void record(PassContext& pc) override {
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            dispatch_listed(pc, prog_, shader::BakedShVisibilityPush{m, size_, sharpness_}, m);
    }

private:
    // The frames are read only in the strand's frame, the tangents (vertex_flags) only by the zonal basis.
    static std::vector<std::string> unused(bool local_frame, uint32_t basis) {
        std::vector<std::string> out;
        if (!local_frame) out.push_back("baked_sh_frames");
        if (basis != shader::BAKED_BASIS_ZONAL) out.push_back("vertex_flags");
        return out;
    }
    uint32_t size_;
    float sharpness_;
    const gpu::Program& prog_;
};

}  // namespace


BakedShSettings baked_sh_settings(const nlohmann::json& params) {
    // Each value checked by the table (a caller may pass an edited copy of params()); the
    // rules between parameters follow.
    const nlohmann::json p = resolve_params(baked_sh_params(), params, param_error("method 'baked-sh'"));
    BakedShSettings s;
    s.rays = p.at("rays").get<uint32_t>();
    s.miss_bias = p.at("miss_bias").get<float>();
    s.mesh_crossings = p.at("mesh_crossings").get<float>();
    s.saturate = p.at("saturate").get<float>();
    s.seed = p.at("seed").get<uint64_t>();
    s.frame = parse_baked_sh_frame(p.at("frame").get<std::string>());

    // The basis, and the parameters only some bases read: a non-default value of one the
    // chosen basis does not read is an error rather than silently ignored.
    const BakedShSettings defaults;
    const std::string basis = p.at("basis").get<std::string>();
    s.basis = baked_basis_from_name(basis);
    if (s.basis >= shader::BAKED_BASIS_COUNT)
        fail("method 'baked-sh': parameter 'basis' = '{}' is not one of sh, sg, zonal", basis);
    const std::string window = p.at("window").get<std::string>();
    s.window = baked_window_from_name(window);
    if (s.window >= shader::BAKED_WINDOW_COUNT)
        fail("method 'baked-sh': parameter 'window' = '{}' is not one of none, hanning, lanczos", window);
    if (s.window != shader::BAKED_WINDOW_NONE && s.basis != shader::BAKED_BASIS_SH)
        fail("method 'baked-sh': window '{}' applies to basis sh only (basis is {})", window, basis);
    const int64_t order = p.at("order").get<int64_t>();
    s.lobes = p.at("lobes").get<uint32_t>();
    s.sharpness = p.at("sharpness").get<float>();
    if (s.basis != shader::BAKED_BASIS_SG && (s.lobes != defaults.lobes || s.sharpness != defaults.sharpness))
        fail("method 'baked-sh': parameters 'lobes' and 'sharpness' apply to basis sg only (basis is {})", basis);
    if (s.basis == shader::BAKED_BASIS_SG) {
        if (order != int64_t(defaults.order))
            fail("method 'baked-sh': parameter 'order' does not apply to basis sg (its size is 'lobes')");
        s.order = 0;
    } else if (s.basis == shader::BAKED_BASIS_ZONAL) {
        s.order = uint32_t(order);
        // The least-squares fit needs at least one ray per coefficient.
        if (s.rays < s.order)
            fail("method 'baked-sh': basis zonal of order {} needs at least {} rays (rays is {})", s.order, s.order,
                 s.rays);
    } else {
        if (order > int64_t(kBakedShMaxOrder))
            fail("method 'baked-sh': parameter 'order' = {} must be in 1..{} for basis sh (up to {} for zonal)", order,
                 kBakedShMaxOrder, shader::BAKED_ZONAL_MAX_ORDER);
        s.order = uint32_t(order);
    }
    s.rebake_budget = p.at("rebake_budget").get<uint32_t>();
    if (s.rebake_budget > 0 && s.basis != shader::BAKED_BASIS_SH)
        fail("method 'baked-sh': parameter 'rebake_budget' = {} re-bakes the sh basis only (basis is {})",
             s.rebake_budget, basis);
    // The GPU re-bake (baked_rebake_trace.comp.glsl) counts without a cap: its rebaked vertices
    // would not follow the bake's rule.
    if (s.rebake_budget > 0 && s.saturate > 0.f)
        fail("method 'baked-sh': parameter 'rebake_budget' = {} cannot be combined with 'saturate' = {} (the GPU "
             "re-bake does not cap the crossings)", s.rebake_budget, s.saturate);
    return s;
}

uint32_t baked_sh_bake_frame(const Scene& scene, const BakedShSettings& s) {
    return s.basis == shader::BAKED_BASIS_ZONAL ? 0u : baked_sh_frame_flags(scene, s.frame);
}

void set_baked_basis(BakedSh& b, const BakedShSettings& s) {
    b.basis = s.basis;
    b.order = s.basis == shader::BAKED_BASIS_SG ? 0u : s.order;
    b.window = s.basis == shader::BAKED_BASIS_SH ? s.window : shader::BAKED_WINDOW_NONE;
    b.lobes = s.basis == shader::BAKED_BASIS_SG ? s.lobes : 0u;
    b.sharpness = s.basis == shader::BAKED_BASIS_SG ? s.sharpness : 0.f;
}

bool same_baked_basis(const BakedSh& b, const BakedShSettings& s) {
    BakedSh want;
    set_baked_basis(want, s);
    return b.basis == want.basis && b.order == want.order && b.window == want.window && b.lobes == want.lobes &&
           b.sharpness == want.sharpness;
}

const ParamTable& baked_sh_params() {
    static const ParamTable table = {
        text("file", "", "baked file from `strandlab bake`; empty: bake in-process (full binary only)"),
        integer("rays", 64, 1, 1 << 16, "stratified rays per vertex (bake)"),
        choice("basis", "sh", {"sh", "sg", "zonal"},
               "stored function of the crossings: \"sh\" real SH (order 1-3), \"sg\" a constant plus `lobes` "
               "spherical Gaussians (fixed Fibonacci axes), \"zonal\" a Legendre series in cos(light, current "
               "tangent) of `order` terms (follows the tangent; ignores `frame`) (bake)"),
        integer("order", 2, 1, shader::BAKED_ZONAL_MAX_ORDER,
                "sh: 1 = 1 coefficient, 2 = 4 (L0+L1), 3 = 9; zonal: Legendre terms, 1-8; not sg (bake)"),
        choice("window", "none", {"none", "hanning", "lanczos"},
               "sh only: hanning or lanczos scales band l at projection against ringing (bake)"),
        integer("lobes", 8, 1, shader::BAKED_SG_MAX_LOBES, "sg only: lobes (lobes + 1 coefficients) (bake)"),
        real("sharpness", 4.0, 0.5, 64.0, "sg only: lambda of the lobes exp(lambda (mu.w - 1)) (bake)"),
        real("miss_bias", 6.0, 0.0, 1e4,
             "a ray that hits nothing stores -miss_bias crossings: less overshadowing at glancing angles, backlit "
             "glow kept (bake; 6 minimised the transmittance error on the training scenes)"),
        real("mesh_crossings", 8.0, 0.0, 1e4, "crossings a head-mesh hit counts: large, so t^n ~ 0 (bake)"),
        real("saturate", 0.0, 0.0, 0.5,
             "transmittance floor: a ray's crossings are capped where t_fibre^n falls below it (0 = off, the "
             "shipped method); dense directions then ring less into the open ones (bake)"),
        integer("seed", 1, 0, INT64_MAX, "seed of the per-vertex ray directions (bake)"),
        choice("frame", "strand", {"strand", "root", "world"},
               "frame of the baked directions: strand moves with the hair (skinned root TBN, parallel-transported "
               "along the strand under simulation; the identity on a static scene), root with the skinned root "
               "only, world stays where the bake was made (bake)"),
        integer("rebake_budget", 0, 0, int64_t(1) << 31,
                "vertices re-baked on the GPU per frame against the current segments (round-robin; the others keep "
                "their last bake), by the bake's rules; more than the vertex count re-bakes all of them every "
                "frame; 0 = off; basis sh only"),
    };
    return table;
}

ParamTable BakedShMethod::parameters() const { return baked_sh_params(); }

void BakedShMethod::prepare(MethodSetup& ms) {
    const BakedShSettings s = baked_sh_settings(params_);
    const std::string file = params_.at("file").get<std::string>();
    const uint32_t wanted_frame = baked_sh_bake_frame(ms.scene, s);
    auto t0 = std::chrono::steady_clock::now();
    if (file.empty()) {
        const BakedShBaker& baker = offline_services().baked_sh_baker;
        if (!baker)
            fail("method 'baked-sh': no baked file given and this binary cannot bake (strandlab-rt has no Embree); run "
                 "`strandlab bake SCENE --method baked-sh --out FILE` and render with --set file=FILE");
        baked_ = baker(ms.scene, ms.assets, s);
        source_ = "in-process bake";
    } else {
        baked_ = read_baked_sh(file);
        check_baked_sh(baked_, ms.scene, ms.assets, file);
        source_ = file;
        if (baked_.rays != s.rays || (s.basis != shader::BAKED_BASIS_SG && baked_.order != s.order) || baked_.miss_bias != s.miss_bias ||
            baked_.mesh_crossings != s.mesh_crossings || baked_.saturate != s.saturate || baked_.seed != s.seed)
            spdlog::info("{}: using the file's bake settings (rays {}, order {}, miss_bias {}, mesh_crossings {}, "
                         "saturate {}, seed {}); the rays/order/miss_bias/mesh_crossings/saturate/seed parameters only "
                         "apply to a bake",
                         file, baked_.rays, baked_.order, baked_.miss_bias, baked_.mesh_crossings, baked_.saturate,
                         baked_.seed);
        if (!same_baked_basis(baked_, s))
            spdlog::info("{}: the file's basis ({}) is used; basis/order/window/lobes/sharpness only apply to a bake",
                         file, baked_basis_description(baked_));
        if (baked_.frame != wanted_frame)
            spdlog::warn("{}: baked in the {} frame; frame '{}' asks for the {} frame in scene '{}': the file's frame "
                         "is used (re-run `strandlab bake` for the other)",
                         file, baked_sh_frame_description(baked_.frame), baked_sh_frame_name(s.frame),
                         baked_sh_frame_description(wanted_frame), ms.scene.name);
    }
    // The file's frame needs the skinning's root frames at lookup.
    if ((baked_.frame & shader::FRAME_ROOT_SKIN) && !ms.scene.traits().roots_skinned)
        fail_file(file.empty() ? ms.scene.path.string() : file,
                  "baked in the {} frame, which follows the skinned roots; scene '{}' has no 'skinning' effect "
                  "(bake it again for this scene, or with frame=world)",
                  baked_sh_frame_description(baked_.frame), ms.scene.name);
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

    frames_ = StrandFrameTable{};
    frames_.flags = baked_.frame;
    if (baked_.frame != 0) {
        frames_ = strand_frame_table(ms.scene, ms.assets, baked_.frame);
        if ((baked_.frame & shader::FRAME_ROOT_SKIN) && ms.res.get("skin_roots").size < frames_.strands.size() * 16)
            fail("method 'baked-sh': {} strands, the skinning's root buffer holds fewer", frames_.strands.size());
        const uint64_t strand_bytes = std::max<uint64_t>(frames_.strands.size(), 1) * sizeof(shader::StrandFrameGpu);
        gpu::upload(ms.gpu, ms.res.create("baked_sh_strands", strand_bytes), frames_.strands);
        frame_bytes_ = std::max<uint64_t>(vertices, 1) * 8;  // a quaternion as 4 x snorm16 per vertex
        ms.res.create("baked_sh_frames", frame_bytes_);
        frame_bytes_ += strand_bytes;
    }

    rebake_budget_ = uint32_t(std::min<uint64_t>(s.rebake_budget, vertices));
    rebake_bytes_ = 0;
    if (rebake_budget_ > 0) {
        // A file's basis may differ from the parameters' (its basis is used): check it too.
        if (baked_.basis != shader::BAKED_BASIS_SH)
            fail_file(file.empty() ? ms.scene.path.string() : file,
                      "parameter 'rebake_budget' re-bakes the sh basis only; the bake is {}",
                      baked_basis_description(baked_));
        if (baked_.saturate > 0.f)
            fail_file(file.empty() ? ms.scene.path.string() : file,
                      "parameter 'rebake_budget' cannot re-bake a bake with saturate {} (the GPU re-bake does not cap "
                      "the crossings)", baked_.saturate);
        rebake_grid_ = prepare_rebake_grid(ms);
        rebake_bytes_ = rebake_grid_bytes(rebake_grid_);
    }
}

std::vector<PassPtr> BakedShMethod::passes(gpu::Context& ctx) {
    std::vector<PassPtr> p;
    if (baked_.frame != 0)
        p.push_back(std::make_unique<BakedShFramesPass>(ctx, baked_.frame, uint32_t(frames_.strands.size())));
    if (rebake_budget_ > 0) {
        p.push_back(make_rebake_grid_pass(ctx, rebake_grid_));
        p.push_back(make_rebake_pass(ctx, baked_, rebake_budget_, uint32_t(baked_.vertex_count()), baked_.frame != 0));
    }
    p.push_back(std::make_unique<BakedShVisibilityPass>(ctx, baked_, baked_.frame != 0));
    return p;
}

nlohmann::json BakedShMethod::report() const {
    nlohmann::json out = {{"offline_s", offline_s_},
            {"source", source_},
            {"bake_s", baked_.bake_s},
            {"baked", {{"basis", baked_basis_name(baked_.basis)}, {"basis_description", baked_basis_description(baked_)},
                       {"window", baked_window_name(baked_.window)}, {"lobes", baked_.lobes},
                       {"sharpness", baked_.sharpness}, {"coefficients", baked_.coefficient_count()},
                       {"rays", baked_.rays}, {"order", baked_.order}, {"miss_bias", baked_.miss_bias},
                       {"mesh_crossings", baked_.mesh_crossings}, {"saturate", baked_.saturate}, {"seed", baked_.seed},
                       {"frame", baked_sh_frame_description(baked_.frame)}, {"frame_flags", baked_.frame},
                       {"scene_hash", baked_.scene_hash}}},
            {"memory_bytes", sh_bytes_ + visibility_bytes_ + frame_bytes_ + rebake_bytes_},
            {"frame_bytes", frame_bytes_},
            {"bytes_per_vertex", baked_.bytes_per_vertex()},
            {"notes", baked_.basis == shader::BAKED_BASIS_ZONAL
                          ? "a function of the angle to each vertex's current tangent: it follows the hair under "
                            "motion (no frame needed); baked on the unreduced groom (LOD keeps the removed strands' "
                            "shadows)"
                      : baked_.frame == 0
                          ? "directions in world (rest) space: under skinning or simulation the shadows stay where the "
                            "bake put them; baked on the unreduced groom (LOD keeps the removed strands' shadows)"
                          : "directions in each vertex's strand frame, turned into its current frame at lookup (pass "
                            "baked_sh_frames); baked on the unreduced groom (LOD keeps the removed strands' shadows)"}};
    if (rebake_budget_ > 0)
        out["rebake"] = {{"budget", rebake_budget_}, {"bytes", rebake_bytes_}, {"grid_res", shader::REBAKE_GRID_RES},
                         {"reference_capacity", rebake_grid_.capacity}};
    return out;
}

}  // namespace strandlab
