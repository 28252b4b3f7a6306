#include "methods/probes.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <spdlog/spdlog.h>

#include "methods/sg_gram.h"
#include "pipeline/core/error.h"
#include "pipeline/stages/vertex_list.h"
#include "shared/push_constants.h"

namespace strandlab {

using namespace shader;

uint32_t probes_basis_from_name(const std::string& name) {
    if (name == "sh2") return PROBES_SH2;
    if (name == "sh3") return PROBES_SH3;
    if (name == "sg") return PROBES_SG;
    fail("method 'probes': basis '{}' is not one of sh2, sh3, sg", name);
}

std::array<float, 81> probes_sg_gram_inverse(float sharpness) {
    const std::vector<double> g = sg_gram_inverse(PROBES_SG_LOBES, sharpness, "method 'probes'");
    std::array<float, 81> out{};
    for (size_t i = 0; i < out.size(); ++i) out[i] = float(g[i]);
    return out;
}

std::vector<float> probes_project(uint32_t basis, float sharpness, const std::vector<glm::vec3>& dirs,
                                  const std::vector<float>& values) {
    if (dirs.empty() || dirs.size() != values.size())
        fail("probes_project: {} directions for {} values", dirs.size(), values.size());
    float S[9] = {}, Q[9] = {}, b[9], M = 0.f;
    for (size_t j = 0; j < dirs.size(); ++j) {
        probes_basis_eval(basis, sharpness, dirs[j], b);
        for (uint32_t k = 0; k < PROBES_MAX_COEFFS; ++k) {
            S[k] += b[k] * values[j];
            Q[k] += b[k];
        }
        M += values[j];
    }
    probes_projection(basis, sharpness, S, Q, M, uint32_t(dirs.size()), b);
    uint32_t n = probes_coeff_count(basis);
    std::vector<float> c(b, b + n);
    if (basis == PROBES_SG) {
        auto gi = probes_sg_gram_inverse(sharpness);
        for (uint32_t r = 0; r < n; ++r) {
            c[r] = 0.f;
            for (uint32_t k = 0; k < n; ++k) c[r] += gi[r * 9 + k] * b[k];
        }
    }
    return c;
}

float probes_reconstruct(uint32_t basis, float sharpness, const std::vector<float>& coeffs, glm::vec3 d) {
    float c[9] = {};
    for (size_t i = 0; i < coeffs.size() && i < 9; ++i) c[i] = coeffs[i];
    return probes_evaluate(basis, sharpness, c, d);
}

ProbeLayout probes_layout(const std::vector<const Groom*>& grooms, const std::vector<uint32_t>& first_vertex,
                          uint32_t spacing) {
    ProbeLayout l;
    for (size_t g = 0; g < grooms.size(); ++g) {
        const Groom& gr = *grooms[g];
        uint32_t base = first_vertex[g];
        for (size_t s = 0; s < gr.strand_count(); ++s) {
            uint32_t first = gr.strand_offsets[s], count = gr.strand_size(s);
            for (uint32_t i = 0; i < count; ++i) {
                if (i % spacing == 0 || i + 1 == count) l.probe_vertex.push_back(base + first + i);
                // The probe at or before i: that of floor(i / spacing), or the last vertex's own.
                l.vertex_probe.push_back(uint32_t(l.probe_vertex.size()) - 1);
            }
        }
    }
    return l;
}

ParamTable ProbesMethod::parameters() const {
    return {integer("spacing", 4, 1, 64, "a probe every N vertices along each strand (and at its last vertex); vertices "
                                          "between two probes interpolate them"),
            integer("rays", 32, 1, 1024, "stochastic traces per probe: a Fibonacci set turned per probe"),
            choice("basis", "sh2", {"sh2", "sh3", "sg"}, "sh2 (4 coefficients), sh3 (9) or sg (a constant + 8 spherical Gaussians, 9)"),
            real("sharpness", 4.0, 0.5, 64.0, "lambda of the sg lobes exp(lambda (mu.w - 1)) (sg only)"),
            integer("grid_resolution", 128, 2, DENSITY_MAX_RESOLUTION, "voxels along each groom's longest axis (256^3 floats = 64 MiB)"),
            integer("steps", 12, 1, 1024, "samples per grid a ray crosses, from start_offset to the grid exit (12 with "
                                          "cone 0.74: chosen on the training scenes, the error of 16)"),
            real("step_growth", 1.0, 0.0, 1.0,
                 "steps growing linearly away from the probe, weighted by their lengths (as volume-raymarch's): 0 even "
                 "steps; 1 the first shrinks to 0 and the last is twice the mean (chosen on the training scenes: "
                 "lower transmittance error at the same time)"),
            real("cone", 0.74, 0.0, 4.0,
                 "with density_image: each ray stands for a cone this wide per unit distance, and a sample reads the "
                 "density's mip level of the cone's width there (cone tracing, as volume-raymarch's environment_cone); "
                 "0: the ray alone, at full resolution. 0.74: the cone of a 32nd of the sphere, `rays`' default share "
                 "(chosen on the training scenes; scale it with 2 tan(acos(1 - 2 / rays)) when changing rays)"),
            cone_model_param("mean"),
            flag("cone_blend", false, "with a cone: blend the two nearest mip levels instead of reading the nearest (2x the "
                                       "fetches' cost on an H100: 1.922 against 0.850 ms for hero's trace)"),
            real("start_offset", 0.0, 0.0, kUnbounded, "voxels skipped from the probe before sampling (limits self-occlusion; 0 was best on the training scenes)"),
            integer("seed", 1, 0, UINT32_MAX, "seeds the per-probe ray rotations and sample jitter (the same every frame)"),
            flag("density_image", true, "sample a 3D image copy of the density (`density_atlas`) with the texture unit's "
                                        "trilinear filter instead of interpolating 8 buffer reads per sample (falls "
                                        "back to the buffer, with a warning, where the device cannot hold the image)"),
            integer("trace_lanes", 8, 1, 8, "lanes of a subgroup that share a probe's rays (a power of two, at most the "
                                            "subgroup; the same coefficients up to the order of their sums; 8 the "
                                            "fastest on training-long on an H200, results/perf/h200-2026-12-24h/)"),
            flag("merge_splat", true, "the density splat adds the overlapping deposits of a segment's steps and of a "
                                      "strand's segments before their atomic (fewer atomics; the same density to the bit)"),
            integer("trace_row_groups", PROBES_LIST_ROW, 1, PROBES_LIST_ROW,
                    "with listed: work groups a row of the trace's indirect dispatch (65535, the most every device "
                    "dispatches along x; fewer only to test its rows)"),
            flag("listed", true, "trace only the probes that the vertex list's vertices look up (culled and LOD-skipped "
                                 "hair traces nothing; the same coefficients where they are read)"),
            flag("density_half", true, "with density_image: the image holds 16-bit floats (half its bytes; chosen on the "
                                      "training scenes: the same error, 0.86x the trace on an H200)")};
}

void ProbesMethod::prepare(MethodSetup& s) {
    const int64_t spacing = params_["spacing"].get<int64_t>(), res = params_["grid_resolution"].get<int64_t>();
    const double sharpness = params_["sharpness"].get<double>();
    basis_ = probes_basis_from_name(params_["basis"].get<std::string>());

    volume_.prepare(s, uint32_t(res), params_["cone"].get<float>(),
                    cone_model_from_name(params_["cone_model"].get<std::string>(), "probes"));
    atlas_ = volume_.use_atlas(s, params_["density_image"].get<bool>(), "probes", params_["density_half"].get<bool>());
    cone_ = volume_.cone_read(atlas_, "probes", "cone");
    cone_model_ = volume_.cone_model_read(atlas_);
    std::vector<const Groom*> grooms;
    std::vector<uint32_t> first;
    vertex_count_ = 0;
    for (size_t g = 0; g < s.assets.grooms.size() && g < s.setup.models.size(); ++g) {
        grooms.push_back(&s.assets.grooms[g]);
        first.push_back(s.setup.models[g].first_vertex);
        vertex_count_ += s.setup.models[g].vertex_count;
    }
    ProbeLayout layout = probes_layout(grooms, first, uint32_t(spacing));
    probe_count_ = uint32_t(layout.probe_vertex.size());
    probe_vertex_ = layout.probe_vertex;
    uint64_t coeff_bytes = uint64_t(probe_count_) * coeff_count() * 4;
    uint64_t limit = s.gpu.props.limits.maxStorageBufferRange;
    if (coeff_bytes > limit)
        fail("method 'probes': {} probes of {} coefficients need {} MiB, more than the device's largest storage buffer "
             "({} MiB); raise spacing",
             probe_count_, coeff_count(), coeff_bytes >> 20, limit >> 20);
    s.res.create("probe_coeffs", std::max<uint64_t>(coeff_bytes, 4));
    auto& pv = s.res.create("probe_vertex", std::max<uint64_t>(probe_count_, 1) * 4);
    auto& vp = s.res.create("vertex_probe", std::max<uint64_t>(vertex_count_, 1) * 4);
    if (probe_count_) gpu::upload(s.gpu, pv, layout.probe_vertex);
    if (vertex_count_) gpu::upload(s.gpu, vp, layout.vertex_probe);
    std::array<float, 81> gi{};
    if (basis_ == PROBES_SG) gi = probes_sg_gram_inverse(float(sharpness));
    gpu::upload(s.gpu, s.res.create("probes_gram_inverse", sizeof(gi)), std::vector<float>(gi.begin(), gi.end()));
    lanes_ = params_["trace_lanes"].get<uint32_t>();
    if ((lanes_ & (lanes_ - 1)) != 0) fail("method 'probes': trace_lanes {} is not a power of two", lanes_);
    if (s.gpu.subgroup_size == 0 || lanes_ > s.gpu.subgroup_size) {  // a probe's lanes share one subgroup
        const uint32_t fit = std::max<uint32_t>(std::bit_floor(std::max<uint32_t>(s.gpu.subgroup_size, 1)), 1);
        spdlog::warn("method 'probes': trace_lanes {} exceeds the device's subgroup size {}; using {}", lanes_,
                     s.gpu.subgroup_size, fit);
        lanes_ = fit;
    }
    // The listed trace's indirect dispatch holds rows of trace_row_groups groups, at most
    // PROBES_LIST_ROW rows (every device dispatches that many along y); its lane index is 32-bit.
    listed_ = params_["listed"].get<bool>();
    const uint64_t row_groups = params_["trace_row_groups"].get<uint32_t>();
    const uint64_t most = std::min<uint64_t>(row_groups * PROBES_LIST_ROW * PROBES_TRACE_GROUP, UINT32_MAX);
    if (listed_ && uint64_t(probe_count_) * lanes_ > most) {
        spdlog::warn("method 'probes': {} probes exceed the listed trace's indirect dispatch; every drawn probe is traced (listed off)",
                     probe_count_);
        listed_ = false;
    }
    if (listed_) {
        s.res.create("probe_needed", std::max<uint64_t>((uint64_t(probe_count_) + 31) / 32, 1) * 4);
        s.res.create("probe_list", std::max<uint64_t>(probe_count_, 1) * 4);
        s.res.create("probe_list_args", 16);
    }
    visibility_bytes_ = std::max<uint64_t>(vertex_count_ * s.setup.visibility_stride * 4, 4);
    s.res.create("light_visibility", visibility_bytes_);
}

namespace {
// Raises the bits of the probes that listed vertices look up (probes_mark.comp.glsl).
class MarkPass : public Pass {
public:
    MarkPass(gpu::Context& ctx, uint32_t probes) : Pass(ctx), probes_(probes), prog_(program("probes_mark")) {
        touches({}, {"probe_needed", "probe_list_args"});  // cleared here
    }
    std::string name() const override { return "probes_mark"; }
    void record(PassContext& pc) override {
        vkCmdFillBuffer(pc.cmd, pc.res.get("probe_needed").buffer, 0, VK_WHOLE_SIZE, 0u);
        vkCmdFillBuffer(pc.cmd, pc.res.get("probe_list_args").buffer, 0, VK_WHOLE_SIZE, 0u);
        gpu::compute_barrier(pc.cmd);
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m)
            dispatch_listed(pc, prog_, ProbesLookupPush{m, probes_, 0.f}, m);
    }

private:
    uint32_t probes_;
    const gpu::Program& prog_;
};

// Compacts the raised probes into probe_list and the trace's indirect dispatch (probes_list.comp.glsl).
class ListPass : public Pass {
public:
    ListPass(gpu::Context& ctx, uint32_t probes, uint32_t lanes, uint32_t row_groups)
        : Pass(ctx), probes_(probes), lanes_(lanes), row_groups_(row_groups), prog_(program("probes_list")) {}
    std::string name() const override { return "probes_list"; }
    void record(PassContext& pc) override {
        dispatch_named(pc, prog_, ProbesListPush{probes_, lanes_, row_groups_}, gpu::groups_for(probes_, prog_.local_size[0]));
    }

private:
    uint32_t probes_, lanes_, row_groups_;
    const gpu::Program& prog_;
};

class TracePass : public Pass {
public:
    // The atlas variant samples the image `density_atlas`, the other reads the buffer `density`;
    // `listed` traces the probes of probe_list in one indirect dispatch.
    TracePass(gpu::Context& ctx, uint32_t rays, uint32_t steps, float growth, float cone, bool cone_blend,
              uint32_t cone_model, uint32_t basis,
              uint32_t lanes, bool atlas, bool listed, ProbesTracePush push, const std::vector<uint32_t>& probe_vertex)
        : Pass(ctx), push_(push), probe_vertex_(probe_vertex), listed_(listed), lanes_(lanes),
          prog_(program(atlas ? "probes_trace_atlas" : "probes_trace",
                        {rays, steps, basis, listed ? 1u : 0u, lanes, std::bit_cast<uint32_t>(growth),
                         std::bit_cast<uint32_t>(cone), uint32_t(cone_blend), cone_model},
                        listed ? std::vector<std::string>{} : std::vector<std::string>{"probe_list", "probe_list_args"})) {}
    std::string name() const override { return "probes_trace"; }
    void record(PassContext& pc) override {
        if (listed_) {
            bind_named(pc, prog_, push_);
            vkCmdDispatchIndirect(pc.cmd, pc.res.get("probe_list_args").buffer, 0);
            return;
        }
        // Only the probes of the strands the frame draws: a model's drawn vertices are a prefix
        // of its vertices (LOD keeps whole strands), and its probes ascend with their vertices,
        // so they are a prefix of its probes. Probes of undrawn strands are never looked up.
        for (const ModelInfo& m : pc.setup.models) {
            auto lo = std::lower_bound(probe_vertex_.begin(), probe_vertex_.end(), m.first_vertex);
            auto hi = std::lower_bound(lo, probe_vertex_.end(), m.first_vertex + m.vertex_count);
            trace(pc, uint32_t(lo - probe_vertex_.begin()), uint32_t(hi - lo));
        }
    }

private:
    void trace(PassContext& pc, uint32_t first, uint32_t count) {
        // Chunks within the 65535 work groups every device dispatches along x (lanes_ a probe).
        const uint32_t chunk = 65535u * (prog_.local_size[0] / lanes_);
        for (uint32_t done = 0; done < count; done += chunk) {
            ProbesTracePush p = push_;
            p.first_probe = first + done;
            p.probe_count = std::min(chunk, count - done);
            dispatch_named(pc, prog_, p, gpu::groups_for(p.probe_count * lanes_, prog_.local_size[0]));
        }
    }
    ProbesTracePush push_;
    std::vector<uint32_t> probe_vertex_;
    bool listed_;
    uint32_t lanes_;
    const gpu::Program& prog_;
};

class LookupPass : public Pass {
public:
    LookupPass(gpu::Context& ctx, uint32_t basis, uint32_t probes, float sharpness)
        : Pass(ctx), probes_(probes), sharpness_(sharpness), prog_(program("probes_lookup", {basis})) {}
    std::string name() const override { return "probes_lookup"; }
    void record(PassContext& pc) override {
        for (uint32_t m = 0; m < pc.setup.models.size(); ++m) {
            if (pc.setup.models[m].vertex_count == 0) continue;
            ProbesLookupPush push{m, probes_, sharpness_};
            dispatch_listed(pc, prog_, push, m);
        }
    }

private:
    uint32_t probes_;
    float sharpness_;
    const gpu::Program& prog_;
};
}  // namespace

