// Hard cases that mean something (issues 4 and 13): scenes where visibility is hard to get
// right or numerically fragile, each rendered with every visibility method. One test per
// (case, method), HardCases/HardCase.Method/<case>__<method>, checks that
//   - every pixel and every shaded vertex is finite;
//   - no vertex is shaded brighter than without shadowing or below 0 (transmittance in
//     [0, 1]; an unclamped negative SH reconstruction would brighten it);
//   - the image is closer to the exact-visibility reference than unshadowed's (relMSE), and
//     unshadowed itself is far from it (the case shadows something);
//   - that error is within 1.5x of the value measured on lavapipe (kMeasured below).
// One test per case, HardCases/HardCaseScene.IsWhatItSays/<case>, checks that the scene is
// the hard case its name says (the strands do cross the near plane, the atlas does
// overflow, ...). A case's scene, assets and its unshadowed and exact renders are made once
// and shared by its tests; tests/CMakeLists.txt runs the whole suite as one ctest process so
// that they are.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <memory>
#include <optional>

#include <unistd.h>

#include "methods/reference/commands.h"
#include "methods/reference/metrics.h"
#include "methods/visibility_method.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/core/rng.h"
#include "pipeline/renderer.h"

using namespace strandlab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------
// relMSE against the exact-visibility reference: the value measured and its bound (1.5x the
// measurement, rounded down to two significant digits). Measured with this suite on Mesa
// 22.3.6 lavapipe (llvmpipe, LLVM 15.0.6, 256 bits) on the 2-core AMD EPYC CI machine,
// Debian 12, Release build, `STRANDLAB_VALIDATION=1 build/tests/test_methods
// --gtest_filter='HardCases*'`, and for groom_4m_segments with STRANDLAB_HARD_CASES_SLOW=1
// as well; each test prints "measured {case, method}, {value}". Two runs gave the same
// values. Re-measure after changing a case or a method; a method added later needs rows here
// (STRANDLAB_HARD_CASES_PARAMS measures other parameters than the defaults).
// probes' rows were re-measured on 2026-12-25 for its cones (`cone` 0.74, 12 steps; lower on
// 14 of 17 cases, higher on very_thick_strands, camera_very_close and light_along_strands;
// groom_4m_segments, re-run with STRANDLAB_HARD_CASES_SLOW=1 the same day: 100 -> 1.46).
// volume-raymarch's rows were re-measured on 2026-12-25 for its environment far field
// (`environment_near` 2, cells of 2 voxels: higher on 11 of 17 cases, by at most 18 %:
// camera_very_far 0.000153 -> 0.000181, very_thick_strands 0.0134 -> 0.0149, atlas_overflow
// 0.00514 -> 0.00575; lower on very_thin_strands 0.00335 -> 0.00288 and four others, and on
// groom_4m_segments, with STRANDLAB_HARD_CASES_SLOW=1, 0.0448 -> 0.0103).
struct Bound {
    double measured, bound;
};
const std::map<std::pair<std::string, std::string>, Bound> kMeasured = {
    {{"light_behind_hair", "unshadowed"}, {6.66, 9.9}},
    {{"light_behind_hair", "baked-sh"}, {0.221, 0.33}},
    {{"light_behind_hair", "volume-raymarch"}, {0.198, 0.29}},
    {{"light_behind_hair", "deep-opacity"}, {0.0182, 0.027}},
    {{"light_behind_hair", "probes"}, {1.28, 1.9}},

    {{"grazing_light", "unshadowed"}, {0.0488, 0.073}},
    {{"grazing_light", "baked-sh"}, {0.00446, 0.0066}},
    {{"grazing_light", "volume-raymarch"}, {0.00432, 0.0064}},
    {{"grazing_light", "deep-opacity"}, {0.00261, 0.0039}},
    {{"grazing_light", "probes"}, {0.00791, 0.011}},

    {{"light_inside_groom", "unshadowed"}, {0.0519, 0.077}},
    {{"light_inside_groom", "baked-sh"}, {0.0107, 0.016}},
    {{"light_inside_groom", "volume-raymarch"}, {0.00556, 0.0083}},
    {{"light_inside_groom", "deep-opacity"}, {0.00309, 0.0046}},
    {{"light_inside_groom", "probes"}, {0.0112, 0.016}},

    {{"degenerate_strands", "unshadowed"}, {0.0246, 0.036}},
    {{"degenerate_strands", "baked-sh"}, {0.00238, 0.0035}},
    {{"degenerate_strands", "volume-raymarch"}, {0.0117, 0.017}},
    {{"degenerate_strands", "deep-opacity"}, {0.00253, 0.0037}},
    {{"degenerate_strands", "probes"}, {0.00423, 0.0063}},

    {{"single_strand", "unshadowed"}, {0.23, 0.34}},
    {{"single_strand", "baked-sh"}, {0.0924, 0.13}},
    {{"single_strand", "volume-raymarch"}, {0.158, 0.23}},
    {{"single_strand", "deep-opacity"}, {5.95e-10, 8.9e-10}},
    {{"single_strand", "probes"}, {0.188, 0.28}},

    {{"very_thin_strands", "unshadowed"}, {0.0556, 0.083}},
    {{"very_thin_strands", "baked-sh"}, {0.0135, 0.02}},
    {{"very_thin_strands", "volume-raymarch"}, {0.00288, 0.0043}},
    {{"very_thin_strands", "deep-opacity"}, {0.00171, 0.0025}},
    {{"very_thin_strands", "probes"}, {0.00973, 0.014}},

    {{"very_thick_strands", "unshadowed"}, {4.08, 6.1}},
    {{"very_thick_strands", "baked-sh"}, {0.018, 0.027}},
    {{"very_thick_strands", "volume-raymarch"}, {0.0149, 0.022}},
    {{"very_thick_strands", "deep-opacity"}, {0.11, 0.16}},
    {{"very_thick_strands", "probes"}, {0.0266, 0.039}},

    {{"extremely_dense", "unshadowed"}, {1.97, 2.9}},
    {{"extremely_dense", "baked-sh"}, {0.00451, 0.0067}},
    {{"extremely_dense", "volume-raymarch"}, {0.00159, 0.0023}},
    {{"extremely_dense", "deep-opacity"}, {0.000948, 0.0014}},
    {{"extremely_dense", "probes"}, {0.0198, 0.029}},

    {{"sh_ringing_one_sided_occluder", "unshadowed"}, {0.175, 0.26}},
    {{"sh_ringing_one_sided_occluder", "baked-sh"}, {0.0284, 0.042}},
    {{"sh_ringing_one_sided_occluder", "volume-raymarch"}, {0.0125, 0.018}},
    {{"sh_ringing_one_sided_occluder", "deep-opacity"}, {0.0071, 0.01}},
    {{"sh_ringing_one_sided_occluder", "probes"}, {0.0164, 0.024}},

    {{"camera_very_close", "unshadowed"}, {1.01, 1.5}},
    {{"camera_very_close", "baked-sh"}, {0.0352, 0.052}},
    {{"camera_very_close", "volume-raymarch"}, {0.0479, 0.071}},
    {{"camera_very_close", "deep-opacity"}, {0.0141, 0.021}},
    {{"camera_very_close", "probes"}, {0.0211, 0.031}},

    {{"camera_very_far", "unshadowed"}, {0.00186, 0.0027}},
    {{"camera_very_far", "baked-sh"}, {0.000419, 0.00062}},
    {{"camera_very_far", "volume-raymarch"}, {0.000181, 0.00027}},
    {{"camera_very_far", "deep-opacity"}, {0.000144, 0.00021}},
    {{"camera_very_far", "probes"}, {0.000394, 0.00059}},

    {{"far_from_origin", "unshadowed"}, {0.0472, 0.07}},
    {{"far_from_origin", "baked-sh"}, {0.00456, 0.0068}},
    {{"far_from_origin", "volume-raymarch"}, {0.00398, 0.0059}},
    {{"far_from_origin", "deep-opacity"}, {0.00247, 0.0037}},
    {{"far_from_origin", "probes"}, {0.00782, 0.011}},

    {{"strands_crossing_near_plane", "unshadowed"}, {0.703, 1.0}},
    {{"strands_crossing_near_plane", "baked-sh"}, {0.058, 0.087}},
    {{"strands_crossing_near_plane", "volume-raymarch"}, {0.0324, 0.048}},
    {{"strands_crossing_near_plane", "deep-opacity"}, {0.0233, 0.034}},
    {{"strands_crossing_near_plane", "probes"}, {0.0346, 0.051}},

    {{"light_along_strands", "unshadowed"}, {0.22, 0.33}},
    {{"light_along_strands", "baked-sh"}, {0.0504, 0.075}},
    {{"light_along_strands", "volume-raymarch"}, {0.0167, 0.025}},
    {{"light_along_strands", "deep-opacity"}, {0.00184, 0.0027}},
    {{"light_along_strands", "probes"}, {0.0174, 0.026}},

    // Re-measured after the downscaled strand-width fix (shaders/shared/atlas_math.h): thin
    // strands that vanished at 4x are drawn, so every method differs more from exact.
    {{"atlas_overflow", "unshadowed"}, {0.0619, 0.092}},
    {{"atlas_overflow", "baked-sh"}, {0.00525, 0.0078}},
    {{"atlas_overflow", "volume-raymarch"}, {0.00575, 0.0086}},
    {{"atlas_overflow", "deep-opacity"}, {0.00279, 0.0041}},
    {{"atlas_overflow", "probes"}, {0.0115, 0.017}},

    {{"scene_scale_micrometre", "unshadowed"}, {0.0455, 0.068}},
    {{"scene_scale_micrometre", "baked-sh"}, {0.00436, 0.0065}},
    {{"scene_scale_micrometre", "volume-raymarch"}, {0.00403, 0.006}},
    {{"scene_scale_micrometre", "deep-opacity"}, {0.00216, 0.0032}},
    {{"scene_scale_micrometre", "probes"}, {0.00736, 0.011}},

    {{"scene_scale_kilometre", "unshadowed"}, {0.0454, 0.068}},
    {{"scene_scale_kilometre", "baked-sh"}, {0.00432, 0.0064}},
    {{"scene_scale_kilometre", "volume-raymarch"}, {0.00402, 0.006}},
    {{"scene_scale_kilometre", "deep-opacity"}, {0.00251, 0.0037}},
    {{"scene_scale_kilometre", "probes"}, {0.00734, 0.011}},

    {{"groom_4m_segments", "unshadowed"}, {4.41e3, 6.6e3}},
    {{"groom_4m_segments", "volume-raymarch"}, {0.0103, 0.015}},
    {{"groom_4m_segments", "deep-opacity"}, {0.00777, 0.011}},
    {{"groom_4m_segments", "probes"}, {1.46, 2.1}},
    // groom_4m_segments, baked-sh: never run (its bake, see slow_cases_enabled).
};

