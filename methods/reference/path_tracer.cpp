#include "methods/reference/path_tracer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "methods/reference/hair_bsdf.h"
#include "methods/reference/sampling.h"
#include "pipeline/core/error.h"
#include "pipeline/core/progress.h"
#include "pipeline/composition.h"

namespace strandlab {

CameraRay camera_ray(const CameraMatrices& cam, glm::ivec2 resolution, glm::vec2 pixel) {
    // Vulkan clip space: NDC y = -1 is the top row. Any depth of the frustum lies on the
    // ray through the eye, so unproject a mid-depth point (works for reversed z too).
    glm::vec2 ndc = 2.f * pixel / glm::vec2(resolution) - 1.f;
    glm::vec4 q = glm::inverse(cam.view_proj) * glm::vec4(ndc, 0.5f, 1.f);
    return {cam.eye, glm::normalize(glm::vec3(q) / q.w - cam.eye)};
}

std::string scene_hash(const Scene& scene) {
    uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis and prime
    for (unsigned char c : std::string(kReferenceRevision) + scene.json.dump()) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return fmt::format("{:016x}", h);
}

namespace {

constexpr uint32_t kRouletteDepth = 8;
constexpr int kTile = 16;

struct RayCounts {
    uint64_t camera = 0, bounce = 0, shadow = 0;
};

// The scattering function at a hit, in world space: hair (Chiang 2016) or Lambertian.
class Surface {
public:
    Surface(const Hit& hit, const HairBsdfParams* hair, const glm::vec3& albedo)
        : hit_(hit), is_hair_(hair), albedo_(albedo) {
        if (hair) hair_.emplace(*hair, hit.h);
    }

    // f(wo,wi) |cos theta_i|.
    glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const {
        if (is_hair_) return hair_->eval(local(wo), local(wi));
        if (glm::dot(wi, hit_.ng) <= 0.f) return glm::vec3(0.f);  // below the geometric surface
        return albedo_ * (std::max(0.f, glm::dot(wi, hit_.z)) / kPi);
    }
    float pdf(const glm::vec3& wo, const glm::vec3& wi) const {
        if (is_hair_) return hair_->pdf(local(wo), local(wi));
        return std::max(0.f, glm::dot(wi, hit_.z)) / kPi;
    }
    HairBsdf::Sample sample(const glm::vec3& wo, Rng& rng) const {
        if (is_hair_) {
            HairBsdf::Sample s = hair_->sample(local(wo), rng.uniform4());
            s.wi = world(s.wi);
            return s;
        }
        glm::vec3 l = sample_cosine_hemisphere(rng.uniform2());
        glm::vec3 wi = world(l);
        float pdf = l.z / kPi;
        bool above = glm::dot(wi, hit_.ng) > 0.f && pdf > 0.f;
        return {wi, above ? albedo_ : glm::vec3(0.f), pdf};
    }
    // Where rays leaving towards wi start, and what they skip: hair rays start on the
    // surface and ignore their strand; mesh rays are pushed off the triangle's plane.
    glm::vec3 origin(const glm::vec3& wi) const {
        if (is_hair_) return hit_.p;
        float scale = 4e-6f * (1.f + max_component(glm::abs(hit_.p)));
        return hit_.p + (glm::dot(wi, hit_.ng) >= 0.f ? scale : -scale) * hit_.ng;
    }
    SkipStrand skip() const { return hit_.skip(); }

private:
    glm::vec3 local(const glm::vec3& w) const { return {glm::dot(w, hit_.x), glm::dot(w, hit_.y), glm::dot(w, hit_.z)}; }
    glm::vec3 world(const glm::vec3& l) const { return l.x * hit_.x + l.y * hit_.y + l.z * hit_.z; }

    const Hit& hit_;
    bool is_hair_;
    std::optional<HairBsdf> hair_;
    glm::vec3 albedo_;
};

class Integrator {
public:
    Integrator(const EmbreeScene& es, const Scene& scene, const PathTracerOptions& opt,
               std::vector<shader::TransparentGpu> layers)
        : es_(es), opt_(opt), layers_(std::move(layers)) {
        for (const GroomDesc& g : scene.grooms) {
            const HairMaterial& m = g.material;
            HairBsdfParams p;
            p.beta_m = m.beta_m, p.beta_n = m.beta_n, p.alpha_deg = m.alpha_deg, p.eta = m.eta;
            p.sigma_a = m.sigma_a ? *m.sigma_a : sigma_a_from_melanin(m.melanin, m.melanin_redness);
            hair_.push_back(p);
        }
        for (const MeshDesc& m : scene.meshes) albedo_.push_back(m.albedo);
        for (const Light& l : scene.lights) {
            LightAt at = light_at(l, opt.frame);
            if (at.type == LightType::Environment) {
                env_ += at.radiance;  // uniform environments add up to one
                has_env_ = true;
            } else {
                delta_.push_back(at);
            }
        }
    }

