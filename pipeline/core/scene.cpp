// Strict scene parsing (SCENE.md). Every object's keys are checked against the set it
// allows, every value against its type and range; a problem names the file and key path.
#include "pipeline/core/scene.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/core/effect_params.h"
#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"

namespace strandlab {

using nlohmann::json;

// ---- Animated ------------------------------------------------------------------------

template <typename T>
T Animated<T>::at(float frame) const {
    if (keys.empty()) fail("Animated::at on a value without keys");
    if (frame <= keys.front().first) return keys.front().second;
    if (frame >= keys.back().first) return keys.back().second;
    auto hi = std::upper_bound(keys.begin(), keys.end(), frame,
                               [](float f, const std::pair<float, T>& k) { return f < k.first; });
    auto lo = hi - 1;
    float t = (frame - lo->first) / (hi->first - lo->first);
    return lo->second + (hi->second - lo->second) * t;
}

template struct Animated<float>;
template struct Animated<glm::vec3>;

glm::mat4 Transform::matrix() const {
    glm::mat4 m = glm::translate(glm::mat4(1.f), translate);
    m = glm::rotate(m, glm::radians(rotate_deg.z), glm::vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(rotate_deg.y), glm::vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(rotate_deg.x), glm::vec3(1, 0, 0));
    return glm::scale(m, glm::vec3(scale));
}

bool Scene::has_effect(const std::string& e) const {
    return std::find(effects.begin(), effects.end(), e) != effects.end();
}

namespace {
// Every effect a scene may list, with what it does to the frame's traits.
struct EffectEntry {
    const char* name;
    void (*traits)(FrameTraits&);
};
const EffectEntry kEffects[] = {
    {"simulation", [](FrameTraits& t) { t.hair_simulated = true; }},
    {"wind", [](FrameTraits& t) { t.hair_simulated = t.wind = true; }},
    {"skinning", [](FrameTraits& t) { t.roots_skinned = true; }},
    {"lod", [](FrameTraits&) {}},
    {"occlusion-culling", [](FrameTraits& t) { t.occlusion_culling = true; }},
    {"hat-culling", [](FrameTraits& t) { t.hat_culling = true; }},
    {"motion-vectors", [](FrameTraits&) {}},
    {"skin-shadows", [](FrameTraits& t) { t.skin_shadows = true; }},
    {"shadow-maps", [](FrameTraits&) {}},
};
}  // namespace

const std::vector<std::string>& known_effects() {
    static const std::vector<std::string> effects = [] {
        std::vector<std::string> v;
        for (auto& e : kEffects) v.push_back(e.name);
        return v;
    }();
    return effects;
}

FrameTraits Scene::traits() const {
    FrameTraits t;
    for (auto& e : kEffects)
        if (has_effect(e.name)) e.traits(t);
    return t;
}

namespace {

// A JSON value with its key path, for messages.
struct Node {
    const json& j;
    std::string path;
    const std::string& file;

    [[noreturn]] void error(const std::string& msg) const {
        fail_file(file, "{}: {}", path.empty() ? std::string("(document)") : path, msg);
    }
    Node operator[](const std::string& key) const {
        return {j.at(key), path.empty() ? key : path + "." + key, file};
    }
    Node operator[](size_t i) const { return {j.at(i), fmt::format("{}[{}]", path, i), file}; }
    bool has(const std::string& key) const { return j.contains(key); }

