#include "pipeline/effect.h"

#include <map>

#include "pipeline/effects/culling.h"
#include "pipeline/effects/lod.h"
#include "pipeline/effects/motion_vectors.h"
#include "pipeline/effects/shadow_maps.h"
#include "pipeline/effects/simulation.h"
#include "pipeline/effects/skin_shadows.h"
#include "pipeline/effects/skinning.h"
#include "pipeline/effects/wind.h"

namespace strandlab {

// Built-in effects: one line per implementation (explicit, so static linking keeps them).
static std::map<std::string, EffectFactory>& effect_registry() {
    static std::map<std::string, EffectFactory> r{
        {"lod", [] { return std::make_unique<LodEffect>(); }},
        {"culling", [] { return std::make_unique<CullingEffect>(); }},
        {"occlusion-culling", [] { return std::make_unique<OcclusionCullingEffect>(); }},
        {"hat-culling", [] { return std::make_unique<HatCullingEffect>(); }},
        {"simulation", [] { return std::make_unique<SimulationEffect>(); }},
        {"wind", [] { return std::make_unique<WindEffect>(); }},
        {"skinning", [] { return std::make_unique<SkinningEffect>(); }},
        {"motion-vectors", [] { return std::make_unique<MotionVectorsEffect>(); }},
        {"skin-shadows", [] { return std::make_unique<SkinShadowsEffect>(); }},
        {"shadow-maps", [] { return std::make_unique<ShadowMapsEffect>(); }},
    };
    return r;
}

void register_effect(const std::string& name, EffectFactory f) { effect_registry()[name] = std::move(f); }

std::unique_ptr<Effect> create_effect(const std::string& name) {
    auto it = effect_registry().find(name);
    return it == effect_registry().end() ? nullptr : it->second();
}

std::vector<std::string> registered_effects() {
    std::vector<std::string> out;
    for (auto& [n, f] : effect_registry()) out.push_back(n);
    return out;
}

}  // namespace strandlab