    glm::vec3 trace(CameraRay ray, Rng& rng, RayCounts& counts) const {
        glm::vec3 L(0.f), throughput(1.f);
        glm::vec3 o = ray.origin, d = ray.direction;
        SkipStrand skip;
        float bsdf_pdf = 0.f;  // of the direction d, when it came from a BSDF sample
        for (uint32_t depth = 0;; ++depth) {
            Hit hit = es_.intersect(o, d, 0.f, std::numeric_limits<float>::infinity(), skip);
            (depth == 0 ? counts.camera : counts.bounce)++;
            if (!layers_.empty()) throughput *= through_layers(o, d, hit.t, throughput, L);
            if (!hit.hit()) {
                if (has_env_) L += throughput * env_ * (depth == 0 ? 1.f : power_heuristic(bsdf_pdf, kUniformSpherePdf));
                break;
            }
            // The (depth+1)-th scattering event. As in pbrt, each of the max_depth events
            // both samples the lights and casts a BSDF ray (whose escape completes the
            // environment's MIS); a hit beyond them adds nothing.
            if (depth >= opt_.max_depth) break;
            bool hair = hit.kind == Hit::Kind::Hair;
            Surface surf(hit, hair ? &hair_[hit.index] : nullptr, hair ? glm::vec3(0.f) : albedo_[hit.index]);
            glm::vec3 wo = -d;
            L += throughput * direct_light(surf, hit.p, wo, rng, counts);

            HairBsdf::Sample s = surf.sample(wo, rng);
            if (!(s.pdf > 0.f) || max_component(s.weight) <= 0.f) break;
            throughput *= s.weight;
            bsdf_pdf = s.pdf;
            if (depth + 1 >= kRouletteDepth) {  // survive with the throughput, reweight: unbiased
                float q = std::min(1.f, max_component(throughput));
                if (rng.uniform() >= q) break;
                throughput /= q;
            }
            o = surf.origin(s.wi);
            d = s.wi;
            skip = surf.skip();
        }
        return L;
    }

private:
    // The transparent layers (scene `transparents`) on the ray before tmax, front to back,
    // as the compositor blends them (exactly ordered here, unlike its object sort, and with
    // no soft fade): adds what they show to L and returns the fraction they let through.
    // They are seen by every path segment but cast no shadows, as in the real-time frame.
    float through_layers(const glm::vec3& o, const glm::vec3& d, float tmax, const glm::vec3& throughput,
                         glm::vec3& L) const {
        // One buffer per thread: this runs for every path segment.
        thread_local std::vector<std::pair<shader::QuadHit, uint32_t>> hits;
        hits.clear();
        for (uint32_t i = 0; i < layers_.size(); ++i) {
            shader::QuadHit h = shader::quad_hit(layers_[i], o, d);
            if (h.t > 0.f && h.t < tmax && h.alpha > 0.f) hits.push_back({h, i});
        }
        std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) {
            return a.first.t < b.first.t || (a.first.t == b.first.t && a.second < b.second);
        });
        float T = 1.f;
        for (const auto& [h, i] : hits) {
            L += throughput * (T * h.alpha) * glm::vec3(layers_[i].color);
            T *= 1.f - h.alpha;
        }
        return T;
    }

    glm::vec3 direct_light(const Surface& surf, const glm::vec3& p, const glm::vec3& wo, Rng& rng,
                           RayCounts& counts) const {
        glm::vec3 L(0.f);
        for (const LightAt& l : delta_) {
            glm::vec3 wi, radiance = l.radiance;
            float tmax = std::numeric_limits<float>::infinity();
            if (l.type == LightType::Directional) {
                wi = -l.direction;
            } else {
                glm::vec3 to = l.position - p;
                float d2 = glm::dot(to, to);
                if (!(d2 > 0.f)) continue;
                float dist = std::sqrt(d2);
                wi = to / dist;
                if (l.type == LightType::Spot && glm::dot(-wi, l.direction) < l.cos_half_angle) continue;  // hard cone
                radiance /= d2;
                tmax = dist;
            }
            glm::vec3 f = surf.eval(wo, wi);
            if (max_component(f) <= 0.f) continue;
            glm::vec3 org = surf.origin(wi);
            if (tmax < std::numeric_limits<float>::infinity()) tmax = glm::length(l.position - org) * (1.f - 1e-5f);
            counts.shadow++;
            if (!es_.occluded(org, wi, 0.f, tmax, surf.skip())) L += f * radiance;
        }
        if (has_env_) {
            glm::vec3 wi = sample_uniform_sphere(rng.uniform2());
            glm::vec3 f = surf.eval(wo, wi);
            if (max_component(f) > 0.f) {
                counts.shadow++;
                if (!es_.occluded(surf.origin(wi), wi, 0.f, std::numeric_limits<float>::infinity(), surf.skip())) {
                    float w = power_heuristic(kUniformSpherePdf, surf.pdf(wo, wi));
                    L += f * env_ * (w / kUniformSpherePdf);
                }
            }
        }
        return L;
    }

