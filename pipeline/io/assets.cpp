// Builds a scene's meshes and grooms in world space. Procedural grooms live in the
// procedural head's space, so they follow the head they attach to; file grooms share their
// file's frame with their mesh file and carry their own scale and transform.
// The material radius is the fibre radius of grooms without per-vertex thickness; file
// thickness (when present) is kept and scaled with the groom.
#include "pipeline/core/assets.h"

#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {
namespace {

// Followers used when a file holds guide strands and the scene says nothing about them.
constexpr uint32_t kDefaultFollowersPerGuide = 16;

void require_file(const Scene& scene, const std::filesystem::path& file, const std::string& key) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        fail_file(scene.path.string(), "{}: file '{}' does not exist", key, file.string());
}

}  // namespace

SceneAssets load_assets(const Scene& scene) {
    SceneAssets out;
    const std::string file = scene.path.string();

    for (size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshDesc& d = scene.meshes[i];
        const std::string key = fmt::format("meshes[{}]", i);
        Mesh m;
        if (d.procedural == "head") {
            m = make_procedural_head();
        } else if (d.procedural == "plane") {
            m = make_procedural_plane();
        } else if (d.procedural == "shoulders") {
            m = make_procedural_shoulders();
        } else {
            require_file(scene, d.file, key + ".file");
            m = load_mesh(d.file);
        }
        m.name = d.name;
        transform_mesh(m, d.transform.matrix());
        m.validate(fmt::format("{}: {} '{}'", file, key, d.name));
        out.meshes.push_back(std::move(m));
    }

    for (size_t i = 0; i < scene.grooms.size(); ++i) {
        const GroomDesc& d = scene.grooms[i];
        const std::string key = fmt::format("grooms[{}]", i);
        Groom g;
        uint64_t seed = 1;
        if (d.procedural) {
            g = make_procedural_groom(*d.procedural);
            seed = d.procedural->seed;
            if (d.followers.per_guide > 0) g = make_followers(g, d.followers);  // in head space
            glm::mat4 xf = d.transform.matrix();
            float scale = d.transform.scale;
            for (const MeshDesc& m : scene.meshes) {
                if (m.name == d.attach_to && m.procedural == "head") {
                    xf = m.transform.matrix() * xf;
                    scale *= m.transform.scale;
                }
            }
            transform_groom(g, xf, scale);
        } else {
            require_file(scene, d.file, key + ".file");
            g = load_groom(d.file);
            transform_groom(g, glm::scale(glm::mat4(1.f), glm::vec3(d.scale)), d.scale);
            Followers f = d.followers;
            // A scene built in code may carry no document; then the scene said nothing.
            const nlohmann::json& js = scene.json;
            bool said = js.is_object() && js.contains("grooms") && js["grooms"].is_array() &&
                        i < js["grooms"].size() && js["grooms"][i].is_object() && js["grooms"][i].contains("followers");
            if (f.per_guide == 0 && g.guides && !said) f.per_guide = kDefaultFollowersPerGuide;
            if (f.per_guide > 0) {
                g = make_followers(g, f);
                seed = f.seed;
            }
            transform_groom(g, d.transform.matrix(), d.transform.scale);
        }
        g.name = d.name;
        shuffle_strands(g, seed);
        g.validate(fmt::format("{}: {} '{}'", file, key, d.name));
        out.grooms.push_back(std::move(g));
    }
    return out;
}

}  // namespace strandlab
