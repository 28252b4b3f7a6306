#include "methods/reference/embree_scene.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

#include "methods/reference/sampling.h"
#include "pipeline/core/error.h"

namespace strandlab {

void enable_ftz_daz() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

namespace {

// Embree reports errors through a callback; keep the first one so the constructor can
// throw it (throwing through Embree's C frames is not allowed).
struct DeviceErrors {
    std::mutex mutex;
    std::string first;
};

void on_device_error(void* user, RTCError code, const char* msg) {
    auto* errors = static_cast<DeviceErrors*>(user);
    std::lock_guard lock(errors->mutex);
    if (errors->first.empty()) errors->first = fmt::format("Embree error {}: {}", int(code), msg ? msg : "");
}

DeviceErrors& device_errors() {
    static DeviceErrors errors;
    return errors;
}

void check_device(RTCDevice device, const std::string& where) {
    RTCError code = rtcGetDeviceError(device);
    auto& errors = device_errors();
    std::lock_guard lock(errors.mutex);
    if (code != RTC_ERROR_NONE || !errors.first.empty()) {
        std::string msg = errors.first.empty() ? fmt::format("Embree error {}", int(code)) : errors.first;
        errors.first.clear();
        fail_file(where, "{}", msg);
    }
}

// Whether a hit Embree reports on a round linear segment lies on its tube. Embree 3.13's
// round-line intersector accepts cone hits with y > -ulp, y being the hit's position along
// the axis times the segment's length (units of length^2), so short segments (L^2 not far
// above 1e-7) accept hits on the cone continued behind their start: 12 L behind it for a
// 1e-4 m segment, and with the whole scene scaled by 1e-2 a ray 13 fibre radii away from a
// segment hit it (roundline_intersector.h, intersectCone). The distance of the hit point to
// the segment (a capsule of the larger end radius) tells them apart; the slack covers
// Embree's own accuracy (hits within 0.2% of the radius) and the hit point's rounding far
// from the origin. The offset from the segment is computed from the ray origin's offset,
// which is exact for nearby points, so it keeps its precision away from the origin.
bool hit_on_tube(const CurveUserData& c, const RTCFilterFunctionNArguments* args, unsigned i) {
    const uint32_t v = c.segment_vertex[RTCHitN_primID(args->hit, args->N, i)];
    const glm::vec4 a = c.vertices[v], b = c.vertices[v + 1];
    const glm::vec3 o(RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                      RTCRayN_org_z(args->ray, args->N, i));
    const glm::vec3 d(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                      RTCRayN_dir_z(args->ray, args->N, i));
    const float t = RTCRayN_tfar(args->ray, args->N, i);  // the candidate hit's distance
    const glm::vec3 q = (o - glm::vec3(a)) + t * d;        // hit point relative to a
    const glm::vec3 e = glm::vec3(b) - glm::vec3(a);
    const float ee = glm::dot(e, e);
    const float u = ee > 0.f ? std::clamp(glm::dot(q, e) / ee, 0.f, 1.f) : 0.f;
    const glm::vec3 off = q - u * e;
    const float extent = std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)});
    const float tol = 1.5f * std::max(a.w, b.w) + 1e-6f * extent;
    return glm::dot(off, off) <= tol * tol;
}

// Rejects hits on the strand the query asked to skip (the one a ray leaves), and the false
// hits of hit_on_tube. Installed on curve geometries only, so mesh hits pay nothing.
void skip_strand_filter(const RTCFilterFunctionNArguments* args) {
    const auto* ctx = reinterpret_cast<const EmbreeScene::FilterContext*>(args->context);
    const auto& curve = *static_cast<const CurveUserData*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] == 0) continue;
        if (ctx->skip.geom_id != kNoId && RTCHitN_geomID(args->hit, args->N, i) == ctx->skip.geom_id &&
            curve.segment_strand[RTCHitN_primID(args->hit, args->N, i)] == ctx->skip.strand) {
            args->valid[i] = 0;
            continue;
        }
        if (!hit_on_tube(curve, args, i)) args->valid[i] = 0;
    }
}

