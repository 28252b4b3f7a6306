// Exact light visibility of every shading point: for each groom vertex and each light of
// frame_lights() (scene lights, the environment as its ENV_DIRECTIONS directions), a shadow
// ray through all strands and meshes counts the fibres it crosses; a mesh hit blocks it.
// Transmittance follows the one rule of pipeline/core/hair_material.h: n crossings of a
// groom's fibres keep fibre_transmittance(material)^n (per groom crossed, multiplied).
//
// This is the exact-visibility reference (DESIGN.md, "References"): the pipeline's own
// shading with this table in place of a back end's approximation.
#pragma once
#include <cstdint>
#include <vector>

#include "methods/reference/embree_scene.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/scene.h"
#include "shared/gpu_types.h"

namespace strandlab {

// Half of the 8-bit step of light_visibility: a transmittance below it packs to 0.
inline constexpr float kVisibilityStopBelow = 0.5f / 255.f;

struct VisibilityOptions {
    float frame = 0.f;      // scene time of the lights
    // A ray stops once its transmittance falls below this: further crossings only lower it,
    // and below half of the 8-bit step every method's light_visibility stores 0. The default
    // keeps the packed table exact while sparing the dense grooms' hundreds of crossings;
    // 0 counts every crossing (the float table then holds the full t^n).
    float stop_below = kVisibilityStopBelow;
    uint32_t threads = 0;   // 0: all hardware threads
    bool progress = false;  // progress bar on stderr
};

struct VisibilityStats {
    uint64_t rays = 0;       // shadow rays traced (vertex x shadow-casting light)
    uint64_t stopped = 0;    // rays that stopped early below VisibilityOptions::stop_below
    uint64_t queries = 0;    // rtcIntersect1 calls (a ray continues past every fibre it crosses)
    uint64_t crossings = 0;  // fibre crossings counted over all rays
    double build_s = 0.0;    // BVH build (0 when the caller passed an EmbreeScene)
    double time_s = 0.0;     // tracing only
    double rays_per_s() const { return time_s > 0.0 ? double(rays) / time_s : 0.0; }
};

// Transmittance per (vertex, light): value[v * light_count + l], v the GLOBAL vertex index
// (grooms concatenated in scene order, as the renderer's vertex buffer), l the index in
// frame_lights(). Lights that cast no shadows hold 1 (the shade pass ignores them).
struct VisibilityTable {
    uint32_t vertex_count = 0;
    uint32_t light_count = 0;
    std::vector<float> transmittance;
    float at(uint32_t v, uint32_t l) const { return transmittance[size_t(v) * light_count + l]; }
};

// Fibre crossings and mesh blocking of one shadow ray from `origin` towards `light`
// (directional: along -direction to infinity; point, spot: up to the light's position).
// Mesh hits closer than `mesh_clearance` (scene units) are ignored: a vertex on its fibre's
// axis is within the fibre's radius of the surface it grows from (a root on the scalp), and
// light from behind that surface still meets the rest of the closed mesh further along.
// `scene` and `assets` are those `es` was built from (fibre radii for the crossing rule).
// With `stop_below` > 0 and one fibre transmittance per groom in `fibre_t`, the ray stops
// as soon as the transmittance of the crossings counted so far is below `stop_below`
// (`stopped` is then set; the counts are those up to that point, blocked stays false).
struct ShadowRayResult {
    std::vector<uint32_t> crossings_per_groom;  // indexed by groom
    bool blocked = false;                        // a mesh lies between origin and light
    bool stopped = false;                        // stopped early below stop_below
    uint32_t queries = 0;
    uint32_t repeats = 0;                        // degenerate repeat hits of one segment stepped over
};
ShadowRayResult trace_shadow_ray(const EmbreeScene& es, const Scene& scene, const SceneAssets& assets,
                                 const glm::vec3& origin, const shader::LightGpu& light, SkipStrand skip = {},
                                 float mesh_clearance = 0.f, float stop_below = 0.f,
                                 const std::vector<float>* fibre_t = nullptr);

// The transmittance of that ray under the crossing rule, with one fibre transmittance per groom.
float shadow_transmittance(const ShadowRayResult& r, const std::vector<float>& fibre_t);

VisibilityTable compute_exact_visibility(const Scene& scene, const SceneAssets& assets, const VisibilityOptions& opt,
                                         VisibilityStats* stats = nullptr);
VisibilityTable compute_exact_visibility(const EmbreeScene& es, const Scene& scene, const SceneAssets& assets,
                                         const VisibilityOptions& opt, VisibilityStats* stats = nullptr);

// The scene as a frame of the pipeline left it, for the exact reference of that frame: every
// groom at `positions` (global vertex order, xyz of the renderer's `positions` buffer after
// skinning and simulation) and every mesh at `frame` (animate_mesh, as the skinning uploads
// it). Strands, radii and triangles are those of `assets` (the rest pose). Throws when
// `positions` has another vertex count.
SceneAssets posed_assets(const Scene& scene, const SceneAssets& assets, const std::vector<glm::vec4>& positions,
                         float frame);

// The table as the shade pass reads `light_visibility`: `stride` uints per vertex, light l
// in byte l % 4 of uint l / 4 (packUnorm4x8: round(255 x)); padding bytes are 255.
std::vector<uint32_t> pack_visibility(const VisibilityTable& table, uint32_t stride);

}  // namespace strandlab
