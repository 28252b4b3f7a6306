// The scene file (see SCENE.md): one JSON description of a shot for every tool.
// Parsing is strict: unknown keys, wrong types and impossible values are errors that
// name the scene file and the key path (e.g. "hero.json: grooms[0].material.beta_m: ...").
#pragma once
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/math.h"

namespace strandlab {

// A value that may be animated over frames with keyframes [[frame, value], ...]
// (linear interpolation, held constant outside the keys).
template <typename T>
struct Animated {
    std::vector<std::pair<float, T>> keys;  // sorted by frame, at least one key
    Animated() = default;
    Animated(T v) { keys.push_back({0.f, v}); }
    T at(float frame) const;
    bool animated() const { return keys.size() > 1; }
};

struct Camera {
    Animated<glm::vec3> position{glm::vec3(0, 1.65f, 0.75f)};
    Animated<glm::vec3> target{glm::vec3(0, 1.62f, 0)};
    glm::vec3 up{0, 1, 0};
    float fov_y_deg = 30.f;
    float near = 0.01f;
    float far = 50.f;
};

enum class LightType { Directional, Point, Spot, Environment };

struct Light {
    LightType type = LightType::Directional;
    Animated<glm::vec3> direction{glm::vec3(0, -1, 0)};  // directional, spot: direction light travels
    Animated<glm::vec3> position{glm::vec3(0)};           // point, spot
    glm::vec3 color{1.f};
    float intensity = 1.f;
    float angle_deg = 30.f;  // spot: full cone angle
    bool shadows = true;     // false: casts no shadows (talk's rule: transmission path off)
};

struct Transform {
    glm::vec3 translate{0.f};
    glm::vec3 rotate_deg{0.f};  // XYZ Euler, applied X then Y then Z
    float scale = 1.f;
    glm::mat4 matrix() const;
};

// Head animation of a mesh (SCENE.md, `meshes[].animation`; needs the `skinning` effect):
// a rigid joint rotation about `pivot` (the head joint: what the simulation sees) plus a
// skinned neck bend: a vertex's weight on the joint rises from 0 at height blend.x to 1 at
// blend.y (rest-pose world y), so the neck bends and the skull turns rigidly.
struct MeshAnimation {
    glm::vec3 pivot{0.f};
    Animated<glm::vec3> rotate_deg{glm::vec3(0.f)};  // XYZ Euler, like Transform
    glm::vec2 blend{0.f, 0.f};                       // weight 0 below blend.x, 1 above blend.y
};

struct MeshDesc {
    std::string name;
    std::optional<MeshAnimation> animation;
    std::string procedural;               // "head", "plane" (a floor), "shoulders", or empty
    std::filesystem::path file;           // resolved against the scene's folder
    Transform transform;
    glm::vec3 albedo{0.55f, 0.42f, 0.36f};
};

struct HairMaterial {
    float melanin = 0.5f;           // eumelanin concentration (Chiang 2016, section 4.3)
    float melanin_redness = 0.f;    // pheomelanin share in [0,1]
    std::optional<glm::vec3> sigma_a;  // absorption per unit radius, overrides melanin
    float beta_m = 0.3f;            // longitudinal roughness [0,1]
    float beta_n = 0.3f;            // azimuthal roughness [0,1]
    float alpha_deg = 2.f;          // cuticle tilt
    float eta = 1.55f;
    float radius = 4e-5f;           // fibre radius in scene units
    glm::vec3 lobe_scale{1.f};      // artist scalars for R, TT, TRT
    // Dual scattering in the real-time shading (shaders/shared/dual_scattering.h); the
    // references ignore it (the path tracer scatters for real). On by default, chosen on the
    // training scenes (results/dual-scattering/README.md: mean FLIP against the path tracer
    // 5% lower, relMSE 1% lower, over small, small-backlit, small-light and training-long).
    // Zinke et al. 2008's densities.
    bool dual_scattering = true;
    float ds_forward_density = 0.7f;
    float ds_back_density = 0.7f;
};

struct ProceduralGroom {
    std::string style = "straight";  // straight, wavy, curly, fur, beard, eyebrows
    uint32_t strands = 4096;
    uint32_t segments = 16;
    float length = 0.2f;
    uint64_t seed = 1;
};

struct Followers {
    uint32_t per_guide = 0;   // 0: no followers
    float radius = 0.004f;    // scene units
    uint64_t seed = 1;
};

struct GroomDesc {
    std::string name;
    std::string attach_to;                     // mesh name, or empty
    std::optional<ProceduralGroom> procedural;
    std::filesystem::path file;                // .hair, .tfx, .data
    float scale = 1.f;                         // applied to file grooms before transform
    Transform transform;                       // applied after scale
    Followers followers;
    HairMaterial material;
    // Facial hair (beard, eyebrows) is composed before the head hair of the same character
    // (`composition.facial_first`). Default: true for the procedural beard and eyebrows styles.
    bool facial = false;
};

// Where the simulation's substeps keep a strand's state (SimulationParams::state).
// Wavefront: several lanes a strand, one substep each (shaders/stages/simulate_wavefront.glsl).
enum class SimState : uint32_t { Global = 0, Workgroup = 1, Private = 2, Wavefront = 3 };
// `simulation.state`'s values, indexed by SimState.
inline constexpr const char* kSimStateNames[] = {"global", "workgroup", "private", "wavefront"};

// `simulation` (SCENE.md): parameters of the DFTL hair simulation (Mueller et al. 2012).
struct SimulationParams {
    uint32_t substeps = 4;          // solver steps per frame
    float damping = 0.9f;           // s_damping of the DFTL velocity correction, [0, 1]
    float air_drag = 1.0f;          // velocity decay per second (1/s)
    glm::vec3 gravity{0.f, -9.81f, 0.f};
    float frame_rate = 24.f;        // frames per second (time step = 1 / frame_rate)
    float collision_margin = 0.002f;  // particles are kept this far outside the head SDF (m)
    uint32_t sdf_resolution = 64;   // voxels along the longest axis of the SDF grid
    uint32_t density_resolution = 64;  // voxel density grid output (0: none)
    std::filesystem::path sdf_file;  // a baked dense SDF (`strandlab bake-sdf`); empty: build at load
    // Where the substeps keep a strand's state (the same result; shaders/stages/simulate.glsl).
    // Workgroup memory: on an H200 1.8x faster for head_turn's 8,192 strands but 2.8x slower
    // for hero's 65,536 (29.6 KB per 32-strand workgroup limits occupancy;
    // results/perf/h200-2026-12-20/).
    // Private arrays with the SDF from its image: chosen on the training scene training-long on
    // an H100 (0.159 ms against 0.360 for global memory and the buffer; on hero 0.728 against
    // 1.175; results/perf/h100-2026-12-23c/). The wavefront since 2026-12-24, chosen on
    // training-long on an H200: 0.195 ms against 0.434 for the private arrays of 07296f7 (on
    // hero 0.340 against 0.614; results/perf/h200-2026-12-24b/).
    SimState state = SimState::Wavefront;
    // The wavefront's lanes a strand at most (0: the largest power of two within the substeps,
    // 8 and the subgroup). Fewer lanes run the substeps in more rounds with fewer warps: on
    // an H200 2 lanes take hero 0.558 ms against 0.350 (results/perf/h200-2026-12-24d/).
    uint32_t wavefront_lanes = 0;
    bool sdf_image = true;  // the head SDF from a 3D image, the texture unit's trilinear filter
    // Skip collisions the SDF's Lipschitz bound rules out (the same result; shaders/stages/simulate.glsl).
    // Off: on an H100 it is 1.06x slower on training-long, 0.99x on hero (results/perf/h100-2026-12-23c/).
    bool collision_skip = false;
    // Newton steps of a collision at most, and how far inside the margin (a fraction of it) a
    // pushed-out vertex may stay without another step (shaders/stages/simulate.glsl's collide).
    // Tolerance 0.05, chosen on training-long: as close to converged collisions (8 steps) as
    // no tolerance (HDR-FLIP 0.0217 against 0.0209 after 12 frames on lavapipe,
    // results/training/sim-collisions/) at 0.76x the time on an H200 (0.055 against 0.072 ms;
    // hero 0.314 against 0.323, results/perf/h200-2026-12-24f/). One step (0.051 ms) moved
    // further from them (0.0324).
    uint32_t collision_steps = 3;
    float collision_tolerance = 0.05f;
    // The SDF grid holds each voxel's gradient beside its distance (DenseSdf::with_gradient): a
    // collision step takes one sample instead of seven (central differences). Image or buffer.
    // Off: with the wavefront on an H200 0.201 against 0.195 ms on training-long, 0.412 against
    // 0.340 on hero (the RGBA32F texels cost more than the fetches they save;
    // results/perf/h200-2026-12-24b/); timed again at full speed, 0.081 against 0.081 on
    // training-long (results/perf/h200-2026-12-24d/: light frames after --warmup-s 2 ran slow).
    bool sdf_gradient = false;
    // With sdf_image: the image holds 16-bit floats (R16F, or RGBA16F with sdf_gradient), half
    // its bytes; 64-bit texels filter at twice the rate of RGBA32F's 128-bit ones on most GPUs.
    // Off: without the gradient no faster on an H200 (hero 0.340 against 0.344 / 0.340 ms;
    // results/perf/h200-2026-12-24c/). With it, at full speed, 0.81x on training-long (0.065
    // against 0.081 ms) and the same on hero (results/perf/h200-2026-12-24d/), but after 12
    // frames of contact on training-long its image is further from converged collisions
    // (HDR-FLIP 0.0278 against the defaults' 0.0217, results/training/sim-collisions/).
    bool sdf_half = false;
};

// `wind` (SCENE.md; needs the `wind` effect): an acceleration field on the hair.
struct Wind {
    Animated<glm::vec3> direction{glm::vec3(1.f, 0.f, 0.f)};
    Animated<float> strength{1.f};  // acceleration, m/s^2
    float turbulence = 0.3f;        // relative strength of the gusts (smooth noise), >= 0
    float frequency = 4.f;          // spatial frequency of the gusts (1/m)
};

// `motion_vectors` (SCENE.md; needs the `motion-vectors` effect).
struct MotionVectorParams {
    bool full_precision = false;  // false: the talk's 2 x 16-bit cache; true: 2 x float32
};

// `skin_shadows` (effect `skin-shadows`): the ray-march of hair shadows, AO and SO on the meshes.
struct SkinShadowParams {
    uint32_t steps = 32;            // samples per grid crossed towards a light (and for SO)
    uint32_t ao_directions = 8;     // cosine-distributed AO directions (0: no AO)
    uint32_t ao_steps = 8;          // samples per AO direction
    float ao_distance = 0.05f;      // AO ray length (scene units)
    float start_offset = 1.0f;      // voxels skipped off the surface (the roots' own deposit)
    uint32_t grid_resolution = 128; // own grid (when no one else builds one): voxels along the longest axis
};

// Level of detail (effect `lod`; the talk, "LOD"): quality cap, screen budget, global cap.
struct LodSettings {
    uint32_t max_strands = 65536;     // quality setting: strands a model keeps at most
    uint32_t min_strands = 1000;      // models with at most this many strands are never reduced
    float tile_budget = 2000.f;       // segments per 64x64-pixel tile of the model's screen area
    uint64_t global_cap = 2000000;    // segments over all models, reduced proportionally
    float skip_distance = 0.f;        // farther models draw every other vertex; 0: never
};

// The hat of effect `hat-culling`: an exclusion box (culls hair inside it) minus a
// preserving sphere (keeps hair right under the hat), in world space. `worn` > 0.5 puts it
// on; `center` (and `worn`) animate so the hat goes on and off over frames.
struct Hat {
    Animated<glm::vec3> center{glm::vec3(0.f)};
    glm::vec3 half_extents{0.1f};
    glm::vec3 rotate_deg{0.f};            // box orientation, XYZ Euler like transforms
    glm::vec3 sphere_offset{0.f};         // sphere centre relative to the box centre (world axes)
    float sphere_radius = 0.f;
    Animated<float> worn{1.f};
};

// A sculpted shadow proxy (the talk's "very simple sculpted shadow proxy with inverted
// faces, that we draw into shadow maps"): a closed mesh with outward-facing triangles that
// stands in for a groom in the shadow maps, replacing the one generated from its strands.
struct ShadowProxyDesc {
    std::string groom;             // the groom it stands for (a name in `grooms`)
    std::filesystem::path file;    // .obj (.ply in the full binary), resolved against the scene's folder
    Transform transform;           // applied to the file's vertices
};

// `shadow_maps` (effect `shadow-maps`; SCENE.md): one depth map per shadow-casting directional
// light, cast into by the meshes and by each groom's shadow proxy, read with PCF by mesh_shade.
struct ShadowMapSettings {
    uint32_t resolution = 1024;    // texels per side of each map
    uint32_t pcf_radius = 1;       // (2r+1)^2 nearest-texel taps
    float normal_offset = 1.5f;    // receiver offset along its normal, in texels (acne)
    std::string hair = "proxy";    // "proxy": grooms cast through their proxies; "none": meshes only
    float proxy_voxel = 0.01f;     // voxel edge of the generated proxies (scene units)
    uint32_t proxy_dilate = 1;     // voxels the strands' envelope is grown by
    std::vector<ShadowProxyDesc> proxies;  // sculpted proxies replacing generated ones
};

// A transparent object besides hair (key `transparents`; issue 11, the talk's "Composition"):
// a glass pane or a particle system, drawn with the hair models in one back-to-front pass.
// Both are unlit: each shows `color` with coverage `opacity` (a thin emissive, absorbing
// layer); they cast no shadows and the hair's lighting does not see them. The path tracer
// renders the same layers on every path segment (methods/reference/path_tracer.cpp).
struct TransparentDesc {
    enum class Type { Glass, Particles };
    std::string name;
    Type type = Type::Glass;
    glm::vec3 color{1.f};
    float opacity = 0.5f;          // in [0, 1]
    float sort_bias = 0.f;         // metres added to its sort distance (positive: drawn earlier)
    // Glass: a rectangle of `size` in its local XY plane around `center`, turned by rotate_deg.
    glm::vec3 center{0.f};
    glm::vec2 size{1.f};
    glm::vec3 rotate_deg{0.f};
    // Particles: `count` camera-facing disks of `radius` at uniform random points of the box
    // center +- extent (from `seed`), opacity falling off to the rim; soft-blended over what
    // lies within `softness` metres behind them (0: a hard depth test).
    glm::vec3 extent{0.1f};
    uint32_t count = 32;
    float radius = 0.03f;
    float softness = 0.05f;
    uint64_t seed = 1;