// Scale-free: v is divided by its largest component first. Embree's unnormalized normal of
// a round curve shrinks faster than the scene (smallest |Ng| seen: 5e-8 on a groom of
// 1e-4 m fibres, 5e-14 with the scene scaled by 1e-2, 3e-32 by 1e-6), so the former
// absolute threshold on |v|^2 (1e-30) fell back to the ray direction in small scenes and
// made exits count as entries. Only a zero vector (or a denormal one, which FTZ/DAZ reads
// as zero) falls back.
glm::vec3 safe_normalize(const glm::vec3& v, const glm::vec3& fallback) {
    const float m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(m > 0.f) || !std::isfinite(m)) return fallback;
    const glm::vec3 u = v / m;
    return u / std::sqrt(glm::dot(u, u));
}


// The power of two that brings a scene smaller than kMinEmbreeExtent up to it (1 for larger
// scenes, whose results stay bit for bit). Embree 3.13's curve intersector has absolute
// epsilons (ulp against a length^2, 1e-18 against the ray-cone quadratic's leading term):
// with the whole scene scaled by 1e-6, a ray perpendicular to a single straight fibre
// reported one hit on its axis instead of two on its surface. A power of two scales every
// coordinate exactly, so the geometry Embree sees is the same up to that factor.
constexpr float kMinEmbreeExtent = 0.25f;

