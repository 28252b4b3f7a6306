#include "pipeline/effects/wind.h"

namespace strandlab {

glm::vec3 wind_at(const Scene& scene, float frame) {
    if (!scene.wind || !scene.traits().wind) return glm::vec3(0.f);
    glm::vec3 d = scene.wind->direction.at(frame);
    float l = glm::length(d);
    return l > 0.f ? d / l * scene.wind->strength.at(frame) : glm::vec3(0.f);
}

void WindEffect::update_frame(FrameUpdate& f) {
    glm::vec3 w = wind_at(f.scene, f.frame);
    f.report["wind"] = {{"acceleration", {w.x, w.y, w.z}},
                        {"turbulence", f.scene.wind ? f.scene.wind->turbulence : 0.f},
                        {"frequency", f.scene.wind ? f.scene.wind->frequency : 0.f}};
}

}  // namespace strandlab
