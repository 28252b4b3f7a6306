#include "pipeline/effect.h"

#include <map>

namespace strandlab {

// Built-in effects: one line per implementation (explicit, so static linking keeps them).
static std::map<std::string, EffectFactory>& effect_registry() {
    static std::map<std::string, EffectFactory> r{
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
