// A scene's assets as an Embree 3 scene: each groom one geometry of round linear curves
// (a tube of the fibre's radius with spherical joints), each mesh one triangle geometry.
//
// Rays leaving a fibre re-hit their own tube most of the time at any reasonable tnear
// (DESIGN.md, "References": 74% at tnear 0, 18% at 2r), so every query can name a strand
// to ignore; a per-geometry intersection filter rejects hits on it. Hits on hair carry
// the offset h across the fibre and the BSDF frame of hair_bsdf.h.
#pragma once
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <embree3/rtcore.h>

#include "pipeline/core/assets.h"
#include "pipeline/core/math.h"
#include "pipeline/core/scene.h"

namespace strandlab {

// Embree expects flush-to-zero and denormals-are-zero in every thread that traces
// (Embree manual, "Performance Recommendations"); call this once per thread or task.
void enable_ftz_daz();

// The user data of a curve geometry (rtcGetGeometryUserData; the filter functions read
// it): per segment (Embree's primID) its strand and first vertex, and the vertex buffer.
struct CurveUserData {
    const uint32_t* segment_strand;
    const uint32_t* segment_vertex;
    const glm::vec4* vertices;  // x, y, z, radius
};

// A ray (and an empty hit) for rtcIntersect1 from o along the unit direction d, as given
// (EmbreeScene::embree_ray scales it into the scene's Embree units).
RTCRayHit make_rayhit(const glm::vec3& o, const glm::vec3& d, float tnear = 0.f,
                      float tfar = std::numeric_limits<float>::infinity());

constexpr uint32_t kNoId = RTC_INVALID_GEOMETRY_ID;

// What a query ignores: the strand a ray leaves (geom_id of its groom, strand index).
struct SkipStrand {
    uint32_t geom_id = kNoId;
    uint32_t strand = kNoId;
};

struct Hit {
    enum class Kind { None, Hair, Mesh };
    Kind kind = Kind::None;
    float t = std::numeric_limits<float>::infinity();
    uint32_t geom_id = kNoId;
    uint32_t index = kNoId;    // groom index (Hair) or mesh index (Mesh), as in SceneAssets
    uint32_t prim_id = kNoId;  // Hair: the segment's first vertex (not Embree's primID, which counts segments); Mesh: triangle
    uint32_t strand = kNoId;   // Hair: strand index in its groom
    glm::vec3 p{0.f};          // hit point
    // Hair: BSDF frame (x tangent, z towards the viewer perpendicular to x, y = z cross x)
    // and h = offset across the fibre along y, in [-1,1], so h = sin(gamma_o).
    // Mesh: x, y tangents and z = shading normal, all facing the incoming ray; ng is the
    // geometric normal on the same side.
    glm::vec3 x{0.f}, y{0.f}, z{0.f}, ng{0.f};
    float h = 0.f;
    bool hit() const { return kind != Kind::None; }
    SkipStrand skip() const { return kind == Kind::Hair ? SkipStrand{geom_id, strand} : SkipStrand{}; }
};

class EmbreeScene {
public:
    // Radii: the groom's per-vertex thickness where present, else its material radius.
    // Keeps copies of what it needs: `assets` may go away afterwards.
    EmbreeScene(const Scene& scene, const SceneAssets& assets);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // Embree sees the scene multiplied by embree_scale(), a power of two that brings a scene
    // smaller than 0.25 (its bounds' largest side) up to that size, so that Embree's absolute
    // epsilons do not bite; 1 for larger scenes. intersect, occluded and make_hit take and
    // give scene units; a raw query on handle() needs embree_ray() and make_hit().
    float embree_scale() const { return scale_; }
    RTCRayHit embree_ray(const glm::vec3& o, const glm::vec3& d, float tnear = 0.f,
                         float tfar = std::numeric_limits<float>::infinity()) const;

    // Closest hit along o + t d (d need not be normalized; t is in units of |d|).
    Hit intersect(const glm::vec3& o, const glm::vec3& d, float tnear = 0.f,
                  float tfar = std::numeric_limits<float>::infinity(), SkipStrand skip = {}) const;
    // Any hit in (tnear, tfar)?
    bool occluded(const glm::vec3& o, const glm::vec3& d, float tnear = 0.f,
                  float tfar = std::numeric_limits<float>::infinity(), SkipStrand skip = {}) const;

    // Raw access for benchmarks: the Embree scene and a filter context for `skip`.
    RTCScene handle() const { return scene_; }
    struct FilterContext {
        RTCIntersectContext rtc;  // first member: Embree passes &rtc to the filter
        SkipStrand skip;
    };
    static void init_context(FilterContext& ctx, SkipStrand skip);
    // Fills the Hit of a finished rtcIntersect1 on an embree_ray (kind None if it missed).
    Hit make_hit(const RTCRayHit& rh) const;

    Bounds bounds() const { return bounds_; }
    size_t segment_count() const { return segments_; }
    size_t triangle_count() const { return triangles_; }

private:
    struct GeomInfo {
        Hit::Kind kind;
        uint32_t index;
        std::vector<uint32_t> segment_strand;  // Hair: primID -> strand (the filter's user data)
        std::vector<uint32_t> segment_vertex;  // Hair: primID -> the segment's first vertex (Embree's index buffer)
        std::unique_ptr<CurveUserData> user;   // Hair: the geometry's user data (a stable address)
        const glm::vec4* vertices = nullptr;   // Hair: Embree's vertex buffer (x,y,z,r)
        std::vector<glm::vec3> normals;        // Mesh: per-vertex shading normals
        std::vector<uint32_t> indices;         // Mesh: 3 per triangle
    };
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<GeomInfo> geoms_;  // by geomID
    Bounds bounds_;
    float scale_ = 1.f;  // scene units -> Embree's
    size_t segments_ = 0, triangles_ = 0;
};

}  // namespace strandlab
