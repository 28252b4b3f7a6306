// One parameter table for methods, effects and pipeline options (issue 12): each parameter
// is described once (name, default, range or choices, description), listed from that
// description (`strandlab methods`, `strandlab effects`, the render JSON) and validated by
// one generic check. A method's table is its `parameters()`; an effect's is the scalar keys of
// its scene section (pipeline/core/effect_params.h); the pipeline's is pipeline_params()
// (pipeline/renderer.h).
#pragma once
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace strandlab {

struct Param {
    enum class Kind { Flag, Integer, Real, Text, Choice, Vec3 };
    std::string name;
    Kind kind = Kind::Text;
    nlohmann::json default_value;
    std::string description;
    // Integer, Real and each Vec3 component: within [min, max] ((min, max] with min_open).
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_open = false;
    std::vector<std::string> choices;  // Choice: the values allowed

    // "1..64", "(0, 1]", ">= 0", "sh | sg | zonal", "true | false", "text", "[x, y, z]".
    std::string range_text() const;
    nlohmann::json to_json() const;  // name, kind, default, range, description
};

Param flag(std::string name, bool def, std::string description);
Param integer(std::string name, int64_t def, int64_t lo, int64_t hi, std::string description);
Param real(std::string name, double def, double lo, double hi, std::string description, bool lo_open = false);
Param text(std::string name, std::string def, std::string description);
Param choice(std::string name, std::string def, std::vector<std::string> choices, std::string description);
Param vec3(std::string name, std::array<double, 3> def, double lo, double hi, std::string description);

using ParamTable = std::vector<Param>;

// A bound a parameter does not have (real("x", 1, 0, kUnbounded, ...): x >= 0).
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// Reports a bad value: `key` and what is wrong with it. Must throw (strandlab::Error).
using ParamError = std::function<void(const std::string& key, const std::string& problem)>;

// Checks one value against its parameter (type, range, choices; an integer may be written
// as an integral float, a flag as 0 or 1) and returns it normalized (a Real as a float, an
// Integer as an integer, a Flag as a boolean).
nlohmann::json check_param(const Param& p, const nlohmann::json& value, const ParamError& error);

// Every parameter of `table`, defaults overridden by `overrides` (an object); an unknown name
// is reported through `error` with the known ones.
nlohmann::json resolve_params(const ParamTable& table, const nlohmann::json& overrides, const ParamError& error);

// Errors "OWNER: parameter 'KEY' PROBLEM" (strandlab::Error), for methods and the pipeline.
ParamError param_error(const std::string& owner);

nlohmann::json params_json(const ParamTable& table);
const Param* find_param(const ParamTable& table, const std::string& name);

}  // namespace strandlab