float embree_scale_for(const SceneAssets& assets) {
    Bounds b;
    for (const Groom& g : assets.grooms)
        for (const glm::vec3& p : g.positions)
            if (finite(p)) b.add(p);  // non-finite vertices are reported when the geometry is built
    for (const Mesh& m : assets.meshes)
        for (const glm::vec3& p : m.positions)
            if (finite(p)) b.add(p);
    if (b.empty()) return 1.f;
    const glm::vec3 e = b.extent();
    const float extent = std::max({e.x, e.y, e.z});
    if (!(extent > 0.f) || extent >= kMinEmbreeExtent) return 1.f;
    return std::ldexp(1.f, int(std::ceil(std::log2(kMinEmbreeExtent / extent))));
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene, const SceneAssets& assets) {
    std::string where = scene.path.empty() ? std::string("scene") : scene.path.string();
    if (assets.grooms.size() != scene.grooms.size() || assets.meshes.size() != scene.meshes.size())
        fail_file(where, "assets do not match the scene ({} grooms and {} meshes loaded, {} and {} described)",
                  assets.grooms.size(), assets.meshes.size(), scene.grooms.size(), scene.meshes.size());

    // The destructor does not run when the constructor throws (a bad vertex, say): release
    // the Embree objects made so far, or they leak.
    struct Release {
        EmbreeScene* self;
        RTCGeometry geom = nullptr;
        bool done = false;
        ~Release() {
            if (done) return;
            if (geom) rtcReleaseGeometry(geom);
            if (self->scene_) rtcReleaseScene(self->scene_);
            if (self->device_) rtcReleaseDevice(self->device_);
            self->scene_ = nullptr;
            self->device_ = nullptr;
        }
    } release{this};
    device_ = rtcNewDevice(nullptr);
    if (!device_) fail_file(where, "cannot create an Embree device (error {})", int(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(device_, on_device_error, &device_errors());
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);  // curves gain from spatial splits
    scale_ = embree_scale_for(assets);
    geoms_.reserve(assets.grooms.size() + assets.meshes.size());

    for (size_t gi = 0; gi < assets.grooms.size(); ++gi) {
        const Groom& g = assets.grooms[gi];
        const std::string gwhere = fmt::format("{}: grooms[{}] ({})", where, gi, g.name);
        const float radius = scene.grooms[gi].material.radius;
        if (!g.thickness.empty() && g.thickness.size() != g.positions.size())
            fail_file(gwhere, "{} thickness values for {} vertices", g.thickness.size(), g.positions.size());
        if (g.thickness.empty() && !(radius > 0.f && std::isfinite(radius)))
            fail_file(gwhere, "fibre radius {} is not positive", radius);
        if (g.strand_offsets.empty() || g.strand_offsets.back() != g.positions.size())
            fail_file(gwhere, "strand offsets do not cover the {} vertices", g.positions.size());

        GeomInfo info{Hit::Kind::Hair, uint32_t(gi)};
        std::vector<uint32_t> index;
        std::vector<uint8_t> flags;
        for (size_t s = 0; s < g.strand_count(); ++s) {
            uint32_t b = g.strand_offsets[s], e = g.strand_offsets[s + 1];
            if (e < b + 1 || e > g.positions.size()) fail_file(gwhere, "strand {} has bad offsets", s);
            for (uint32_t v = b; v + 1 < e; ++v) {
                index.push_back(v);
                info.segment_strand.push_back(uint32_t(s));
                // Neighbour flags make Embree cut the joint spheres properly inside the tube.
                flags.push_back(uint8_t((v > b ? RTC_CURVE_FLAG_NEIGHBOR_LEFT : 0) |
                                        (v + 2 < e ? RTC_CURVE_FLAG_NEIGHBOR_RIGHT : 0)));
            }
        }
        if (index.empty()) continue;
        RTCGeometry geom = release.geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
        auto* vb = static_cast<glm::vec4*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                                   sizeof(glm::vec4), g.positions.size()));
        for (size_t v = 0; v < g.positions.size(); ++v) {
            float r = g.thickness.empty() ? radius : g.thickness[v];
            if (!finite(g.positions[v]) || !(r > 0.f && std::isfinite(r)))
                fail_file(gwhere, "vertex {} has a non-finite position or a non-positive radius", v);
            vb[v] = glm::vec4(g.positions[v], r) * scale_;
            bounds_.add(g.positions[v]);
        }
        auto* ib = static_cast<uint32_t*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(uint32_t), index.size()));
        std::copy(index.begin(), index.end(), ib);
        auto* fb = static_cast<uint8_t*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, 1, flags.size()));
        std::copy(flags.begin(), flags.end(), fb);
        info.vertices = vb;
        info.segment_vertex = std::move(index);
        info.user = std::make_unique<CurveUserData>(
            CurveUserData{info.segment_strand.data(), info.segment_vertex.data(), info.vertices});
        rtcSetGeometryUserData(geom, info.user.get());
        rtcSetGeometryIntersectFilterFunction(geom, skip_strand_filter);
        rtcSetGeometryOccludedFilterFunction(geom, skip_strand_filter);
        rtcCommitGeometry(geom);
        uint32_t id = rtcAttachGeometry(scene_, geom);
        rtcReleaseGeometry(geom);
        release.geom = nullptr;
        if (id != geoms_.size()) fail_file(gwhere, "unexpected Embree geometry id {}", id);
        segments_ += info.segment_vertex.size();
        geoms_.push_back(std::move(info));
    }

    for (size_t mi = 0; mi < assets.meshes.size(); ++mi) {
        const Mesh& m = assets.meshes[mi];
        const std::string mwhere = fmt::format("{}: meshes[{}] ({})", where, mi, m.name);
        if (m.indices.size() % 3 != 0) fail_file(mwhere, "index count {} is not a multiple of 3", m.indices.size());
        if (m.triangle_count() == 0) continue;
        for (uint32_t i : m.indices)
            if (i >= m.positions.size()) fail_file(mwhere, "index {} out of range ({} vertices)", i, m.positions.size());
        GeomInfo info{Hit::Kind::Mesh, uint32_t(mi)};
        info.indices = m.indices;
        info.normals = m.normals;
        if (info.normals.size() != m.positions.size()) info.normals.clear();  // faceted shading
        RTCGeometry geom = release.geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), m.positions.size()));
        for (size_t v = 0; v < m.positions.size(); ++v) {
            if (!finite(m.positions[v])) fail_file(mwhere, "vertex {} is not finite", v);
            const glm::vec3 p = m.positions[v] * scale_;
            vb[3 * v] = p.x, vb[3 * v + 1] = p.y, vb[3 * v + 2] = p.z;
            bounds_.add(m.positions[v]);
        }
        auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(uint32_t), m.triangle_count()));
        std::copy(m.indices.begin(), m.indices.end(), ib);
        rtcCommitGeometry(geom);
        uint32_t id = rtcAttachGeometry(scene_, geom);
        rtcReleaseGeometry(geom);
        release.geom = nullptr;
        if (id != geoms_.size()) fail_file(mwhere, "unexpected Embree geometry id {}", id);
        triangles_ += m.triangle_count();
        geoms_.push_back(std::move(info));
    }
    rtcCommitScene(scene_);
    check_device(device_, where);
    release.done = true;
}

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
}