    const EmbreeScene& es_;
    const PathTracerOptions& opt_;
    std::vector<HairBsdfParams> hair_;
    std::vector<glm::vec3> albedo_;
    std::vector<LightAt> delta_;
    glm::vec3 env_{0.f};
    bool has_env_ = false;
    std::vector<shader::TransparentGpu> layers_;
};

}  // namespace

Image render_path_traced(const Scene& scene, const SceneAssets& assets, const PathTracerOptions& options,
                         PathTracerStats* stats) {
    auto t0 = std::chrono::steady_clock::now();
    EmbreeScene es(scene, assets);
    double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Image img = render_path_traced(es, scene, assets, options, stats);
    if (stats) stats->build_s = build_s;
    return img;
}

Image render_path_traced(const EmbreeScene& es, const Scene& scene, const SceneAssets& assets,
                         const PathTracerOptions& opt, PathTracerStats* stats) {
    (void)assets;  // the Embree scene holds what tracing needs
    const std::string where = scene.path.empty() ? std::string("scene") : scene.path.string();
    if (opt.spp == 0) fail_file(where, "path tracer: spp must be at least 1");
    if (opt.max_depth == 0) fail_file(where, "path tracer: max_depth must be at least 1");
    const glm::ivec2 res = scene.resolution;
    if (res.x <= 0 || res.y <= 0) fail_file(where, "path tracer: resolution {}x{} is empty", res.x, res.y);

    const CameraMatrices cam = camera_matrices(scene, opt.frame);
    const Integrator integrator(es, scene, opt, frame_transparents(scene, cam, glm::uvec2(res)).quads);
    Image img(res.x, res.y, 3);
    const int tiles_x = (res.x + kTile - 1) / kTile, tiles_y = (res.y + kTile - 1) / kTile;
    std::atomic<uint64_t> camera{0}, bounce{0}, shadow{0};
    Progress progress("reference", uint64_t(res.x) * res.y * opt.spp, opt.progress);

    auto t0 = std::chrono::steady_clock::now();
    tbb::task_arena arena(opt.threads ? int(opt.threads) : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& r) {
            enable_ftz_daz();
            RayCounts counts;
            for (int tile = r.begin(); tile < r.end(); ++tile) {
                int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
                int x1 = std::min(x0 + kTile, res.x), y1 = std::min(y0 + kTile, res.y);
                for (int y = y0; y < y1; ++y) {
                    for (int x = x0; x < x1; ++x) {
                        uint64_t pixel = uint64_t(y) * res.x + x;
                        // Doubles: a pixel of identical samples (the background) averages
                        // to exactly that value.
                        double sum[3] = {0, 0, 0};
                        for (uint32_t s = 0; s < opt.spp; ++s) {
                            Rng rng(pixel, s, opt.seed);
                            glm::vec2 pos = glm::vec2(x, y) + rng.uniform2();
                            glm::vec3 L = integrator.trace(camera_ray(cam, res, pos), rng, counts);
                            for (int c = 0; c < 3; ++c) sum[c] += L[c];
                        }
                        for (int c = 0; c < 3; ++c) img.at(x, y, c) = float(sum[c] / opt.spp);
                    }
                    progress.advance(uint64_t(x1 - x0) * opt.spp);
                }
            }
            camera += counts.camera, bounce += counts.bounce, shadow += counts.shadow;
        });
    });
    double time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress.finish();
    if (stats) {
        stats->camera_rays = camera, stats->bounce_rays = bounce, stats->shadow_rays = shadow;
        stats->time_s = time_s;
        stats->build_s = 0.0;
    }
    return img;
}

}  // namespace strandlab
