#include "methods/reference/export_command.h"

#include <bit>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "methods/reference/path_tracer.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"

namespace strandlab {

namespace {

nlohmann::json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }

// Raw little-endian arrays: the reader (numpy.fromfile) needs no header.
template <typename T>
void write_array(const std::filesystem::path& file, const T* data, size_t count) {
    static_assert(std::endian::native == std::endian::little, "export writes little-endian arrays");
    std::ofstream f(file, std::ios::binary | std::ios::trunc);
    if (!f) fail_file(file.string(), "cannot open for writing");
    f.write(reinterpret_cast<const char*>(data), std::streamsize(count * sizeof(T)));
    if (!f) fail_file(file.string(), "write failed");
}

void write_obj(const std::filesystem::path& file, const Mesh& m) {
    std::ofstream f(file, std::ios::trunc);
    if (!f) fail_file(file.string(), "cannot open for writing");
    f << "# strandlab export-blender: mesh '" << m.name << "' in world space\n";
    // max_digits10 keeps the floats exact through the text round trip.
    for (const glm::vec3& p : m.positions) f << fmt::format("v {:.9g} {:.9g} {:.9g}\n", p.x, p.y, p.z);
    for (const glm::vec3& n : m.normals) f << fmt::format("vn {:.9g} {:.9g} {:.9g}\n", n.x, n.y, n.z);
    const bool normals = m.normals.size() == m.positions.size();
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        const uint32_t a = m.indices[3 * t] + 1, b = m.indices[3 * t + 1] + 1, c = m.indices[3 * t + 2] + 1;
        if (normals)
            f << fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", a, b, c);
        else
            f << fmt::format("f {} {} {}\n", a, b, c);
    }
    if (!f) fail_file(file.string(), "write failed");
}

const char* light_type_name(LightType t) {
    switch (t) {
        case LightType::Directional: return "directional";
        case LightType::Point: return "point";
        case LightType::Spot: return "spot";
        case LightType::Environment: return "environment";
    }
    return "unknown";
}

}  // namespace

std::filesystem::path write_blender_export(const Scene& scene, const SceneAssets& assets, float frame,
                                           const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) fail_file(dir.string(), "cannot create the output folder: {}", ec.message());

    nlohmann::json j;
    j["format"] = "strandlab-blender-export";
    j["version"] = 1;
    j["scene"] = scene.name;
    j["scene_file"] = scene.path.string();
    j["scene_hash"] = scene_hash(scene);
    j["units"] = scene.units;
    j["frame"] = frame;
    j["resolution"] = {scene.resolution.x, scene.resolution.y};

    const Camera& c = scene.camera;
    j["camera"] = {{"position", vec(c.position.at(frame))}, {"target", vec(c.target.at(frame))},
                   {"up", vec(c.up)},  {"fov_y_deg", c.fov_y_deg},
                   {"near", c.near},   {"far", c.far}};

    // Lights as the path tracer sees them: direction normalized and pointing from the light,
    // radiance = color * intensity (directional: irradiance on a perpendicular plane;
    // point/spot: radiant intensity, W/sr; environment: radiance, uniform over the sphere).
    j["lights"] = nlohmann::json::array();
    for (const Light& l : scene.lights) {
        const LightAt a = light_at(l, frame);
        nlohmann::json e{{"type", light_type_name(a.type)}, {"color", vec(l.color)}, {"intensity", l.intensity},
                         {"radiance", vec(a.radiance)}, {"shadows", a.shadows}};
        if (a.type == LightType::Directional || a.type == LightType::Spot) e["direction"] = vec(a.direction);
        if (a.type == LightType::Point || a.type == LightType::Spot) e["position"] = vec(a.position);
        if (a.type == LightType::Spot) e["angle_deg"] = l.angle_deg;
        j["lights"].push_back(e);
    }

    j["meshes"] = nlohmann::json::array();
    for (size_t k = 0; k < assets.meshes.size(); ++k) {
        const std::string file = fmt::format("mesh_{}.obj", k);
        write_obj(dir / file, assets.meshes[k]);
        j["meshes"].push_back({{"name", scene.meshes[k].name},
                               {"file", file},
                               {"triangles", assets.meshes[k].triangle_count()},
                               {"albedo", vec(scene.meshes[k].albedo)}});
    }

    j["grooms"] = nlohmann::json::array();
    for (size_t k = 0; k < assets.grooms.size(); ++k) {
        const Groom& g = assets.grooms[k];
        const HairMaterial& m = scene.grooms[k].material;
        const std::string stem = fmt::format("groom_{}", k);
        std::vector<float> radius(g.vertex_count(), m.radius);
        if (!g.thickness.empty()) radius = g.thickness;
        write_array(dir / (stem + "_points.f32"), &g.positions[0].x, 3 * g.vertex_count());
        write_array(dir / (stem + "_offsets.u32"), g.strand_offsets.data(), g.strand_offsets.size());
        write_array(dir / (stem + "_radius.f32"), radius.data(), radius.size());
        nlohmann::json mat{{"sigma_a", vec(hair_absorption(m))},
                           {"sigma_a_units", "per unit fibre radius"},
                           {"melanin", m.melanin},
                           {"melanin_redness", m.melanin_redness},
                           {"sigma_a_given", m.sigma_a.has_value()},
                           {"beta_m", m.beta_m},
                           {"beta_n", m.beta_n},
                           {"alpha_deg", m.alpha_deg},
                           {"eta", m.eta},
                           {"radius", m.radius},
                           {"lobe_scale", vec(m.lobe_scale)}};
        j["grooms"].push_back({{"name", scene.grooms[k].name},
                               {"strands", g.strand_count()},
                               {"vertices", g.vertex_count()},
                               {"points", stem + "_points.f32"},
                               {"offsets", stem + "_offsets.u32"},
                               {"radius", stem + "_radius.f32"},
                               {"material", mat}});
    }

    const auto json_path = dir / "blender_scene.json";
    std::ofstream f(json_path, std::ios::trunc);
    f << j.dump(2) << "\n";
    if (!f) fail_file(json_path.string(), "cannot write");
    return json_path;
}

namespace {

struct ExportArgs {
    std::filesystem::path scene, out;
    std::vector<std::string> overrides;
    float frame = 0.f;
};

}  // namespace

void add_export_command(CLI::App& app) {
    auto args = std::make_shared<ExportArgs>();
    CLI::App* cmd = app.add_subcommand(
        "export-blender", "Write the resolved scene (grooms, meshes, camera, lights, materials) for Blender/Cycles");
    cmd->add_option("scene", args->scene, "Scene file (JSON)")->required();
    cmd->add_option("--out", args->out, "Output folder")->required();
    cmd->add_option("--set", args->overrides, "Scene override key.path=value (repeat --set for each)")
        ->allow_extra_args(false);
    cmd->add_option("--frame", args->frame, "Frame of an animated scene")->capture_default_str();
    cmd->callback([args] {
        const Scene scene = load_scene(args->scene, args->overrides);
        if (args->frame < 0.f || args->frame > float(scene.frames - 1))
            fail_file(args->scene.string(), "--frame {} is outside the scene's frames [0, {}]", args->frame,
                      scene.frames - 1);
        const SceneAssets assets = load_assets(scene);
        const auto file = write_blender_export(scene, assets, args->frame, args->out);
        size_t strands = 0;
        for (const Groom& g : assets.grooms) strands += g.strand_count();
        spdlog::info("export-blender {}: {} grooms ({} strands), {} meshes -> {}", scene.name, assets.grooms.size(),
                     strands, assets.meshes.size(), file.string());
    });
}

}  // namespace strandlab