// A case shadows something when unshadowed's error is at least this (relMSE 1e-3: about 3%
// RMS relative error over the frame, background included).
constexpr double kMeaningful = 1e-3;

// The groom of more segments than the LOD's global cap (LodSettings::global_cap, 2M).
constexpr uint32_t kBigStrands = 125000, kBigSegments = 32;  // 4.0M segments, 4.125M vertices

// The exact reference of the 4M-segment groom and the baked-sh bake of it are too slow for
// CI on 2 cores. Measured here: the exact trace of its one light 70-140 s (4.1M rays; the
// base scene's 9 lights would take 9 times that), the bake about 11 minutes per ray per
// vertex (3 hours at the 16 rays used here). STRANDLAB_HARD_CASES_SLOW=1 traces the exact
// reference of that case too (about 3 minutes more); its bake is never run.
bool slow_cases_enabled() {
    const char* v = std::getenv("STRANDLAB_HARD_CASES_SLOW");
    return v && std::string(v) == "1";
}

// ---------------------------------------------------------------------------------------
// Scenes.

// A Cem Yuksel .hair file (FORMATS.md) with the given strands.
void write_hair(const fs::path& file, const std::vector<std::vector<glm::vec3>>& strands) {
    std::ofstream f(file, std::ios::binary);
    uint32_t points = 0;
    for (auto& s : strands) points += uint32_t(s.size());
    char header[128] = {};
    std::memcpy(header, "HAIR", 4);
    uint32_t n = uint32_t(strands.size()), flags = 0x3;
    std::memcpy(header + 4, &n, 4);
    std::memcpy(header + 8, &points, 4);
    std::memcpy(header + 12, &flags, 4);
    f.write(header, 128);
    for (auto& s : strands) {
        uint16_t seg = uint16_t(s.size() - 1);
        f.write(reinterpret_cast<const char*>(&seg), 2);
    }
    for (auto& s : strands)
        for (auto& p : s) f.write(reinterpret_cast<const char*>(&p), 12);
}