    uint32_t quad_count() const { return type == Type::Glass ? 1u : count; }  // quads it draws
};

// `composition` (SCENE.md): the talk's sorting heuristics for hair among transparents.
struct CompositionSettings {
    // Metres added to every hair model's sort distance: the talk biases hair by half a metre
    // so that soft particles near the hair are drawn after it and fade against its depth.
    float hair_bias = 0.5f;
    bool facial_first = true;       // facial hair before the head hair of the same character
    float hair_depth_alpha = 0.5f;  // hair writes its depth where its alpha reaches this
};

struct Scene {
    std::filesystem::path path;    // the scene file, for messages and relative paths
    std::string name;
    std::string units = "meters";
    glm::ivec2 resolution{1920, 1080};
    uint32_t frames = 1;
    Camera camera;
    std::vector<MeshDesc> meshes;
    std::vector<GroomDesc> grooms;
    std::vector<Light> lights;
    std::vector<std::string> effects;
    SimulationParams simulation;
    std::optional<Wind> wind;
    MotionVectorParams motion_vectors;
    LodSettings lod;               // key `lod` (optional)
    std::optional<Hat> hat;        // key `hat` (optional; needed by hat-culling)
    ShadowMapSettings shadow_maps; // key `shadow_maps` (optional; only with the shadow-maps effect)
    SkinShadowParams skin_shadows; // key `skin_shadows` (optional; only with the skin-shadows effect)
    std::vector<TransparentDesc> transparents;  // key `transparents` (optional)
    CompositionSettings composition;            // key `composition` (optional)
    nlohmann::json json;           // the document after overrides (recorded in outputs)

