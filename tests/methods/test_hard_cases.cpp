// Hard cases stay numerically stable, on every method (the project's issue 4): light behind
// the hair, grazing light, a light inside the groom, zero-length and repeated vertices,
// coincident strands, a single strand, very thin and very thick strands, an extremely
// dense groom, SH ringing, a camera very close and very far (10-bit depth
// renormalization), a groom far from the origin. For each: every pixel is finite, no
// vertex is shaded brighter than without shadowing (transmittance in [0, 1]; a negative SH
// reconstruction that were not clamped would brighten it), and the error against the
// exact-visibility reference stays within the method's stated bound.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "methods/reference/commands.h"
#include "methods/reference/metrics.h"
#include "methods/visibility_method.h"
#include "pipeline/core/assets.h"
#include "pipeline/renderer.h"

using namespace strandlab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Bounds on relMSE against the exact-visibility reference in these small hard scenes.
// unshadowed is the upper bound on error: it has none. Measured maxima (this suite,
// lavapipe) are in the comments; the bounds leave headroom for driver differences.
double stated_bound(const std::string& method) {
    if (method == "unshadowed") return INFINITY;
    if (method == "baked-sh") return 0.02;         // measured max 0.0059 (very thick strands)
    if (method == "volume-raymarch") return 0.08;  // measured max 0.034 (light behind the hair)
    if (method == "deep-opacity") return 0.15;     // measured max 0.064 (very thick strands)
    if (method == "probes") return 0.1;            // measured max 0.044 (light behind the hair)
    return 0.1;                                    // a method added later: state its bound here
}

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

json base_scene() {
    return json::parse(R"({
      "name": "hard", "resolution": [64, 64],
      "camera": { "position": [0.0, 1.45, 0.9], "target": [0.0, 1.45, 0.0], "fov_y_deg": 30, "near": 0.01, "far": 50 },
      "meshes": [ { "name": "head", "procedural": "head", "transform": { "translate": [0, 1.5, 0] } } ],
      "grooms": [ { "name": "hair", "attach_to": "head",
                    "procedural": { "style": "straight", "strands": 600, "segments": 8, "length": 0.2, "seed": 2 },
                    "material": { "melanin": 0.5, "radius": 6e-5 } } ],
      "lights": [ { "type": "directional", "direction": [-0.4, -0.6, -0.7], "intensity": 3.0 },
                  { "type": "environment", "color": [0.4, 0.45, 0.5] } ],
      "effects": [] })");
}

struct Case {
    std::string name;
    json scene;
};

std::vector<Case> hard_cases(const fs::path& dir) {
    std::vector<Case> c;
    auto add = [&](std::string name, auto edit) {
        json s = base_scene();
        edit(s);
        c.push_back({std::move(name), s});
    };
    add("light-behind-hair", [](json& s) { s["lights"][0]["direction"] = {0.0, 0.0, 1.0}; });
    add("grazing-light", [](json& s) { s["lights"][0]["direction"] = {0.0, -1.0, 0.0}; });
    add("light-inside-groom", [](json& s) {
        s["lights"][0] = {{"type", "point"}, {"position", {0.09, 1.45, 0.0}}, {"intensity", 0.05}};
    });
    // Zero-length segments, repeated vertices, coincident strands and a single isolated strand.
    std::vector<std::vector<glm::vec3>> strands;
    for (int i = 0; i < 40; ++i) {
        float x = -0.08f + 0.004f * i;
        glm::vec3 a(x, 1.62f, 0.05f), b(x, 1.52f, 0.09f), d(x, 1.40f, 0.1f);
        strands.push_back({a, a, b, b, b, d});  // repeated vertices: zero-length segments
        strands.push_back({a, a, b, b, b, d});  // a coincident strand
    }
    strands.push_back({{0.2f, 1.6f, 0.1f}, {0.2f, 1.5f, 0.1f}});  // a single strand alone
    write_hair(dir / "degenerate.hair", strands);
    add("degenerate-strands", [&](json& s) {
        s["grooms"][0].erase("procedural");
        s["grooms"][0]["file"] = (dir / "degenerate.hair").string();
    });
    write_hair(dir / "single.hair", {{{0.0f, 1.62f, 0.1f}, {0.0f, 1.55f, 0.12f}, {0.0f, 1.45f, 0.12f}}});
    add("single-strand", [&](json& s) {
        s["grooms"][0].erase("procedural");
        s["grooms"][0]["file"] = (dir / "single.hair").string();
    });
    add("very-thin-strands", [](json& s) { s["grooms"][0]["material"]["radius"] = 1e-7; });
    add("very-thick-strands", [](json& s) { s["grooms"][0]["material"]["radius"] = 4e-3; });
    add("extremely-dense", [](json& s) {
        s["grooms"][0]["procedural"] = {{"style", "fur"}, {"strands", 40000}, {"segments", 3}, {"length", 0.015}, {"seed", 4}};
    });
    add("sh-ringing-one-sided-occluder", [](json& s) {
        // Light grazing a dense curly groom from one side: a sharp visibility edge.
        s["grooms"][0]["procedural"] = {{"style", "curly"}, {"strands", 3000}, {"segments", 12}, {"length", 0.12}, {"seed", 8}};
        s["lights"][0]["direction"] = {1.0, -0.05, 0.0};
    });
    add("camera-very-close", [](json& s) { s["camera"]["position"] = {0.0, 1.55, 0.16}; });
    add("camera-very-far", [](json& s) {
        s["camera"]["position"] = {0.0, 1.45, 40.0};
        s["camera"]["fov_y_deg"] = 1.0;
        s["camera"]["far"] = 100.0;
    });
    add("far-from-origin", [](json& s) {
        s["meshes"][0]["transform"]["translate"] = {700.0, 1.5, -900.0};
        s["camera"]["position"] = {700.0, 1.45, -899.1};
        s["camera"]["target"] = {700.0, 1.45, -900.0};
    });
    return c;
}

