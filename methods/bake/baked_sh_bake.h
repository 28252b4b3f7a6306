// The offline half of baked-sh: Embree traces `rays` stratified directions from every hair
// vertex against all strands (its own strand skipped) and the meshes, counts fibre
// crossings along the whole ray, and fits n(direction) to the chosen basis (real SH by default;
// methods/bake/baked_basis_fit.h, methods/baked_sh.h).
#pragma once
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "methods/baked_sh.h"
#include "methods/reference/embree_scene.h"

namespace strandlab {

struct BakeStats {
    uint64_t rays = 0, miss_rays = 0, mesh_rays = 0, crossings = 0;
    double build_s = 0, trace_s = 0;
    double rays_per_s() const { return trace_s > 0 ? double(rays) / trace_s : 0.0; }
};

// What one ray sees: fibre crossings before the first mesh hit, and whether it hit a mesh.
struct RayCrossings {
    uint32_t hair = 0;
    bool mesh = false;
    bool miss() const { return hair == 0 && !mesh; }
};

// The context filter that counts crossings needs RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION
// (Debian's Embree asserts it); EmbreeScene does not set it, so this sets it and commits
// the scene again (a second BVH build).
void enable_crossing_counts(EmbreeScene& scene);

// Counts the fibres a ray crosses (entries into fibre tubes, so a tube reported at its
// front and back surface counts once) before the first mesh hit, skipping `skip` (the
// strand the ray leaves) and mesh hits closer than `mesh_clearance` (scene units: a root
// vertex lies within its fibre's radius of the scalp it grows from). `d` is a unit vector.
RayCrossings count_crossings(const EmbreeScene& scene, const glm::vec3& o, const glm::vec3& d, float mesh_clearance,
                             SkipStrand skip);

// The crossings past which t_fibre^n < floor: ln(floor) / ln(t_fibre), at least 1; +inf when
// floor is 0 (off) or the fibre passes everything (t_fibre >= 1).
float saturation_cap(float floor, float t_fibre);

// The value projected for one ray: crossings (+ mesh_crossings on a mesh hit), at most `cap`
// (saturation_cap of the vertex's groom), or -miss_bias for a ray that hits nothing.
float ray_value(const RayCrossings& c, const BakedShSettings& s, float cap = INFINITY);

// Direction `i` of `n` for a vertex: n equal-area bands in z (direction i uniform in band
// i: jittered z, golden-ratio spiral in phi with a per-vertex random phase), i.e. a
// stratified Fibonacci sphere; each band has area 4 pi / n, the (unbiased) MC weight.
// Direction n-1-i is the opposite of direction i (antithetic: less noise in L1).
glm::vec3 stratified_direction(uint32_t i, uint32_t n, uint64_t vertex, uint64_t seed);

// SH projection of samples f(d_i) with weight 4 pi / count: c_k += w f Y_k(d).
void sh_accumulate(uint32_t order, const glm::vec3& d, float f, float weight, float* c);

// Bakes every vertex of every groom (global vertex order: grooms in scene order), with
// `threads` TBB threads (0 = all) and a progress bar when `progress` is set.
BakedSh bake_baked_sh(const Scene& scene, const SceneAssets& assets, const BakedShSettings& s,
                      BakeStats* stats = nullptr, uint32_t threads = 0, bool progress = true);

// A world-space bake (frame 0) of `rest`'s hair as it is in another pose: `posed` has the same
// strands and mesh triangles, moved (e.g. skinned to some frame). Rays are traced in the posed
// geometry; with s.frame strand, each vertex's stratified set is turned into its frame in that
// pose (computed on the CPU from the rest binding), i.e. the rays the rest bake traced, turned
// with the hair, and projected on those world directions. The result carries `rest`'s hashes,
// so it renders with `scene`; being world space, its lookup involves no frame. It is the
// ground truth a rest bake turned at lookup is measured against, with the same rays, so the
// two differ only where the lookup's rotation is wrong (tests/methods/test_baked_sh_motion.cpp).
BakedSh bake_baked_sh_posed(const Scene& scene, const SceneAssets& rest, const SceneAssets& posed,
                            const BakedShSettings& s, BakeStats* stats = nullptr, uint32_t threads = 0);

// LOD experiment: the bake of the prefix of the first kept[g] strands of each groom alone,
// their radius scaled by sqrt(total / kept) as the LOD pass does. Its vertices are the
// first vertices of the full bake, so the two can be compared vertex by vertex.
BakedSh bake_baked_sh_prefix(const Scene& scene, const SceneAssets& assets, const BakedShSettings& s,
                             const std::vector<uint32_t>& kept, BakeStats* stats = nullptr, uint32_t threads = 0);

// The bakes keep the rays of the last bake in memory (up to 2^26 rays): a bake of the same
// traced geometry, rays, seed and frames (another basis, order, window, miss_bias or
// mesh_crossings) fits them again instead of tracing; the result is the same, only faster,
// and its bake_s still counts the reused trace. This drops them (tests).
void forget_traced_rays();

// The runtime method's in-process bake (OfflineServices::baked_sh_baker): bake_baked_sh
// on all cores, with a log line of what it measured.
BakedSh bake_baked_sh_in_process(const Scene& scene, const SceneAssets& assets, const BakedShSettings& s);
// `strandlab bake` of a configured baked-sh (OfflineServices::bakes[kBakedVisibilityBake]):
// bakes with the method's parameters on `threads` (0 = all) cores, writes `out` and returns
// the bake's statistics (OUT.json).
nlohmann::json bake_baked_sh_file(const VisibilityMethod& method, const Scene& scene, const SceneAssets& assets,
                                  const std::filesystem::path& out, uint32_t threads);

}  // namespace strandlab