// The procedural head with 2000 straight strands, seen from 0.6 m at 64x64: dense and
// thick enough that self-shadowing shows at this resolution (600 strands of 6e-5 m from
// 0.9 m, the former base, covered a few percent of the frame: relMSE of unshadowed 1e-4).
// Single scattering (dual scattering off): the cases test visibility, and the bound
// [0, unshadowed] holds for it only (multiple scattering can brighten shadowed hair).
json base_scene() {
    return json::parse(R"({
      "name": "hard", "resolution": [64, 64],
      "camera": { "position": [0.0, 1.45, 0.6], "target": [0.0, 1.45, 0.0], "fov_y_deg": 30, "near": 0.01, "far": 50 },
      "meshes": [ { "name": "head", "procedural": "head", "transform": { "translate": [0, 1.5, 0] } } ],
      "grooms": [ { "name": "hair", "attach_to": "head",
                    "procedural": { "style": "straight", "strands": 2000, "segments": 8, "length": 0.2, "seed": 2 },
                    "material": { "melanin": 0.5, "radius": 1e-4, "dual_scattering": false } } ],
      "lights": [ { "type": "directional", "direction": [-0.4, -0.6, -0.7], "intensity": 3.0 },
                  { "type": "environment", "color": [0.4, 0.45, 0.5] } ],
      "effects": [] })");
}

// The whole scene scaled by k: mesh transform, camera, fibre radius, point lights' positions
// (and intensities by k^2, so their irradiance stays). Directional light is scale-free.
json scaled(json s, double k) {
    auto scale3 = [&](json& v) { v = {v[0].get<double>() * k, v[1].get<double>() * k, v[2].get<double>() * k}; };
    for (auto& m : s["meshes"]) {
        scale3(m["transform"]["translate"]);
        m["transform"]["scale"] = m["transform"].value("scale", 1.0) * k;
    }
    scale3(s["camera"]["position"]);
    scale3(s["camera"]["target"]);
    for (const char* key : {"near", "far"}) s["camera"][key] = s["camera"][key].get<double>() * k;
    for (auto& g : s["grooms"]) g["material"]["radius"] = g["material"]["radius"].get<double>() * k;
    for (auto& l : s["lights"])
        if (l.contains("position")) {
            scale3(l["position"]);
            l["intensity"] = l.value("intensity", 1.0) * k * k;
        }
    return s;
}

void use_file_groom(json& s, const fs::path& file) {
    s["grooms"][0].erase("procedural");
    s["grooms"][0]["file"] = file.string();
}

struct CaseData;

struct CaseSpec {
    std::string name;                                         // snake_case: the test name's first half
    std::function<json(const fs::path& dir)> scene;           // may write asset files into dir
    uint32_t atlas_tiles = 0;                                 // RenderOptions::atlas_tiles of every render
    std::function<json(const std::string& method)> params;    // per-method overrides (default: fast_params)
    bool slow_exact = false;                                  // exact reference only with STRANDLAB_HARD_CASES_SLOW=1
    std::vector<std::string> skip_methods;                    // methods whose offline work CI cannot afford
    std::function<void(const CaseData&)> is_what_it_says;     // the case's precondition (gtest assertions)
};

json fast_params(const std::string& m) {
    if (m == "baked-sh") return {{"rays", 16}};  // the bake is the cost here; 16 rays is enough
    return json::object();
}

