// `--set KEY=VALUE` of the commands that render or bake, split once for all of them: a
// method parameter (`method.KEY`, or a name the method declares), a pipeline option
// (`pipeline.KEY`, pipeline_params()), or else a scene key path (SCENE.md; the effects'
// sections among them, pipeline/core/effect_params.h), which load_scene applies and checks.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "methods/visibility_method.h"

namespace strandlab {

struct SetOverrides {
    std::vector<std::string> scene;                       // "key.path=value", as given
    nlohmann::json method = nlohmann::json::object();     // name -> value
    nlohmann::json pipeline = nlohmann::json::object();   // name -> value
};

// A value is JSON (16, 0.5, true, "text", [1,2]); anything else is a bare string.
nlohmann::json parse_set_value(const std::string& value);

// Throws strandlab::Error for an argument without '=' or an unknown pipeline option.
SetOverrides split_set_overrides(const std::vector<std::string>& sets, const VisibilityMethod& method);

}  // namespace strandlab
