// The `wind` effect: the scene's `wind` (direction, strength, turbulence) drives the
// simulation, which it requires; the simulate pass applies it (no pass of its own). It
// reports the wind of each frame.
#pragma once
#include "pipeline/effect.h"

namespace strandlab {

// The wind acceleration of a scene at a frame (zero without `wind`), world space.
glm::vec3 wind_at(const Scene& scene, float frame);

class WindEffect : public Effect {
public:
    std::string name() const override { return "wind"; }
    std::string description() const override { return "an animated acceleration field with gusts on the simulated hair"; }
    std::vector<std::string> sections() const override { return {"wind"}; }
    std::vector<std::string> requires_effects() const override { return {"simulation"}; }
    void update_frame(FrameUpdate& f) override;
};

}  // namespace strandlab