// STRANDLAB_HARD_CASES_PARAMS='{"METHOD": {PARAM: VALUE}}' overrides a method's parameters in
// every case, to measure a candidate default against the bounds (which it then may fail).
json hard_case_overrides(const std::string& method) {
    const char* v = std::getenv("STRANDLAB_HARD_CASES_PARAMS");
    if (!v || !*v) return json::object();
    json o = json::parse(v, nullptr, false);
    if (!o.is_object()) throw std::runtime_error("STRANDLAB_HARD_CASES_PARAMS: not a JSON object of method -> parameters");
    if (!o.contains(method)) return json::object();
    if (!o[method].is_object())
        throw std::runtime_error("STRANDLAB_HARD_CASES_PARAMS: '" + method + "' must map to an object of parameters");
    return o[method];
}

void check_is_what_it_says(const std::string& case_name, const CaseData& d);

const std::vector<CaseSpec>& hard_cases() {
    static const std::vector<CaseSpec> cases = [] {
        std::vector<CaseSpec> c;
        auto add = [&](std::string name, std::function<void(json&, const fs::path&)> edit) {
            CaseSpec h;
            h.name = name;
            h.scene = [edit](const fs::path& dir) {
                json s = base_scene();
                edit(s, dir);
                return s;
            };
            h.is_what_it_says = [name](const CaseData& d) { check_is_what_it_says(name, d); };
            c.push_back(h);
        };
        add("light_behind_hair", [](json& s, const fs::path&) { s["lights"][0]["direction"] = {0.0, 0.0, 1.0}; });
        // The key light straight down: perpendicular to the view, grazing the face of the groom
        // the camera sees.
        add("grazing_light", [](json& s, const fs::path&) { s["lights"][0]["direction"] = {0.0, -1.0, 0.0}; });
        add("light_inside_groom", [](json& s, const fs::path&) {
            s["lights"][0] = {{"type", "point"}, {"position", {0.09, 1.45, 0.0}}, {"intensity", 0.05}};
        });
        // Zero-length segments, repeated vertices and coincident strands (each shadows its twin
        // from every direction: a ray leaving one starts inside the other), plus one isolated
        // strand. Thick enough to show at 64x64.
        add("degenerate_strands", [](json& s, const fs::path& dir) {
            std::vector<std::vector<glm::vec3>> strands;
            for (int i = 0; i < 40; ++i) {
                float x = -0.08f + 0.004f * i;
                glm::vec3 a(x, 1.62f, 0.05f), b(x, 1.52f, 0.09f), d(x, 1.40f, 0.1f);
                strands.push_back({a, a, b, b, b, d});  // repeated vertices: zero-length segments
                strands.push_back({a, a, b, b, b, d});  // a coincident strand
            }
            strands.push_back({{0.2f, 1.6f, 0.1f}, {0.2f, 1.5f, 0.1f}});  // a single strand alone
            write_hair(dir / "degenerate.hair", strands);
            use_file_groom(s, dir / "degenerate.hair");
            s["grooms"][0]["material"]["radius"] = 4e-4;
        });
        // One strand before the face, the key light behind the head: only the head shadows it
        // (the exact reference, like baked-sh, skips a ray's own strand).
        add("single_strand", [](json& s, const fs::path& dir) {
            write_hair(dir / "single.hair", {{{0.0f, 1.62f, 0.1f}, {0.0f, 1.55f, 0.12f}, {0.0f, 1.45f, 0.12f}}});
            use_file_groom(s, dir / "single.hair");
            s["grooms"][0]["material"]["radius"] = 4e-4;
            s["camera"]["position"] = {0.0, 1.5, 0.35};
            s["lights"][0]["direction"] = {0.0, -0.3, 1.0};
        });
        // Fibres 0.003 pixel in radius, just above the rasterizer's 1/256-pixel floor (below it a
        // strand has no coverage: the former 1e-7 m drew nothing), dense enough to shadow.
        add("very_thin_strands", [](json& s, const fs::path&) {
            s["grooms"][0]["material"]["radius"] = 1.5e-5;
            s["grooms"][0]["procedural"]["strands"] = 12000;
        });
        add("very_thick_strands", [](json& s, const fs::path&) { s["grooms"][0]["material"]["radius"] = 4e-3; });
        add("extremely_dense", [](json& s, const fs::path&) {
            s["grooms"][0]["procedural"] = {{"style", "fur"}, {"strands", 40000}, {"segments", 3}, {"length", 0.015}, {"seed", 4}};
        });
        add("sh_ringing_one_sided_occluder", [](json& s, const fs::path&) {
            // Light grazing a dense curly groom from one side: a sharp visibility edge.
            s["grooms"][0]["procedural"] = {{"style", "curly"}, {"strands", 3000}, {"segments", 12}, {"length", 0.12}, {"seed", 8}};
            s["lights"][0]["direction"] = {1.0, -0.05, 0.0};
        });
        // 17 cm behind the head's centre, looking at the hair over the back of the head: strands
        // a few centimetres from the lens, many pixels wide.
        add("camera_very_close", [](json& s, const fs::path&) {
            s["camera"]["position"] = {0.0, 1.5, -0.17};
            s["camera"]["target"] = {0.0, 1.5, 0.0};
        });
        add("camera_very_far", [](json& s, const fs::path&) {
            s["camera"]["position"] = {0.0, 1.45, 40.0};
            s["camera"]["fov_y_deg"] = 1.0;
            s["camera"]["far"] = 100.0;
        });
        add("far_from_origin", [](json& s, const fs::path&) {
            s["meshes"][0]["transform"]["translate"] = {700.0, 1.5, -900.0};
            s["camera"]["position"] = {700.0, 1.45, -899.4};
            s["camera"]["target"] = {700.0, 1.45, -900.0};
        });
        // The camera inside the hair at the back of the head, looking at it: strands pass the
        // near plane and the eye, some lie wholly behind it. Lit from behind the camera.
        add("strands_crossing_near_plane", [](json& s, const fs::path&) {
            s["camera"]["position"] = {0.0, 1.45, -0.13};
            s["camera"]["target"] = {0.0, 1.45, 0.0};
            s["camera"]["near"] = 0.02;
            s["lights"][0]["direction"] = {0.3, -0.5, 0.8};
        });
        // 300 straight vertical strands in a bundle and a directional light straight down
        // their axes: a ray towards the light from a vertex runs parallel to every fibre and
        // meets none, however dense the bundle. A light along a fibre adds no radiance to it
        // (its projected area is 0), so the image measures the environment's shadows; the key
        // light's own visibility is checked per vertex (key_light_along_strands). No two
        // strands share an axis: Embree 3.13 misses a ray running exactly along a fibre's axis
        // (seen on two coaxial strands one above the other), so the reference would be wrong.
        add("light_along_strands", [](json& s, const fs::path& dir) {
            std::vector<std::vector<glm::vec3>> strands;
            SplitMix64 rng(3);
            for (int i = 0; i < 300; ++i) {
                float x, z;
                do {
                    x = rng.range(-1.f, 1.f), z = rng.range(-1.f, 1.f);
                } while (x * x + z * z >= 1.f);
                x *= 0.03f, z = 0.15f + 0.03f * z;
                std::vector<glm::vec3> st;
                for (int k = 0; k <= 12; ++k) st.push_back({x, 1.60f - 0.02f * k, z});
                strands.push_back(st);
            }
            write_hair(dir / "along.hair", strands);
            use_file_groom(s, dir / "along.hair");
            s["grooms"][0].erase("attach_to");
            s["lights"][0]["direction"] = {0.0, -1.0, 0.0};
        });
        // One atlas tile for a groom that needs 4x4 at 128x128: atlas_alloc downscales its
        // space 4x (two shifts) and compose samples it back.
        add("atlas_overflow", [](json& s, const fs::path&) { s["resolution"] = {128, 128}; });
        c.back().atlas_tiles = 1;
        add("scene_scale_micrometre", [](json& s, const fs::path&) { s = scaled(s, 1e-6); });
        add("scene_scale_kilometre", [](json& s, const fs::path&) { s = scaled(s, 1e3); });
        // A groom of 4.0M segments (4.125M vertices, under the payload's 2^22) with the LOD
        // effect, its per-model limits lifted so that the global cap of 2M segments is what
        // reduces it (LOD draws a prefix of the shuffled strands, thicker). Key light only:
        // every visibility method's cost grows with the lights. probes traces one probe every
        // 16 vertices instead of 4 (its default took 55 s here).
        add("groom_4m_segments", [](json& s, const fs::path&) {
            s["grooms"][0]["procedural"]["strands"] = kBigStrands;
            s["grooms"][0]["procedural"]["segments"] = kBigSegments;
            s["effects"] = {"lod"};
            s["lod"] = {{"max_strands", 1 << 24}, {"tile_budget", 1e9}};
            s["lights"].erase(1);
            s["lights"][0]["direction"] = {0.0, -0.3, 1.0};  // from behind: through the groom
            s["lights"][0]["intensity"] = 10.0;
        });
        c.back().params = [](const std::string& m) {
            if (m == "probes") return json{{"spacing", 16}};
            return fast_params(m);
        };
        c.back().slow_exact = true;
        c.back().skip_methods = {"baked-sh"};
        return c;
    }();
    return cases;
}

