#include <map>

#include "methods/deep_opacity.h"
#include "methods/baked_sh.h"
#include "methods/probes.h"
#include "methods/unshadowed.h"
#include "methods/volume_raymarch.h"
#include "methods/visibility_method.h"
#include "pipeline/core/error.h"

namespace strandlab {

namespace {
std::vector<std::pair<std::string, MethodFactory>>& registry() {
    // Registration order is the order `strandlab methods` prints: unshadowed first.
    static std::vector<std::pair<std::string, MethodFactory>> r{
        {"unshadowed", [] { return std::make_unique<UnshadowedMethod>(); }},
        {"baked-sh", [] { return std::make_unique<BakedShMethod>(); }},
        {"volume-raymarch", [] { return std::make_unique<VolumeRaymarchMethod>(); }},
        {"deep-opacity", [] { return std::make_unique<DeepOpacityMethod>(); }},
        {"probes", [] { return std::make_unique<ProbesMethod>(); }},
    };
    return r;
}
}  // namespace

void register_method(const std::string& name, MethodFactory f) {
    for (auto& [n, factory] : registry())
        if (n == name) { factory = std::move(f); return; }
    registry().push_back({name, std::move(f)});
}

std::vector<std::string> method_names() {
    std::vector<std::string> out;
    for (auto& [n, f] : registry()) out.push_back(n);
    return out;
}

std::unique_ptr<VisibilityMethod> create_method(const std::string& name) {
    for (auto& [n, f] : registry())
        if (n == name) {
            auto m = f();
            m->configure(nlohmann::json::object());
            return m;
        }
    std::string known;
    for (auto& n : method_names()) known += (known.empty() ? "" : ", ") + n;
    fail("unknown method '{}' (known: {})", name, known);
}

void VisibilityMethod::configure(const nlohmann::json& overrides) {
    // Overrides accumulate over calls; each is checked against the declared table.
    nlohmann::json merged = params_.empty() ? nlohmann::json::object() : params_;
    for (auto& [key, value] : overrides.items()) merged[key] = value;
    params_ = resolve_params(parameters(), merged, param_error("method '" + name() + "'"));
}

}  // namespace strandlab