struct Shot {
    Image image;
    std::vector<glm::vec4> shaded;
};

Shot shoot(gpu::Context& ctx, const Scene& scene, const SceneAssets& assets, const std::string& method_name,
           const json& params = json::object()) {
    auto method = create_method(method_name);
    method->configure(params);
    RenderOptions opt;
    opt.warmup_frames = 0;
    opt.timed_frames = 1;
    Renderer r(ctx, scene, assets, *method, opt);
    Shot s;
    s.image = r.render().image;
    s.shaded = gpu::download<glm::vec4>(ctx, r.resources().get("shaded"));
    return s;
}

json fast_params(const std::string& m) {
    if (m == "baked-sh") return {{"rays", 16}};
    return json::object();
}

}  // namespace

TEST(HardCases, EveryMethodStaysFiniteBoundedAndClose) {
    install_offline_side();
    fs::path dir = fs::temp_directory_path() / ("strandlab_hard_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    gpu::Context ctx({"", true});
    std::vector<std::string> methods;
    for (auto& m : method_names())
        if (m != "exact-visibility") methods.push_back(m);
    ASSERT_GE(methods.size(), 2u);
    for (auto& c : hard_cases(dir)) {
        SCOPED_TRACE(c.name);
        Scene scene = parse_scene(c.scene, dir / (c.name + ".json"));
        SceneAssets assets = load_assets(scene);
        Shot unshadowed = shoot(ctx, scene, assets, "unshadowed");
        Shot exact = shoot(ctx, scene, assets, "exact-visibility");
        for (auto& m : methods) {
            SCOPED_TRACE(m);
            Shot s = m == "unshadowed" ? unshadowed : shoot(ctx, scene, assets, m, fast_params(m));
            for (float v : s.image.data) ASSERT_TRUE(std::isfinite(v));
            for (size_t v = 0; v < s.shaded.size(); ++v)
                for (int k = 0; k < 3; ++k) {
                    ASSERT_TRUE(std::isfinite(s.shaded[v][k]));
                    // Visibility in [0, 1]: never brighter than unshadowed (1/255 quantization slack).
                    ASSERT_LE(s.shaded[v][k], unshadowed.shaded[v][k] * 1.0f + 1e-6f) << "vertex " << v;
                    ASSERT_GE(s.shaded[v][k], 0.f);
                }
            double err = compute_metrics(s.image, exact.image, m, "exact-visibility").relmse;
            EXPECT_LE(err, stated_bound(m)) << "relMSE against exact visibility";
            std::printf("  %-32s %-16s relMSE vs exact %.3g\n", c.name.c_str(), m.c_str(), err);
        }
    }
    EXPECT_EQ(ctx.validation_messages, 0);
    fs::remove_all(dir);
}
