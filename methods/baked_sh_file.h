// The baked-sh data and its file: per vertex, the coefficients of the number of fibre
// crossings seen in each direction (the talk's "average number of scattering events") in one
// of the bases of shaders/methods/baked_basis.h (real SH by default), with miss rays stored as
// -miss_bias. Written by the offline bake (methods/bake/baked_sh_bake.h), read by the runtime
// (methods/baked_sh.h).
//
// File layout (little-endian), version 4:
//   char[8]  magic "SLBAKSH\0"
//   u32      version, order (sh 1..3, zonal 1..8, sg 0), coefficient count, rays per vertex
//   u32      frame: FRAME_* flags (shaders/methods/strand_frame.h) of the directions'
//            frame; 0 = world (always 0 for zonal). Version 1 files have no such field and
//            are world space.
//   u32      basis (BAKED_BASIS_*: 0 sh, 1 sg, 2 zonal), window (BAKED_WINDOW_*, sh only),
//            lobes (sg only, else 0); f32 sharpness (sg only, else 0). Versions 1 and 2
//            have none of these and are unwindowed SH.
//   f32      miss_bias, mesh_crossings
//   f32      saturate (the transmittance floor the crossings were capped at; 0 = none).
//            Versions 1 to 3 have none and are uncapped.
//   u64      seed, vertex count
//   f64      bake seconds (wall clock, informative)
//   char[16] scene hash (FNV-1a 64 of the scene JSON, hex; informative: camera, lights
//            and resolution do not change the bake)
//   u64      geometry hash (FNV-1a 64 of every groom vertex and radius and every mesh
//            position: what the bake depends on; must match the scene being rendered)
//   u32      groom count, then that many groom vertex counts (scene order)
//   u16      coefficients as IEEE half floats, vertex after vertex (count x vertices)
// Memory: 2 bytes per coefficient: SH 8 B per vertex at order 2 and 18 B at order 3; SG
// 2 (lobes + 1) B; zonal 2 order B.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/core/assets.h"
#include "pipeline/core/math.h"
#include "pipeline/core/scene.h"
#include "shaders/methods/baked_basis.h"

namespace strandlab {

// 2 added the frame, 3 the basis, 4 the saturation floor; version 1 (world frame) and 2
// files still load as SH, 1 to 3 as uncapped.
constexpr uint32_t kBakedShVersion = 4;
constexpr uint32_t kBakedShMaxOrder = shader::BAKED_SH_MAX_ORDER;

struct BakedSh {
    uint32_t basis = shader::BAKED_BASIS_SH;
    uint32_t order = 2;       // sh, zonal; 0 for sg
    uint32_t window = shader::BAKED_WINDOW_NONE;  // sh only
    uint32_t lobes = 0;       // sg only
    float sharpness = 0.f;    // sg only
    uint32_t rays = 0;
    uint32_t frame = 0;       // FRAME_* flags of the coefficients' frame (methods/baked_sh_frame.h); 0 = world
    float miss_bias = 0.f;
    float mesh_crossings = 0.f;
    float saturate = 0.f;     // transmittance floor of the crossings' cap; 0 = uncapped
    uint64_t seed = 0;
    double bake_s = 0.0;
    std::string scene_hash;   // 16 hex digits
    uint64_t geometry_hash = 0;
    std::vector<uint32_t> groom_vertices;  // per groom, scene order
    std::vector<uint16_t> coeffs;          // half floats, coefficient_count() per vertex

    uint32_t coefficient_count() const {
        return shader::baked_coeff_count(basis, basis == shader::BAKED_BASIS_SG ? lobes : order);
    }
    // The basis's size argument of baked_eval (order, or lobes for sg).
    uint32_t basis_size() const { return basis == shader::BAKED_BASIS_SG ? lobes : order; }
    uint64_t vertex_count() const;
    uint64_t bytes_per_vertex() const { return 2ull * coefficient_count(); }
};

// Real SH basis Y_k(d) for k < order^2 (d unit), in the usual order
// (l,m) = (0,0), (1,-1), (1,0), (1,1), (2,-2), (2,-1), (2,0), (2,1), (2,2).
// The GPU pass evaluates the same polynomials (shaders/methods/baked_sh_visibility.comp.glsl).
void sh_basis(uint32_t order, const glm::vec3& d, float* y);
// Sloan, "Stupid Spherical Harmonics (SH) Tricks" (GDC 2008), windowing against ringing:
// band l of an order-N expansion is scaled by Hanning (1 + cos(pi l / N)) / 2 or Lanczos
// sinc(l / N) = sin(pi l / N) / (pi l / N); the window's width is N, the first band not kept,
// so band 0 keeps 1 and the factors fall towards the truncation. No window: 1.
float sh_window_factor(uint32_t window, uint32_t order, uint32_t l);
// Clamped reconstruction: max(0, sum c_k Y_k(d)) (negative ringing lobes are cut).
float sh_eval_clamped(uint32_t order, const float* c, const glm::vec3& d);
// The GPU lookup's n for vertex v of `b` on the CPU: max(0, baked_eval) of its half-float
// coefficients, `d` in the bake's frame (sh, sg) or world (zonal), `t` the current tangent.
float baked_eval_clamped(const BakedSh& b, uint64_t v, const glm::vec3& d, const glm::vec3& t);
// Names of the BAKED_BASIS_* and BAKED_WINDOW_* values ("sh", "sg", "zonal"; "none",
// "hanning", "lanczos"), and the number of a name (count when unknown).
const char* baked_basis_name(uint32_t basis);
const char* baked_window_name(uint32_t window);
uint32_t baked_basis_from_name(const std::string& name);
uint32_t baked_window_from_name(const std::string& name);
// Why b's basis fields (basis, order, window, lobes, sharpness, and the frame for zonal) are
// not a valid combination; empty when they are. The file reader and writer check it.
std::string baked_basis_problem(const BakedSh& b);
// "sh order 3", "sh order 3 hanning", "sg 8 lobes sharpness 4", "zonal order 4".
std::string baked_basis_description(const BakedSh& b);

// FNV-1a 64 of scene.json.dump(), as 16 hex digits (the references use the same hash).
std::string baked_sh_scene_hash(const Scene& scene);
// FNV-1a 64 over every groom vertex position and radius and every mesh position.
uint64_t baked_sh_geometry_hash(const Scene& scene, const SceneAssets& assets);

void write_baked_sh(const std::filesystem::path& file, const BakedSh& b);
// Validates the header and every count against the file size; errors name the file.
BakedSh read_baked_sh(const std::filesystem::path& file);
// Checks the data fits the scene (groom count, vertex counts, geometry hash); errors name
// `where` (the file). A different scene hash alone is only logged.
void check_baked_sh(const BakedSh& b, const Scene& scene, const SceneAssets& assets, const std::string& where);

}  // namespace strandlab
