#include "pipeline/app/set_overrides.h"

#include "pipeline/core/error.h"
#include "pipeline/renderer.h"

namespace strandlab {

nlohmann::json parse_set_value(const std::string& value) {
    try {
        return nlohmann::json::parse(value);
    } catch (const nlohmann::json::exception&) {
        return value;  // a bare string
    }
}

SetOverrides split_set_overrides(const std::vector<std::string>& sets, const VisibilityMethod& method) {
    SetOverrides out;
    const ParamTable table = method.parameters();
    for (const std::string& s : sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0) fail("--set '{}': expected key=value", s);
        const std::string key = s.substr(0, eq), value = s.substr(eq + 1);
        if (key.rfind("pipeline.", 0) == 0) {
            const std::string name = key.substr(9);
            if (!find_param(pipeline_params(), name)) {
                std::vector<std::string> known;
                for (auto& p : pipeline_params()) known.push_back("pipeline." + p.name);
                fail("--set {}: unknown pipeline option (known: {})", key, fmt::join(known, ", "));
            }
            out.pipeline[name] = parse_set_value(value);
        } else if (key.rfind("method.", 0) == 0) {
            out.method[key.substr(7)] = parse_set_value(value);  // configure() names the method if unknown
        } else if (find_param(table, key)) {
            out.method[key] = parse_set_value(value);
        } else {
            out.scene.push_back(s);
        }
    }
    return out;
}

}  // namespace strandlab