    // Checks that this is an object whose keys all belong to `known`.
    void keys(const std::vector<std::string>& known) const {
        if (!j.is_object()) error("must be an object");
        for (const auto& item : j.items()) {
            const std::string& k = item.key();
            if (std::find(known.begin(), known.end(), k) == known.end())
                fail_file(file, "key path '{}' is not a known key (known: {})", path.empty() ? k : path + "." + k,
                          fmt::join(known, ", "));
        }
    }
    void keys(std::initializer_list<const char*> known) const {
        if (!j.is_object()) error("must be an object");
        for (const auto& item : j.items()) {
            const std::string& k = item.key();  // not a structured binding: clang 14 (fuzz build) cannot capture one
            bool ok = std::any_of(known.begin(), known.end(), [&](const char* n) { return k == n; });
            if (!ok) {
                std::string list;
                for (const char* n : known) list += (list.empty() ? "" : ", ") + std::string(n);
                std::string p = path.empty() ? k : path + "." + k;
                fail_file(file, "key path '{}' is not a known key (known: {})", p, list);
            }
        }
    }
    const json& array() const {
        if (!j.is_array()) error("must be an array");
        return j;
    }
    float number() const {
        if (!j.is_number()) error(fmt::format("must be a number (got {})", j.dump()));
        double v = j.get<double>();
        if (!std::isfinite(v) || std::abs(v) > 3.0e38) error("must be finite");
        return float(v);
    }
    float number_in(float lo, float hi, bool lo_open, bool hi_open) const {
        float v = number();
        bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
        if (!ok)
            error(fmt::format("must be in {}{}, {}{} (got {})", lo_open ? "(" : "[", lo, hi,
                              hi_open ? ")" : "]", v));
        return v;
    }
    float positive() const {
        float v = number();
        if (!(v > 0.f)) error(fmt::format("must be > 0 (got {})", v));
        return v;
    }
    float non_negative() const {
        float v = number();
        if (!(v >= 0.f)) error(fmt::format("must be >= 0 (got {})", v));
        return v;
    }
    uint64_t integer(uint64_t lo, uint64_t hi) const {
        auto range_error = [&] { error(fmt::format("must be an integer in [{}, {}] (got {})", lo, hi, j.dump())); };
        uint64_t v = 0;
        if (j.is_number_unsigned()) {
            v = j.get<uint64_t>();
        } else if (j.is_number_integer()) {
            if (j.get<int64_t>() < 0) range_error();
            v = uint64_t(j.get<int64_t>());
        } else if (j.is_number_float()) {
            double d = j.get<double>();
            if (!std::isfinite(d) || std::floor(d) != d) error(fmt::format("must be an integer (got {})", j.dump()));
            if (d < 0.0 || d >= 1.8e19) range_error();
            v = uint64_t(d);
        } else {
            error(fmt::format("must be an integer (got {})", j.dump()));
        }
        if (v < lo || v > hi) range_error();
        return v;
    }
    bool boolean() const {
        if (!j.is_boolean()) error(fmt::format("must be true or false (got {})", j.dump()));
        return j.get<bool>();
    }
    std::string string() const {
        if (!j.is_string()) error(fmt::format("must be a string (got {})", j.dump()));
        return j.get<std::string>();
    }
    glm::vec3 vec3() const {
        if (!j.is_array() || j.size() != 3) error(fmt::format("must be an array of 3 numbers (got {})", j.dump()));
        return {(*this)[size_t(0)].number(), (*this)[size_t(1)].number(), (*this)[size_t(2)].number()};
    }
    glm::vec3 vec3_non_negative() const {
        glm::vec3 v = vec3();
        if (v.x < 0 || v.y < 0 || v.z < 0) error(fmt::format("components must be >= 0 (got {})", j.dump()));
        return v;
    }
    glm::vec3 direction() const {
        glm::vec3 v = vec3();
        if (!(glm::length(v) > 1e-12f)) error("must not be a zero-length vector");
        return v;
    }