std::vector<PassPtr> ProbesMethod::passes(gpu::Context& ctx) {
    float sharpness = params_["sharpness"].get<float>();
    ProbesTracePush push{0, probe_count_, params_["seed"].get<uint32_t>(), sharpness, params_["start_offset"].get<float>()};
    std::vector<PassPtr> p;
    p.push_back(volume_.make_pass(ctx, params_["merge_splat"].get<bool>()));
    if (atlas_) p.push_back(volume_.make_atlas_pass(ctx));
    if (listed_) {
        p.push_back(std::make_unique<MarkPass>(ctx, probe_count_));
        p.push_back(std::make_unique<ListPass>(ctx, probe_count_, lanes_, params_["trace_row_groups"].get<uint32_t>()));
    }
    p.push_back(std::make_unique<TracePass>(ctx, params_["rays"].get<uint32_t>(), params_["steps"].get<uint32_t>(),
                                            params_["step_growth"].get<float>(), cone_, params_["cone_blend"].get<bool>(),
                                            cone_model_, basis_, lanes_, atlas_, listed_,
                                            push, probe_vertex_));
    p.push_back(std::make_unique<LookupPass>(ctx, basis_, probe_count_, sharpness));
    return p;
}

nlohmann::json ProbesMethod::report() const {
    nlohmann::json j;
    j["offline_s"] = 0.0;
    j["probes"] = probe_count_;
    j["coefficients_per_probe"] = coeff_count();
    j["memory_bytes"] = {{"probe_coeffs", uint64_t(probe_count_) * coeff_count() * 4},
                         {"probe_vertex", uint64_t(probe_count_) * 4},
                         {"vertex_probe", vertex_count_ * 4},
                         {"probes_gram_inverse", 81 * 4},
                         {"density", volume_.voxels() * 4},
                         {"density_grids", volume_.grids().size() * sizeof(DensityGridGpu)},
                         {"light_visibility", visibility_bytes_}};
    j["listed"] = listed_;
    j["trace_lanes"] = lanes_;
    if (listed_) {
        j["memory_bytes"]["probe_needed"] = (uint64_t(probe_count_) + 31) / 32 * 4;
        j["memory_bytes"]["probe_list"] = uint64_t(probe_count_) * 4;
        j["memory_bytes"]["probe_list_args"] = 16;
    }
    j["volume"] = volume_.report();
    j["density_read"] = volume_.read_description(atlas_);
    if (atlas_) {
        const VkExtent3D e = volume_.atlas_extent();
        j["memory_bytes"]["density_atlas"] = volume_.atlas_bytes();
        j["density_atlas"] = {e.width, e.height, e.depth};
    }
    j["per_frame"] = nlohmann::json{"density (clear, splat, resolve)"};
    if (atlas_) j["per_frame"].push_back("density_atlas (stores)");
    if (listed_) {
        j["per_frame"].push_back("probes_mark");
        j["per_frame"].push_back("probes_list");
    }
    j["per_frame"].push_back("probes_trace");
    j["per_frame"].push_back("probes_lookup");
    j["notes"] = "hair only: the head mesh does not enter the volume and casts no shadow; probes store visibility "
                 "towards infinity, so point and spot lights use their direction only; rays: a Fibonacci set turned "
                 "per probe by a seeded random rotation, samples jittered per ray, the same every frame";
    return j;
}

}  // namespace strandlab