const CaseSpec& find_case(const std::string& name) {
    for (auto& c : hard_cases())
        if (c.name == name) return c;
    fail("no hard case '{}'", name);
}

// ---------------------------------------------------------------------------------------
// Rendering, cached per case.

std::unique_ptr<gpu::Context>& context_slot() {
    static std::unique_ptr<gpu::Context> ctx;
    return ctx;
}

gpu::Context& context() {
    auto& ctx = context_slot();
    if (!ctx) ctx = std::make_unique<gpu::Context>(gpu::ContextOptions{"", true});
    return *ctx;
}

const fs::path& work_dir() {
    static const fs::path dir = [] {
        fs::path d = fs::temp_directory_path() / ("strandlab_hard_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

struct Shot {
    Image image;
    std::vector<glm::vec3> shaded;
    bool rgb9e5 = false;  // shaded was stored as RGB9E5 (the default), each channel rounded
    std::vector<shader::ModelGpu> models;  // after the frame (LOD vertex counts)
    std::vector<shader::ModelAtlasGpu> placement;  // after the frame (atlas shift)
    json effect_report;
    std::vector<uint32_t> visibility;  // light_visibility: unorm8 per (vertex, light), stride uints per vertex
    uint32_t visibility_stride = 0;
    double seconds = 0;
};

Shot shoot(const Scene& scene, const SceneAssets& assets, const CaseSpec& hc, const std::string& method_name) {
    auto t0 = std::chrono::steady_clock::now();
    gpu::Context& ctx = context();
    auto method = create_method(method_name);
    json params = hc.params ? hc.params(method_name) : fast_params(method_name);
    params.update(hard_case_overrides(method_name));
    method->configure(params);
    RenderOptions opt;
    opt.warmup_frames = 0;
    opt.timed_frames = 1;
    opt.atlas_tiles = hc.atlas_tiles;
    Renderer r(ctx, scene, assets, *method, opt);
    Shot s;
    s.image = r.render().image;
    s.shaded = r.read_shaded();
    s.rgb9e5 = r.options().shaded_format == shader::SHADED_RGB9E5;
    s.models = gpu::download<shader::ModelGpu>(ctx, r.resources().get("models"));
    s.placement = gpu::download<shader::ModelAtlasGpu>(ctx, r.resources().get("model_atlas"));
    s.effect_report = r.effect_report();
    s.visibility = gpu::download<uint32_t>(ctx, r.resources().get("light_visibility"));
    s.visibility_stride = r.setup().visibility_stride;
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
}

struct CaseData {
    std::string error;  // set when making the case failed: every test of the case reports it
    Scene scene;
    SceneAssets assets;
    Shot unshadowed;
    std::optional<Shot> exact;  // absent for a slow_exact case without STRANDLAB_HARD_CASES_SLOW
    double err_unshadowed = NAN;
};

std::map<std::string, std::unique_ptr<CaseData>>& case_cache() {
    static std::map<std::string, std::unique_ptr<CaseData>> cache;
    return cache;
}

const CaseData& case_data(const CaseSpec& hc) {
    auto& slot = case_cache()[hc.name];
    if (slot) return *slot;
    slot = std::make_unique<CaseData>();
    CaseData& d = *slot;
    try {
        install_offline_side();
        auto t0 = std::chrono::steady_clock::now();
        const fs::path file = work_dir() / (hc.name + ".json");
        json doc = hc.scene(work_dir());
        d.scene = parse_scene(doc, file);
        d.assets = load_assets(d.scene);
        double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        d.unshadowed = shoot(d.scene, d.assets, hc, "unshadowed");
        if (!hc.slow_exact || slow_cases_enabled()) {
            d.exact = shoot(d.scene, d.assets, hc, "exact-visibility");
            d.err_unshadowed = compute_metrics(d.unshadowed.image, d.exact->image, "unshadowed", "exact-visibility").relmse;
        }
        std::printf("  case %-30s assets %.1f s, unshadowed %.1f s, exact %s\n", hc.name.c_str(), load_s,
                    d.unshadowed.seconds, d.exact ? fmt::format("{:.1f} s", d.exact->seconds).c_str() : "not traced");
    } catch (const std::exception& e) {
        d.error = e.what();
    }
    return d;
}

// The scene at scale 1 that the scale cases scale (not a test case of its own).
const CaseData& unit_scale_data() {
    static CaseSpec unit{"unit_scale", [](const fs::path&) { return base_scene(); }};
    return case_data(unit);
}

// The vertices the last frame shaded, per model: LOD shades a prefix of each groom.
std::vector<std::pair<uint32_t, uint32_t>> shaded_ranges(const Shot& s) {
    std::vector<std::pair<uint32_t, uint32_t>> r;
    for (auto& m : s.models) r.push_back({m.vertices.x, m.vertices.y});
    return r;
}

// After the last test: the cache, the Vulkan context (before static destruction) and the
// asset files go.
class CleanUp : public ::testing::Environment {
public:
    void TearDown() override {
        case_cache().clear();
        context_slot().reset();
        std::error_code ec;
        fs::remove_all(work_dir(), ec);
    }
};
[[maybe_unused]] ::testing::Environment* const kCleanUp = ::testing::AddGlobalTestEnvironment(new CleanUp);

// ---------------------------------------------------------------------------------------
// What each case must be.

void check_is_what_it_says(const std::string& name, const CaseData& d) {
    const Groom& g = d.assets.grooms.at(0);
    if (name == "strands_crossing_near_plane") {
        const CameraMatrices cam = camera_matrices(d.scene, 0.f);
        auto depth = [&](const glm::vec3& p) { return -(cam.view * glm::vec4(p, 1.f)).z; };
        const float near = d.scene.camera.near;
        size_t across_near = 0, across_eye = 0, behind = 0;
        for (size_t s = 0; s < g.strand_count(); ++s)
            for (uint32_t v = g.strand_offsets[s]; v + 1 < g.strand_offsets[s + 1]; ++v) {
                float z0 = depth(g.positions[v]), z1 = depth(g.positions[v + 1]);
                across_near += z0 > 0.f && z1 > 0.f && (z0 < near) != (z1 < near);
                across_eye += (z0 > 0.f) != (z1 > 0.f);
            }
        for (auto& p : g.positions) behind += depth(p) < 0.f;
        EXPECT_GT(across_near, 10u) << "segments crossing the near plane in front of the eye";
        EXPECT_GT(across_eye, 10u) << "segments from behind the eye to in front of it";
        EXPECT_GT(behind, 1000u) << "vertices behind the camera";
    } else if (name == "light_along_strands") {
        const glm::vec3 l = glm::normalize(d.scene.lights.at(0).direction.at(0));
        for (size_t s = 0; s < g.strand_count(); ++s)
            for (uint32_t v = g.strand_offsets[s]; v + 1 < g.strand_offsets[s + 1]; ++v) {
                const glm::vec3 t = glm::normalize(g.positions[v + 1] - g.positions[v]);
                ASSERT_LT(glm::length(glm::cross(t, l)), 1e-6f) << "segment " << v << " is not along the light";
            }
    } else if (name == "atlas_overflow") {
        const auto& m = d.unshadowed.placement.at(0);
        EXPECT_EQ(m.atlas.z, 1u) << "drawn";
        EXPECT_EQ(m.atlas.y, 2u) << "downscaled 4x to fit one tile";
    } else if (name == "groom_4m_segments") {
        EXPECT_GE(g.segment_count(), 4000000u);
        EXPECT_LE(g.vertex_count(), size_t(shader::SEGMENT_MASK) + 1);
        // The documented LOD rule (docs/scene-format.md, lod.global_cap): the global cap
        // reduces the groom to at most 2M segments, drawn thicker by sqrt(total / kept).
        const json& lod = d.unshadowed.effect_report.at("lod").at("models").at(0);
        EXPECT_TRUE(lod.at("reduced_by_global_cap").get<bool>());
        EXPECT_LE(lod.at("segments").get<uint64_t>(), d.scene.lod.global_cap);
        EXPECT_GT(lod.at("segments").get<uint64_t>(), d.scene.lod.global_cap * 99 / 100);
        const double kept = lod.at("strands").get<double>() / lod.at("strands_total").get<double>();
        EXPECT_NEAR(lod.at("radius_scale").get<double>(), std::sqrt(1.0 / kept), 1e-3);
        EXPECT_EQ(d.unshadowed.models.at(0).vertices.y, lod.at("strands").get<uint32_t>() * (kBigSegments + 1));
    } else if (name == "scene_scale_micrometre" || name == "scene_scale_kilometre") {
        // Scaling the whole scene changes nothing: the same images as at scale 1.
        const CaseData& unit = unit_scale_data();
        ASSERT_TRUE(unit.error.empty()) << unit.error;
        EXPECT_LT(compute_metrics(d.unshadowed.image, unit.unshadowed.image, name, "unit").relmse, 1e-5);
        ASSERT_TRUE(d.exact && unit.exact);
        EXPECT_LT(compute_metrics(d.exact->image, unit.exact->image, name, "unit").relmse, 1e-3);
    }
}

// The light along the strands adds no radiance to them, so the image cannot tell how well a
// method sees it; its per-vertex transmittance can. Exact: 1 at every vertex (no fibre lies
// across a ray along the fibres), which unshadowed gets right, so a method must match it to
// half an 8-bit step on average (mean |T - T_exact| over the vertices).
void key_light_along_strands(const CaseData& d, const Shot& s, const std::string& m) {
    if (m == "unshadowed") return;
    const uint32_t n = uint32_t(d.assets.grooms.at(0).vertex_count());
    auto t = [](const Shot& x, uint32_t v) { return float(x.visibility.at(size_t(v) * x.visibility_stride) & 0xffu) / 255.f; };
    double err = 0, err_unshadowed = 0;
    for (uint32_t v = 0; v < n; ++v) {
        err += std::abs(t(s, v) - t(*d.exact, v));
        err_unshadowed += std::abs(1.f - t(*d.exact, v));
    }
    err /= n, err_unshadowed /= n;
    std::printf("  key light along the strands: transmittance MAE %.3f (unshadowed %.3f)\n", err, err_unshadowed);
    // Known limitation, open in issue 13: volume-raymarch, probes and baked-sh see this light
    // worse than unshadowed does (measured MAE 0.86, 0.40 and 0.10 on lavapipe; deep-opacity
    // 0.000). The density volume of the first two deposits 2 r l per segment whatever its
    // direction (docs/methods.md), the expected crossings of a ray across fibres, so a ray
    // along them is shadowed almost fully; baked-sh's order-2 SH spreads the crossings of the
    // neighbouring directions onto the axis. Strict: a listed method that starts passing
    // fails here, so that it leaves the list.
    static const std::set<std::string> known_limitation = {"volume-raymarch", "probes", "baked-sh"};
    const bool passes = err <= err_unshadowed + 0.5 / 255;
    if (known_limitation.count(m)) {
        EXPECT_FALSE(passes) << m << " now sees the light along the strands: take it off the known-limitation list";
        ASSERT_TRUE(std::isfinite(err) && err <= 1.0);
        GTEST_SKIP() << "known limitation (issue 13): " << m << " transmittance MAE " << err << " along the strands, unshadowed "
                     << err_unshadowed;
    }
    EXPECT_TRUE(passes) << m << " sees the light along the strands worse than unshadowed (MAE " << err
                        << " vs " << err_unshadowed << ", mean |T - T_exact| over the vertices)";
}

// ---------------------------------------------------------------------------------------
// The tests.

struct CaseParam {
    std::string case_name, method;
};
void PrintTo(const CaseParam& p, std::ostream* os) { *os << p.case_name << ", " << p.method; }

std::string test_method_name(const std::string& m) {
    std::string s = m;
    for (char& c : s)
        if (c == '-') c = '_';
    return s;
}

std::vector<CaseParam> all_pairs() {
    install_offline_side();  // registers every method, exact-visibility included
    std::vector<CaseParam> p;
    for (auto& c : hard_cases())
        for (auto& m : method_names())
            if (m != "exact-visibility") p.push_back({c.name, m});
    return p;
}

std::vector<std::string> all_case_names() {
    std::vector<std::string> n;
    for (auto& c : hard_cases()) n.push_back(c.name);
    return n;
}

class HardCase : public ::testing::TestWithParam<CaseParam> {};
class HardCaseScene : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(HardCase, Method) {
    const auto& [case_name, m] = GetParam();
    const CaseSpec& hc = find_case(case_name);
    for (auto& skip : hc.skip_methods)
        if (skip == m) GTEST_SKIP() << m << "'s offline work on this case is too slow for CI (see slow_cases_enabled)";
    const CaseData& d = case_data(hc);
    ASSERT_TRUE(d.error.empty()) << "making the case failed: " << d.error;
    const int validation_before = context().validation_messages;
    std::optional<Shot> own;
    if (m != "unshadowed") {
        try {
            own = shoot(d.scene, d.assets, hc, m);
        } catch (const std::exception& e) {
            FAIL() << m << " failed on " << case_name << ": " << e.what();
        }
    }
    const Shot& s = own ? *own : d.unshadowed;
    EXPECT_EQ(context().validation_messages, validation_before) << "Vulkan validation messages";

    size_t bad_pixels = 0;
    for (float v : s.image.data) bad_pixels += !std::isfinite(v);
    EXPECT_EQ(bad_pixels, 0u) << "non-finite pixel values";

    // Per vertex: finite, in [0, unshadowed] (1e-6 slack for float rounding; stored as RGB9E5,
    // each channel lies within 2^-9 of its vertex's largest channel, in both images
    // (DrawnVertexFrame.Rgb9e5ShadedTakesFourBytesAndKeepsTheRadianceWithinItsPrecision): that
    // much more).
    size_t checked = 0, non_finite = 0, brighter = 0, negative = 0;
    std::string first;
    auto top = [](glm::vec3 c) { return std::max({c.x, c.y, c.z}); };
    for (auto [first_vertex, count] : shaded_ranges(s))
        for (uint32_t v = first_vertex; v < first_vertex + count; ++v)
            for (int k = 0; k < 3; ++k) {
                const float x = s.shaded[v][k], u = d.unshadowed.shaded[v][k];
                const float slack = 1e-6f + (s.rgb9e5 ? (top(s.shaded[v]) + top(d.unshadowed.shaded[v])) / 512.f : 0.f);
                ++checked;
                const bool nf = !std::isfinite(x), hi = x > u + slack, lo = x < 0.f;
                non_finite += nf, brighter += hi, negative += lo;
                if ((nf || hi || lo) && first.empty())
                    first = fmt::format("vertex {} channel {}: {} (unshadowed {})", v, k, x, u);
            }
    EXPECT_GT(checked, 0u);
    EXPECT_EQ(non_finite, 0u) << "non-finite shaded values; first: " << first;
    EXPECT_EQ(brighter, 0u) << "vertices brighter than unshadowed; first: " << first;
    EXPECT_EQ(negative, 0u) << "negative shaded values; first: " << first;

    if (!d.exact) {
        std::printf("  %-30s %-16s render %.1f s; no exact reference (STRANDLAB_HARD_CASES_SLOW=1)\n",
                    case_name.c_str(), m.c_str(), s.seconds);
        return;
    }
    const double err = compute_metrics(s.image, d.exact->image, m, "exact-visibility").relmse;
    std::printf("  measured {\"%s\", \"%s\"}, {%.3g}  (render %.1f s)\n", case_name.c_str(), m.c_str(), err, s.seconds);
    if (m == "unshadowed")
        EXPECT_GT(err, kMeaningful) << "unshadowed is this close to exact: the case shadows nothing";
    else
        EXPECT_LT(err, d.err_unshadowed) << m << " is farther from exact visibility than unshadowed";
    auto it = kMeasured.find({case_name, m});
    if (it == kMeasured.end()) {
        ADD_FAILURE() << "no bound recorded for (" << case_name << ", " << m << "): measured " << err
                      << "; add it to kMeasured";
        return;
    }
    EXPECT_LE(it->second.bound, 1.5 * it->second.measured * (1 + 1e-9)) << "a bound is within 1.5x of its measurement";
    EXPECT_LE(err, it->second.bound) << "relMSE against exact visibility (measured " << it->second.measured << ")";
    // Last: it may skip the test (a known limitation), after every other check has run.
    if (case_name == "light_along_strands") key_light_along_strands(d, s, m);
}

TEST_P(HardCaseScene, IsWhatItSays) {
    const CaseSpec& hc = find_case(GetParam());
    const CaseData& d = case_data(hc);
    ASSERT_TRUE(d.error.empty()) << "making the case failed: " << d.error;
    hc.is_what_it_says(d);
}

INSTANTIATE_TEST_SUITE_P(HardCases, HardCase, ::testing::ValuesIn(all_pairs()),
                         [](const ::testing::TestParamInfo<CaseParam>& p) {
                             return p.param.case_name + "__" + test_method_name(p.param.method);
                         });
INSTANTIATE_TEST_SUITE_P(HardCases, HardCaseScene, ::testing::ValuesIn(all_case_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// A groom of 4M segments as 250,000 strands of 16 exceeds the payload's 22-bit segment
// index (4.25M vertices): the renderer refuses it with an error naming the scene file and
// the groom, rather than drawing wrapped indices (docs/scene-format.md, grooms[]).
TEST(HardCasesGroomLimit, MoreVerticesThanTheSegmentIndexIsAClearError) {
    json s = base_scene();
    s["grooms"][0]["procedural"]["strands"] = 250000;
    s["grooms"][0]["procedural"]["segments"] = 16;
    const fs::path file = work_dir() / "too_many_vertices.json";
    Scene scene = parse_scene(s, file);
    SceneAssets assets = load_assets(scene);
    ASSERT_EQ(assets.grooms[0].segment_count(), 4000000u);
    auto method = create_method("unshadowed");
    try {
        Renderer r(context(), scene, assets, *method, RenderOptions{});
        FAIL() << "a groom of " << assets.grooms[0].vertex_count() << " vertices was accepted";
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
        EXPECT_NE(msg.find("'hair'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("22-bit"), std::string::npos) << msg;
    }
}
