#include "pipeline/core/frame_lights.h"

#include <cmath>

#include "pipeline/core/error.h"

namespace strandlab {

using namespace shader;

std::vector<glm::vec3> environment_directions() {
    std::vector<glm::vec3> d;
    const float golden = float(M_PI) * (3.f - std::sqrt(5.f));
    for (uint32_t i = 0; i < ENV_DIRECTIONS; ++i) {
        float y = 1.f - 2.f * (i + 0.5f) / ENV_DIRECTIONS, r = std::sqrt(1.f - y * y), a = golden * i;
        d.push_back({r * std::cos(a), y, r * std::sin(a)});
    }
    return d;
}

std::vector<LightGpu> frame_lights(const Scene& scene, float frame, glm::vec3* environment) {
    std::vector<LightGpu> out;
    if (environment) *environment = glm::vec3(0.f);
    for (auto& l : scene.lights) {
        LightAt a = light_at(l, frame);
        if (l.type == LightType::Environment) {
            if (environment) *environment += a.radiance;
            for (auto& d : environment_directions())
                // Light travels along -d; each direction carries its share of the sphere.
                out.push_back({glm::vec4(-d, float(LIGHT_DIRECTIONAL | LIGHT_ENV_FLAG)), glm::vec4(0.f),
                               glm::vec4(a.radiance * float(4.0 * M_PI / ENV_DIRECTIONS), a.shadows ? 1.f : 0.f)});
            continue;
        }
        uint32_t type = l.type == LightType::Directional ? LIGHT_DIRECTIONAL
                        : l.type == LightType::Point     ? LIGHT_POINT
                                                         : LIGHT_SPOT;
        out.push_back({glm::vec4(a.direction, float(type)), glm::vec4(a.position, a.cos_half_angle),
                       glm::vec4(a.radiance, a.shadows ? 1.f : 0.f)});
    }
    if (out.size() > MAX_LIGHTS)
        fail_file(scene.path.string(), "{} lights (an environment counts {}) exceed the pipeline's {}", out.size(),
                  ENV_DIRECTIONS, MAX_LIGHTS);
    return out;
}

}  // namespace strandlab