    bool has_effect(const std::string& e) const;
    // What the listed effects do to a frame (one table in scene.cpp maps names to traits).
    struct FrameTraits traits() const;
};

// What a scene's effects do to its frames, for the effects, methods and commands that adapt
// to them: they ask for a trait, never for an effect by name.
struct FrameTraits {
    bool roots_skinned = false;      // the roots follow the skinned meshes (skinning)
    bool hair_simulated = false;     // the simulation moves the strands (simulation; wind needs it)
    bool wind = false;               // wind drives the simulation
    bool occlusion_culling = false;  // segments behind the opaque depth are culled
    bool hat_culling = false;        // segments inside the hat are culled
    bool skin_shadows = false;       // the hair's shadow on the skin comes from the density volume
    bool hair_moves() const { return roots_skinned || hair_simulated; }
    bool culls() const { return occlusion_culling || hat_culling; }
};

// Effects a scene may list (DESIGN.md); anything else is an error. The same table gives
// their traits.
const std::vector<std::string>& known_effects();

// Reads and validates a scene. `overrides` are "key.path=value" strings (--set), applied
// to the JSON before validation; values parse as JSON, else as a comma list of numbers,
// else as a string. Throws strandlab::Error naming the file and key on any problem.
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// Same, from a JSON document already in memory (tests); `where` names it in messages.
Scene parse_scene(const nlohmann::json& doc, const std::filesystem::path& where,
                  const std::vector<std::string>& overrides = {});

// Applies one "a.b[2].c=value" override to a JSON document.
void apply_override(nlohmann::json& doc, const std::string& assignment, const std::string& where);

// Camera matrices at a frame, for the scene's aspect ratio (Vulkan clip space, y down, z in [0,1]).
struct CameraMatrices {
    glm::mat4 view, proj, view_proj;
    glm::vec3 eye;
};
CameraMatrices camera_matrices(const Scene& s, float frame);

// A light evaluated at a frame (direction normalized, pointing FROM the light).
struct LightAt {
    LightType type;
    glm::vec3 direction, position, radiance;  // radiance = color * intensity
    float cos_half_angle;
    bool shadows;
};
LightAt light_at(const Light& l, float frame);

}  // namespace strandlab