void EmbreeScene::init_context(FilterContext& ctx, SkipStrand skip) {
    rtcInitIntersectContext(&ctx.rtc);
    ctx.skip = skip;
}

Hit EmbreeScene::make_hit(const RTCRayHit& rh) const {
    Hit hit;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    const GeomInfo& info = geoms_[rh.hit.geomID];
    const glm::vec3 org(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z);
    const glm::vec3 dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
    const glm::vec3 wo = -glm::normalize(dir);
    hit.kind = info.kind;
    hit.t = rh.ray.tfar / scale_;  // exact: a power of two
    hit.geom_id = rh.hit.geomID;
    hit.prim_id = rh.hit.primID;
    hit.index = info.index;
    hit.p = (org + rh.ray.tfar * dir) / scale_;
    const glm::vec3 ng = safe_normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), wo);

    if (info.kind == Hit::Kind::Hair) {
        hit.strand = info.segment_strand[rh.hit.primID];
        hit.prim_id = info.segment_vertex[rh.hit.primID];
        const glm::vec4 a = info.vertices[hit.prim_id], b = info.vertices[hit.prim_id + 1];
        glm::vec3 t = safe_normalize(glm::vec3(b) - glm::vec3(a), glm::vec3(1, 0, 0));
        // z: the viewer's direction projected perpendicular to the fibre; h is where the
        // surface normal's perpendicular part lies along y (a point at offset h across a
        // circle of radius 1 has normal (h, sqrt(1-h^2)) in (y, z)). Embree's round-curve
        // normal matches the hit offset to 4e-4 (DESIGN.md).
        glm::vec3 z = wo - glm::dot(wo, t) * t;
        if (glm::dot(z, z) < 1e-12f) {  // looking along the fibre: any perpendicular frame
            glm::vec3 u, v;
            orthonormal_basis(t, u, v);
            z = u;
        }
        z = glm::normalize(z);
        glm::vec3 y = glm::cross(z, t);
        glm::vec3 n_perp = safe_normalize(ng - glm::dot(ng, t) * t, z);
        hit.x = t, hit.y = y, hit.z = z;
        hit.ng = ng;
        hit.h = glm::clamp(glm::dot(n_perp, y), -1.f, 1.f);
    } else {
        float sign = glm::dot(ng, dir) > 0.f ? -1.f : 1.f;  // face the incoming ray
        hit.ng = sign * ng;
        glm::vec3 ns = ng;
        if (!info.normals.empty()) {
            const uint32_t* tri = &info.indices[3 * size_t(rh.hit.primID)];
            float u = rh.hit.u, v = rh.hit.v;
            ns = safe_normalize((1.f - u - v) * info.normals[tri[0]] + u * info.normals[tri[1]] +
                                    v * info.normals[tri[2]],
                                ng);
            if (glm::dot(ns, ng) < 0.f) ns = -ns;  // normals wound opposite to the triangle
        }
        hit.z = sign * ns;
        orthonormal_basis(hit.z, hit.x, hit.y);
    }
    return hit;
}

RTCRayHit make_rayhit(const glm::vec3& o, const glm::vec3& d, float tnear, float tfar) {
    RTCRayHit rh;
    rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.time = 0.f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

RTCRayHit EmbreeScene::embree_ray(const glm::vec3& o, const glm::vec3& d, float tnear, float tfar) const {
    return make_rayhit(o * scale_, d, tnear * scale_, tfar * scale_);
}

Hit EmbreeScene::intersect(const glm::vec3& o, const glm::vec3& d, float tnear, float tfar, SkipStrand skip) const {
    FilterContext ctx;
    init_context(ctx, skip);
    RTCRayHit rh = embree_ray(o, d, tnear, tfar);
    rtcIntersect1(scene_, &ctx.rtc, &rh);
    return make_hit(rh);
}

bool EmbreeScene::occluded(const glm::vec3& o, const glm::vec3& d, float tnear, float tfar, SkipStrand skip) const {
    FilterContext ctx;
    init_context(ctx, skip);
    RTCRay ray = embree_ray(o, d, tnear, tfar).ray;
    rtcOccluded1(scene_, &ctx.rtc, &ray);
    return ray.tfar < 0.f;  // Embree sets tfar to -inf on a hit
}

}  // namespace strandlab