    // A plain value, or {"keys": [[frame, value], ...]} with frames strictly increasing.
    template <typename T, typename F>
    Animated<T> animated(F&& value) const {
        if (!j.is_object()) return Animated<T>(value(*this));
        keys({"keys"});
        if (!has("keys")) error("an animated value needs \"keys\": [[frame, value], ...]");
        Node k = (*this)["keys"];
        k.array();
        if (k.j.empty()) k.error("needs at least one [frame, value] key");
        Animated<T> a;
        for (size_t i = 0; i < k.j.size(); ++i) {
            Node e = k[i];
            if (!e.j.is_array() || e.j.size() != 2) e.error("must be a [frame, value] pair");
            float frame = e[size_t(0)].number();
            if (!a.keys.empty() && !(frame > a.keys.back().first))
                e.error(fmt::format("keys must be sorted by frame (frame {} after {})", frame,
                                    a.keys.back().first));
            a.keys.push_back({frame, value(e[size_t(1)])});
        }
        return a;
    }
};

Transform parse_transform(const Node& n) {
    n.keys({"translate", "rotate_deg", "scale"});
    Transform t;
    if (n.has("translate")) t.translate = n["translate"].vec3();
    if (n.has("rotate_deg")) t.rotate_deg = n["rotate_deg"].vec3();
    if (n.has("scale")) t.scale = n["scale"].positive();
    return t;
}

Camera parse_camera(const Node& n) {
    n.keys({"position", "target", "up", "fov_y_deg", "near", "far"});
    Camera c;
    auto v3 = [](const Node& v) { return v.vec3(); };
    if (n.has("position")) c.position = n["position"].animated<glm::vec3>(v3);
    if (n.has("target")) c.target = n["target"].animated<glm::vec3>(v3);
    if (n.has("up")) c.up = n["up"].direction();
    if (n.has("fov_y_deg")) c.fov_y_deg = n["fov_y_deg"].number_in(0.f, 180.f, true, true);
    if (n.has("near")) c.near = n["near"].positive();
    if (n.has("far")) c.far = n["far"].positive();
    if (!(c.near < c.far)) n.error(fmt::format("near ({}) must be less than far ({})", c.near, c.far));
    if (!c.position.animated() && !c.target.animated() &&
        glm::length(c.position.at(0) - c.target.at(0)) < 1e-9f)
        n.error("position and target must differ");
    return c;
}

Light parse_light(const Node& n) {
    if (!n.j.is_object()) n.error("must be an object");
    if (!n.has("type")) n.error("needs a \"type\" (directional, point, spot, environment)");
    std::string type = n["type"].string();
    Light l;
    if (type == "directional") {
        n.keys({"type", "direction", "color", "intensity", "shadows"});
        l.type = LightType::Directional;
    } else if (type == "point") {
        n.keys({"type", "position", "color", "intensity", "shadows"});
        l.type = LightType::Point;
    } else if (type == "spot") {
        n.keys({"type", "position", "direction", "angle_deg", "color", "intensity", "shadows"});
        l.type = LightType::Spot;
    } else if (type == "environment") {
        n.keys({"type", "color", "intensity", "shadows"});
        l.type = LightType::Environment;
    } else {
        n["type"].error(fmt::format("unknown light type '{}' (known: directional, point, spot, environment)", type));
    }
    if (n.has("direction")) l.direction = n["direction"].animated<glm::vec3>([](const Node& v) { return v.direction(); });
    if (n.has("position")) l.position = n["position"].animated<glm::vec3>([](const Node& v) { return v.vec3(); });
    if (n.has("color")) l.color = n["color"].vec3_non_negative();
    if (n.has("intensity")) l.intensity = n["intensity"].non_negative();
    if (n.has("angle_deg")) l.angle_deg = n["angle_deg"].number_in(0.f, 180.f, true, false);
    if (n.has("shadows")) l.shadows = n["shadows"].boolean();
    return l;
}

HairMaterial parse_hair_material(const Node& n) {
    n.keys({"melanin", "melanin_redness", "sigma_a", "beta_m", "beta_n", "alpha_deg", "eta", "radius",
            "lobe_scale", "dual_scattering"});
    HairMaterial m;
    if (n.has("melanin")) m.melanin = n["melanin"].non_negative();
    if (n.has("melanin_redness")) m.melanin_redness = n["melanin_redness"].number_in(0.f, 1.f, false, false);
    if (n.has("sigma_a")) m.sigma_a = n["sigma_a"].vec3_non_negative();
    if (n.has("beta_m")) m.beta_m = n["beta_m"].number_in(0.f, 1.f, false, false);
    if (n.has("beta_n")) m.beta_n = n["beta_n"].number_in(0.f, 1.f, false, false);
    if (n.has("alpha_deg")) m.alpha_deg = n["alpha_deg"].number_in(-90.f, 90.f, true, true);
    if (n.has("eta")) m.eta = n["eta"].number_in(1.f, 4.f, false, false);
    if (n.has("radius")) m.radius = n["radius"].positive();
    if (n.has("lobe_scale")) {
        Node ls = n["lobe_scale"];
        ls.keys({"R", "TT", "TRT"});
        if (ls.has("R")) m.lobe_scale.x = ls["R"].non_negative();
        if (ls.has("TT")) m.lobe_scale.y = ls["TT"].non_negative();
        if (ls.has("TRT")) m.lobe_scale.z = ls["TRT"].non_negative();
    }
    if (n.has("dual_scattering")) {
        // true / false, or {"enabled", "forward_density", "back_density"}.
        Node ds = n["dual_scattering"];
        if (ds.j.is_boolean()) {
            m.dual_scattering = ds.boolean();
        } else {
            if (!ds.j.is_object())
                ds.error(fmt::format("must be true, false or {{\"enabled\", \"forward_density\", \"back_density\"}} (got {})",
                                     ds.j.dump()));
            ds.keys({"enabled", "forward_density", "back_density"});
            m.dual_scattering = ds.has("enabled") ? ds["enabled"].boolean() : true;
            if (ds.has("forward_density")) m.ds_forward_density = ds["forward_density"].number_in(0.f, 1.f, false, false);
            if (ds.has("back_density")) m.ds_back_density = ds["back_density"].number_in(0.f, 1.f, false, false);
        }
    }
    return m;
}

ProceduralGroom parse_procedural_groom(const Node& n) {
    n.keys({"style", "strands", "segments", "length", "seed"});
    ProceduralGroom p;
    if (n.has("style")) {
        p.style = n["style"].string();
        if (!is_procedural_style(p.style))
            n["style"].error(fmt::format("unknown procedural style '{}' (known: {})", p.style, procedural_style_names()));
    }
    if (n.has("strands")) p.strands = uint32_t(n["strands"].integer(1, 1u << 24));
    if (n.has("segments")) p.segments = uint32_t(n["segments"].integer(1, 255));
    if (n.has("length")) p.length = n["length"].positive();
    if (n.has("seed")) p.seed = n["seed"].integer(0, UINT64_MAX);
    return p;
}

Followers parse_followers(const Node& n) {
    n.keys({"per_guide", "radius", "seed"});
    Followers f;
    if (n.has("per_guide")) f.per_guide = uint32_t(n["per_guide"].integer(0, 1024));
    if (n.has("radius")) f.radius = n["radius"].positive();
    if (n.has("seed")) f.seed = n["seed"].integer(0, UINT64_MAX);
    return f;
}

std::filesystem::path resolve(const Node& n, const std::filesystem::path& base) {
    std::string s = n.string();
    if (s.empty()) n.error("must not be empty");
    std::filesystem::path p(s);
    return p.is_absolute() ? p : (base / p).lexically_normal();
}

MeshAnimation parse_mesh_animation(const Node& n) {
    n.keys({"pivot", "rotate_deg", "blend"});
    MeshAnimation a;
    if (n.has("pivot")) a.pivot = n["pivot"].vec3();
    if (n.has("rotate_deg")) a.rotate_deg = n["rotate_deg"].animated<glm::vec3>([](const Node& v) { return v.vec3(); });
    if (n.has("blend")) {
        Node b = n["blend"];
        if (!b.j.is_array() || b.j.size() != 2) b.error(fmt::format("must be [y_low, y_high] (got {})", b.j.dump()));
        a.blend = {b[size_t(0)].number(), b[size_t(1)].number()};
        if (a.blend.x > a.blend.y) b.error("y_low must not exceed y_high");
    }
    return a;
}

// A section with a parameter table (pipeline/core/effect_params.h): its keys must be the
// table's or its structure keys; returns every table key's value, checked by the table
// (defaults where absent). Structure keys are left to the caller.
nlohmann::json section_values(const Node& n, const std::string& section) {
    const ParamTable& table = section_params(section);
    std::vector<std::string> known;
    for (auto& p : table) known.push_back(p.name);
    for (auto& k : section_structure_keys(section)) known.push_back(k);
    n.keys(known);
    nlohmann::json out = nlohmann::json::object();
    for (auto& p : table)
        out[p.name] = n.has(p.name) ? check_param(p, n[p.name].j, [&](const std::string& key, const std::string& problem) {
            n[key].error(problem);
        })
                                    : p.default_value;
    return out;
}

glm::vec3 vec3_of(const json& v) { return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()}; }

SimulationParams parse_simulation(const Node& n, const std::filesystem::path& base) {
    const json v = section_values(n, "simulation");
    SimulationParams p;
    p.substeps = v["substeps"].get<uint32_t>();
    p.damping = v["damping"].get<float>();
    p.air_drag = v["air_drag"].get<float>();
    p.gravity = vec3_of(v["gravity"]);
    p.frame_rate = v["frame_rate"].get<float>();
    p.collision_margin = v["collision_margin"].get<float>();
    p.sdf_resolution = v["sdf_resolution"].get<uint32_t>();
    p.density_resolution = v["density_resolution"].get<uint32_t>();
    if (p.density_resolution == 1) n["density_resolution"].error("must be 0 (no grid) or in [2, 256]");
    if (n.has("sdf_file")) p.sdf_file = resolve(n["sdf_file"], base);
    const std::string state = v["state"].get<std::string>();
    for (uint32_t i = 0; i < std::size(kSimStateNames); ++i)  // a choice: the table refused other values
        if (state == kSimStateNames[i]) p.state = SimState(i);
    p.sdf_image = v["sdf_image"].get<bool>();
    p.collision_skip = v["collision_skip"].get<bool>();
    p.collision_steps = v["collision_steps"].get<uint32_t>();
    p.collision_tolerance = v["collision_tolerance"].get<float>();
    p.wavefront_lanes = v["wavefront_lanes"].get<uint32_t>();
    p.sdf_gradient = v["sdf_gradient"].get<bool>();
    p.sdf_half = v["sdf_half"].get<bool>();
    return p;
}

Wind parse_wind(const Node& n) {
    const json v = section_values(n, "wind");
    Wind w;
    if (n.has("direction")) w.direction = n["direction"].animated<glm::vec3>([](const Node& v) { return v.direction(); });
    if (n.has("strength")) w.strength = n["strength"].animated<float>([](const Node& v) { return v.non_negative(); });
    w.turbulence = v["turbulence"].get<float>();
    w.frequency = v["frequency"].get<float>();
    return w;
}

MeshDesc parse_mesh(const Node& n, size_t i, const std::filesystem::path& base) {
    n.keys({"name", "procedural", "file", "transform", "material", "animation"});
    MeshDesc m;
    m.name = n.has("name") ? n["name"].string() : fmt::format("mesh{}", i);
    if (m.name.empty()) n["name"].error("must not be empty");
    if (n.has("procedural") == n.has("file")) n.error("needs exactly one of \"procedural\" and \"file\"");
    if (n.has("procedural")) {
        m.procedural = n["procedural"].string();
        if (m.procedural != "head" && m.procedural != "plane" && m.procedural != "shoulders")
            n["procedural"].error(
                fmt::format("unknown procedural mesh '{}' (known: head, plane, shoulders)", m.procedural));
    } else {
        m.file = resolve(n["file"], base);
    }
    if (n.has("transform")) m.transform = parse_transform(n["transform"]);
    if (n.has("animation")) m.animation = parse_mesh_animation(n["animation"]);
    if (n.has("material")) {
        Node mat = n["material"];
        mat.keys({"albedo"});
        if (mat.has("albedo")) {
            m.albedo = mat["albedo"].vec3_non_negative();
            if (m.albedo.x > 1 || m.albedo.y > 1 || m.albedo.z > 1) mat["albedo"].error("components must be in [0, 1]");
        }
    }
    return m;
}

GroomDesc parse_groom(const Node& n, size_t i, const std::filesystem::path& base) {
    n.keys({"name", "attach_to", "procedural", "file", "scale", "transform", "followers", "material", "facial"});
    GroomDesc g;
    g.name = n.has("name") ? n["name"].string() : fmt::format("groom{}", i);
    if (g.name.empty()) n["name"].error("must not be empty");
    if (n.has("procedural") == n.has("file")) n.error("needs exactly one of \"procedural\" and \"file\"");
    if (n.has("procedural")) g.procedural = parse_procedural_groom(n["procedural"]);
    if (n.has("file")) g.file = resolve(n["file"], base);
    if (n.has("attach_to")) g.attach_to = n["attach_to"].string();
    if (n.has("scale")) g.scale = n["scale"].positive();
    if (n.has("transform")) g.transform = parse_transform(n["transform"]);
    if (n.has("followers")) g.followers = parse_followers(n["followers"]);
    if (n.has("material")) g.material = parse_hair_material(n["material"]);
    g.facial = g.procedural && (g.procedural->style == "beard" || g.procedural->style == "eyebrows");
    if (n.has("facial")) g.facial = n["facial"].boolean();
    return g;
}

LodSettings parse_lod(const Node& n) {
    const json v = section_values(n, "lod");
    LodSettings l;
    l.max_strands = v["max_strands"].get<uint32_t>();
    l.min_strands = v["min_strands"].get<uint32_t>();
    l.tile_budget = v["tile_budget"].get<float>();
    l.global_cap = v["global_cap"].get<uint64_t>();
    l.skip_distance = v["skip_distance"].get<float>();
    return l;
}

Hat parse_hat(const Node& n) {
    const json v = section_values(n, "hat");
    Hat h;
    if (!n.has("center") || !n.has("half_extents")) n.error("needs \"center\" and \"half_extents\"");
    h.center = n["center"].animated<glm::vec3>([](const Node& v) { return v.vec3(); });
    h.half_extents = vec3_of(v["half_extents"]);
    if (!(h.half_extents.x > 0 && h.half_extents.y > 0 && h.half_extents.z > 0))
        n["half_extents"].error("components must be > 0");
    h.rotate_deg = vec3_of(v["rotate_deg"]);
    h.sphere_offset = vec3_of(v["sphere_offset"]);
    h.sphere_radius = v["sphere_radius"].get<float>();
    if (n.has("worn")) h.worn = n["worn"].animated<float>([](const Node& v) { return v.number_in(0.f, 1.f, false, false); });
    return h;
}

ShadowMapSettings parse_shadow_maps(const Node& n, const std::filesystem::path& base) {
    const json v = section_values(n, "shadow_maps");
    ShadowMapSettings s;
    s.resolution = v["resolution"].get<uint32_t>();
    s.pcf_radius = v["pcf_radius"].get<uint32_t>();
    s.normal_offset = v["normal_offset"].get<float>();
    s.hair = v["hair"].get<std::string>();
    s.proxy_voxel = v["proxy_voxel"].get<float>();
    s.proxy_dilate = v["proxy_dilate"].get<uint32_t>();
    if (n.has("proxies")) {
        Node ps = n["proxies"];
        ps.array();
        for (size_t i = 0; i < ps.j.size(); ++i) {
            Node p = ps[i];
            p.keys({"groom", "file", "transform"});
            if (!p.has("groom") || !p.has("file")) p.error("needs \"groom\" and \"file\"");
            ShadowProxyDesc d;
            d.groom = p["groom"].string();
            d.file = resolve(p["file"], base);
            if (p.has("transform")) d.transform = parse_transform(p["transform"]);
            s.proxies.push_back(std::move(d));
        }
    }
    return s;
}

TransparentDesc parse_transparent(const Node& n, size_t i) {
    n.keys({"name", "type", "color", "opacity", "sort_bias", "center", "size", "rotate_deg", "extent", "count", "radius",
            "softness", "seed"});
    TransparentDesc t;
    t.name = n.has("name") ? n["name"].string() : fmt::format("transparent{}", i);
    if (t.name.empty()) n["name"].error("must not be empty");
    if (!n.has("type")) n.error("needs \"type\": \"glass\" or \"particles\"");
    const std::string type = n["type"].string();
    if (type == "glass") t.type = TransparentDesc::Type::Glass;
    else if (type == "particles") t.type = TransparentDesc::Type::Particles;
    else n["type"].error(fmt::format("unknown transparent type '{}' (known: glass, particles)", type));
    const bool glass = t.type == TransparentDesc::Type::Glass;
    for (const char* k : {"size", "rotate_deg"})
        if (!glass && n.has(k)) n[k].error("is a glass key; this transparent is particles");
    for (const char* k : {"extent", "count", "radius", "softness", "seed"})
        if (glass && n.has(k)) n[k].error("is a particles key; this transparent is glass");
    if (!n.has("center")) n.error("needs \"center\"");
    t.center = n["center"].vec3();
    if (n.has("color")) t.color = n["color"].vec3_non_negative();
    if (n.has("opacity")) t.opacity = n["opacity"].number_in(0.f, 1.f, false, false);
    if (n.has("sort_bias")) t.sort_bias = n["sort_bias"].number();
    if (n.has("size")) {
        Node sz = n["size"];
        if (!sz.j.is_array() || sz.j.size() != 2) sz.error(fmt::format("must be [width, height] (got {})", sz.j.dump()));
        t.size = {sz[size_t(0)].positive(), sz[size_t(1)].positive()};
    }
    if (n.has("rotate_deg")) t.rotate_deg = n["rotate_deg"].vec3();
    if (n.has("extent")) t.extent = n["extent"].vec3_non_negative();
    if (n.has("count")) t.count = uint32_t(n["count"].integer(1, 4096));
    if (n.has("radius")) t.radius = n["radius"].positive();
    if (n.has("softness")) t.softness = n["softness"].non_negative();
    if (n.has("seed")) t.seed = n["seed"].integer(0, UINT64_MAX);
    return t;
}

CompositionSettings parse_composition(const Node& n) {
    const json v = section_values(n, "composition");
    CompositionSettings c;
    c.hair_bias = v["hair_bias"].get<float>();
    c.facial_first = v["facial_first"].get<bool>();
    c.hair_depth_alpha = v["hair_depth_alpha"].get<float>();
    return c;
}

// Splits "a.b[2].c" into components: keys (strings) and indices.
struct PathPart {
    std::string key;
    long index = -1;  // >= 0: array index
};

std::vector<PathPart> split_path(const std::string& path, const std::string& where, const std::string& assignment) {
    std::vector<PathPart> parts;
    size_t i = 0;
    auto bad = [&](const char* why) { fail_file(where, "override '{}': {}", assignment, why); };
    while (i < path.size()) {
        if (path[i] == '[') {
            size_t close = path.find(']', i);
            if (close == std::string::npos || close == i + 1) bad("unterminated or empty [index]");
            std::string num = path.substr(i + 1, close - i - 1);
            if (!std::all_of(num.begin(), num.end(), ::isdigit)) bad("an [index] must be a non-negative integer");
            long index = 0;
            const auto [end, ec] = std::from_chars(num.data(), num.data() + num.size(), index);
            if (ec != std::errc() || end != num.data() + num.size()) bad("an [index] is out of range");
            parts.push_back({"", index});
            i = close + 1;
            if (i < path.size() && path[i] == '.') ++i;
        } else {
            size_t end = path.find_first_of(".[", i);
            if (end == std::string::npos) end = path.size();
            if (end == i) bad("empty key in the path");
            parts.push_back({path.substr(i, end - i), -1});
            i = end;
            if (i < path.size() && path[i] == '.') {
                ++i;
                if (i == path.size()) bad("path ends with '.'");
            }
        }
    }
    if (parts.empty()) bad("empty key path");
    return parts;
}

// Scenes nest a few levels deep. nlohmann's parser is iterative, but copying, comparing and
// dumping a document recurse, so a deeply nested document (a broken or hostile file, or
// --set value) would overflow the stack later on: refuse it while parsing.
constexpr int kMaxJsonDepth = 64;

json::parser_callback_t depth_guard(const std::string& where, const std::string& what) {
    return [where, what](int depth, json::parse_event_t, json&) {
        if (depth > kMaxJsonDepth) fail_file(where, "{} nests deeper than {} levels", what, kMaxJsonDepth);
        return true;
    };
}

json parse_override_value(const std::string& text, const std::string& where, const std::string& assignment) {
    json v = json::parse(text, depth_guard(where, fmt::format("override '{}'", assignment)), false);
    if (!v.is_discarded()) return v;
    // A comma list of numbers: "256,256".
    json arr = json::array();
    size_t start = 0;
    bool numbers = text.find(',') != std::string::npos;
    while (numbers && start <= text.size()) {
        size_t comma = text.find(',', start);
        std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        json e = json::parse(item, nullptr, false);
        if (e.is_discarded() || !e.is_number()) {
            numbers = false;
            break;
        }
        arr.push_back(e);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (numbers) return arr;
    return json(text);
}

}  // namespace

void apply_override(json& doc, const std::string& assignment, const std::string& where) {
    // Overrides come from the command line, not from a parsed (UTF-8 checked) file: a key or
    // string that is not UTF-8 would make every later dump() of the scene throw.
    try {
        (void)json(assignment).dump();
    } catch (const json::type_error&) {
        fail_file(where, "override '{}' is not valid UTF-8", assignment);
    }
    size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        fail_file(where, "override '{}' must be key.path=value", assignment);
    std::string path = assignment.substr(0, eq);
    json value = parse_override_value(assignment.substr(eq + 1), where, assignment);
    std::vector<PathPart> parts = split_path(path, where, assignment);
    json* cur = &doc;
    std::string walked;
    for (size_t i = 0; i < parts.size(); ++i) {
        const PathPart& p = parts[i];
        bool last = i + 1 == parts.size();
        if (p.index >= 0) {
            walked += fmt::format("[{}]", p.index);
            if (!cur->is_array() || size_t(p.index) >= cur->size())
                fail_file(where, "override '{}': key path '{}' does not exist", assignment, walked);
            cur = &(*cur)[size_t(p.index)];
        } else {
            walked += (walked.empty() ? "" : ".") + p.key;
            if (!cur->is_object())
                fail_file(where, "override '{}': key path '{}' is not inside an object", assignment, walked);
            // An effect section the document leaves out (its keys all default) may be created:
            // `--set lod.tile_budget=1000` on a scene without "lod". Any other missing key is a typo.
            const std::vector<std::string> sections = section_names();
            if (!last && !cur->contains(p.key) && i == 0 &&
                std::find(sections.begin(), sections.end(), p.key) != sections.end())
                (*cur)[p.key] = json::object();
            if (!last && !cur->contains(p.key))
                fail_file(where, "override '{}': key path '{}' does not exist", assignment, walked);
            cur = &(*cur)[p.key];
        }
    }
    *cur = value;
}

Scene parse_scene(const json& input, const std::filesystem::path& where, const std::vector<std::string>& overrides) {
    const std::string file = where.string();
    json doc = input;
    for (const std::string& o : overrides) apply_override(doc, o, file);

    Scene s;
    s.path = where;
    s.json = doc;
    const std::filesystem::path base = where.has_parent_path() ? where.parent_path() : std::filesystem::path(".");
    Node root{doc, "", file};
    root.keys({"name", "units", "resolution", "frames", "camera", "meshes", "grooms", "lights", "effects", "simulation",
               "wind", "motion_vectors", "lod", "hat", "shadow_maps", "skin_shadows", "transparents", "composition"});

    s.name = root.has("name") ? root["name"].string() : where.stem().string();
    if (root.has("units")) {
        s.units = root["units"].string();
        // Everything downstream (radii, margins, light falloff) assumes metres; file
        // assets are brought to metres with their `scale`.
        if (s.units != "meters") root["units"].error(fmt::format("unsupported units '{}' (only \"meters\")", s.units));
    }
    if (root.has("resolution")) {
        Node r = root["resolution"];
        if (!r.j.is_array() || r.j.size() != 2) r.error(fmt::format("must be [width, height] (got {})", r.j.dump()));
        s.resolution = {int(r[size_t(0)].integer(1, 16384)), int(r[size_t(1)].integer(1, 16384))};
    }
    if (root.has("frames")) s.frames = uint32_t(root["frames"].integer(1, 1000000));
    if (root.has("camera")) s.camera = parse_camera(root["camera"]);

    if (root.has("meshes")) {
        Node ms = root["meshes"];
        ms.array();
        std::set<std::string> names;
        for (size_t i = 0; i < ms.j.size(); ++i) {
            s.meshes.push_back(parse_mesh(ms[i], i, base));
            if (!names.insert(s.meshes.back().name).second)
                ms[i].error(fmt::format("duplicate mesh name '{}'", s.meshes.back().name));
        }
    }
    if (root.has("grooms")) {
        Node gs = root["grooms"];
        gs.array();
        std::set<std::string> names;
        for (size_t i = 0; i < gs.j.size(); ++i) {
            GroomDesc g = parse_groom(gs[i], i, base);
            if (!names.insert(g.name).second) gs[i].error(fmt::format("duplicate groom name '{}'", g.name));
            if (!g.attach_to.empty() &&
                std::none_of(s.meshes.begin(), s.meshes.end(), [&](const MeshDesc& m) { return m.name == g.attach_to; }))
                gs[i]["attach_to"].error(fmt::format("names mesh '{}', which the scene does not have", g.attach_to));
            s.grooms.push_back(std::move(g));
        }
    }
    if (root.has("lights")) {
        Node ls = root["lights"];
        ls.array();
        for (size_t i = 0; i < ls.j.size(); ++i) s.lights.push_back(parse_light(ls[i]));
    }
    if (root.has("effects")) {
        Node es = root["effects"];
        es.array();
        const auto& known = known_effects();
        for (size_t i = 0; i < es.j.size(); ++i) {
            std::string e = es[i].string();
            if (std::find(known.begin(), known.end(), e) == known.end()) {
                std::string list;
                for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
                es[i].error(fmt::format("unknown effect '{}' (known: {})", e, list));
            }
            if (std::find(s.effects.begin(), s.effects.end(), e) != s.effects.end())
                es[i].error(fmt::format("effect '{}' is listed twice", e));
            s.effects.push_back(e);
        }
    }
    // Parameters of an effect the scene does not list would be ignored silently: refuse them.
    if (root.has("simulation")) {
        if (!s.has_effect("simulation") && !s.has_effect("wind"))
            root["simulation"].error("is given but the effects list has neither 'simulation' nor 'wind'");
        s.simulation = parse_simulation(root["simulation"], base);
    }
    if (root.has("wind")) {
        if (!s.has_effect("wind")) root["wind"].error("is given but the effects list has no 'wind'");
        s.wind = parse_wind(root["wind"]);
    } else if (s.has_effect("wind")) {
        root.error("the 'wind' effect needs a \"wind\" object (direction, strength, turbulence)");
    }
    if (root.has("motion_vectors")) {
        Node mv = root["motion_vectors"];
        if (!s.has_effect("motion-vectors")) mv.error("is given but the effects list has no 'motion-vectors'");
        s.motion_vectors.full_precision = section_values(mv, "motion_vectors")["full_precision"].get<bool>();
    }
    if (root.has("lod")) s.lod = parse_lod(root["lod"]);
    if (root.has("skin_shadows")) {
        Node ss = root["skin_shadows"];
        if (!s.has_effect("skin-shadows")) ss.error("is given but the effects list has no 'skin-shadows'");
        const json v = section_values(ss, "skin_shadows");
        s.skin_shadows.steps = v["steps"].get<uint32_t>();
        s.skin_shadows.ao_directions = v["ao_directions"].get<uint32_t>();
        s.skin_shadows.ao_steps = v["ao_steps"].get<uint32_t>();
        s.skin_shadows.ao_distance = v["ao_distance"].get<float>();
        s.skin_shadows.start_offset = v["start_offset"].get<float>();
        s.skin_shadows.grid_resolution = v["grid_resolution"].get<uint32_t>();
    }
    if (root.has("hat")) s.hat = parse_hat(root["hat"]);
    if (s.has_effect("hat-culling") && !s.hat) root.error("effect 'hat-culling' needs a \"hat\" object");
    if (root.has("shadow_maps")) {
        Node sm = root["shadow_maps"];
        if (!s.has_effect("shadow-maps")) sm.error("is given but the effects list has no 'shadow-maps'");
        s.shadow_maps = parse_shadow_maps(sm, base);
        std::set<std::string> proxied;
        for (size_t i = 0; i < s.shadow_maps.proxies.size(); ++i) {
            const std::string& g = s.shadow_maps.proxies[i].groom;
            Node key = sm["proxies"][i]["groom"];
            if (std::none_of(s.grooms.begin(), s.grooms.end(), [&](const GroomDesc& d) { return d.name == g; }))
                key.error(fmt::format("names groom '{}', which the scene does not have", g));
            if (!proxied.insert(g).second) key.error(fmt::format("groom '{}' already has a proxy", g));
        }
    }
    if (root.has("transparents")) {
        Node ts = root["transparents"];
        ts.array();
        std::set<std::string> names;
        uint64_t quads = 0;
        for (size_t i = 0; i < ts.j.size(); ++i) {
            s.transparents.push_back(parse_transparent(ts[i], i));
            const TransparentDesc& t = s.transparents.back();
            if (!names.insert(t.name).second) ts[i].error(fmt::format("duplicate transparent name '{}'", t.name));
            quads += t.quad_count();
        }
        // Every quad is tested by every pixel its screen bounds cover; keep that bounded.
        if (quads > 16384) ts.error(fmt::format("{} quads (glass panes plus particles) exceed the 16384 allowed", quads));
    }
    if (root.has("composition")) s.composition = parse_composition(root["composition"]);
    for (size_t i = 0; i < s.meshes.size(); ++i)
        if (s.meshes[i].animation && !s.has_effect("skinning"))
            root["meshes"][i]["animation"].error("animates the mesh, but without the 'skinning' effect the hair would not follow: add it");
    return s;
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
    std::ifstream in(file, std::ios::binary);
    if (!in) fail_file(file.string(), "cannot open the scene file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto guard = depth_guard(file.string(), "the document");
    json doc = json::parse(text, guard, false);
    if (doc.is_discarded()) {
        // Re-parse with exceptions for the position of the syntax error.
        try {
            doc = json::parse(text, guard);
        } catch (const json::exception& e) {  // parse_error, or out_of_range for a number beyond double
            fail_file(file.string(), "not valid JSON: {}", e.what());
        }
        fail_file(file.string(), "not valid JSON");
    }
    return parse_scene(doc, file, overrides);
}

CameraMatrices camera_matrices(const Scene& s, float frame) {
    CameraMatrices m;
    m.eye = s.camera.position.at(frame);
    glm::vec3 target = s.camera.target.at(frame);
    m.view = glm::lookAtRH(m.eye, target, s.camera.up);
    float aspect = float(s.resolution.x) / float(s.resolution.y);
    m.proj = glm::perspectiveRH_ZO(glm::radians(s.camera.fov_y_deg), aspect, s.camera.near, s.camera.far);
    m.proj[1][1] *= -1.f;  // Vulkan: +y points down in NDC
    m.view_proj = m.proj * m.view;
    return m;
}

LightAt light_at(const Light& l, float frame) {
    LightAt a;
    a.type = l.type;
    glm::vec3 d = l.direction.at(frame);
    float len = glm::length(d);
    a.direction = len > 0.f ? d / len : glm::vec3(0, -1, 0);
    a.position = l.position.at(frame);
    a.radiance = l.color * l.intensity;
    a.cos_half_angle = std::cos(glm::radians(l.angle_deg) * 0.5f);
    a.shadows = l.shadows;
    return a;
}

}  // namespace strandlab
