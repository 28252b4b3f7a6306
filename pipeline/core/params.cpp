#include "pipeline/core/params.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "pipeline/core/error.h"

namespace strandlab {

namespace {

std::string number_text(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{}", v);
}

std::string bounds_text(const Param& p) {
    const bool lo = std::isfinite(p.min), hi = std::isfinite(p.max);
    if (p.kind == Param::Kind::Integer && lo && hi) return fmt::format("{}..{}", p.min, p.max);
    if (lo && hi) return fmt::format("{}{}, {}]", p.min_open ? "(" : "[", number_text(p.min), number_text(p.max));
    if (lo) return fmt::format("{} {}", p.min_open ? ">" : ">=", number_text(p.min));
    if (hi) return fmt::format("<= {}", number_text(p.max));
    return "any";
}

bool in_bounds(const Param& p, double v) {
    return (p.min_open ? v > p.min : v >= p.min) && v <= p.max;
}

Param make(std::string name, Param::Kind kind, nlohmann::json def, std::string description) {
    Param p;
    p.name = std::move(name);
    p.kind = kind;
    p.default_value = std::move(def);
    p.description = std::move(description);
    return p;
}

}  // namespace

std::string Param::range_text() const {
    switch (kind) {
    case Kind::Flag: return "true | false";
    case Kind::Text: return "text";
    case Kind::Choice: return fmt::format("{}", fmt::join(choices, " | "));
    case Kind::Vec3: return fmt::format("[x, y, z], each {}", bounds_text(*this));
    default: return bounds_text(*this);
    }
}

nlohmann::json Param::to_json() const {
    static const char* kinds[] = {"flag", "integer", "real", "text", "choice", "vec3"};
    return {{"name", name}, {"kind", kinds[int(kind)]}, {"default", default_value}, {"range", range_text()},
            {"description", description}};
}

Param flag(std::string name, bool def, std::string description) {
    return make(std::move(name), Param::Kind::Flag, def, std::move(description));
}

Param integer(std::string name, int64_t def, int64_t lo, int64_t hi, std::string description) {
    Param p = make(std::move(name), Param::Kind::Integer, def, std::move(description));
    p.min = double(lo);
    p.max = double(hi);
    return p;
}

Param real(std::string name, double def, double lo, double hi, std::string description, bool lo_open) {
    Param p = make(std::move(name), Param::Kind::Real, def, std::move(description));
    p.min = lo;
    p.max = hi;
    p.min_open = lo_open;
    return p;
}

Param text(std::string name, std::string def, std::string description) {
    return make(std::move(name), Param::Kind::Text, std::move(def), std::move(description));
}

Param choice(std::string name, std::string def, std::vector<std::string> choices, std::string description) {
    Param p = make(std::move(name), Param::Kind::Choice, std::move(def), std::move(description));
    p.choices = std::move(choices);
    return p;
}

Param vec3(std::string name, std::array<double, 3> def, double lo, double hi, std::string description) {
    Param p = make(std::move(name), Param::Kind::Vec3, nlohmann::json(def), std::move(description));
    p.min = lo;
    p.max = hi;
    return p;
}

nlohmann::json check_param(const Param& p, const nlohmann::json& v, const ParamError& error) {
    auto bad = [&](const std::string& what) {
        error(p.name, fmt::format("must be {} (got {})", what, v.dump()));
        throw Error("unreachable: a ParamError returned");  // ParamError must throw
    };
    auto number = [&](const nlohmann::json& x) -> double {
        if (!x.is_number()) bad(p.kind == Param::Kind::Integer ? "an integer " + p.range_text() : "a number " + p.range_text());
        double d = x.get<double>();
        if (!std::isfinite(d) || std::abs(d) > 3.0e38) bad("finite");
        return d;
    };
    switch (p.kind) {
    case Param::Kind::Flag:
        // 0 and 1 too: what a shell loop over `--set key=$i` writes.
        if (v.is_number_integer() && (v.get<int64_t>() == 0 || v.get<int64_t>() == 1)) return v.get<int64_t>() == 1;
        if (!v.is_boolean()) bad("true or false");
        return v;
    case Param::Kind::Text:
        if (!v.is_string()) bad("a string");
        return v;
    case Param::Kind::Choice:
        if (!v.is_string() || std::find(p.choices.begin(), p.choices.end(), v.get<std::string>()) == p.choices.end())
            bad("one of " + p.range_text());
        return v;
    case Param::Kind::Integer: {
        // An integral float (4.0) is an integer; unsigned values beyond int64 are out of range.
        if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX)) bad("an integer " + p.range_text());
        double d = number(v);
        if (std::floor(d) != d || !in_bounds(p, d)) bad("an integer " + p.range_text());
        return v.is_number_integer() ? v : nlohmann::json(int64_t(d));
    }
    case Param::Kind::Real: {
        double d = number(v);
        if (!in_bounds(p, d)) bad("a number " + p.range_text());
        return nlohmann::json(d);
    }
    case Param::Kind::Vec3: {
        if (!v.is_array() || v.size() != 3) bad("an array of 3 numbers");
        nlohmann::json out = nlohmann::json::array();
        for (auto& c : v) {
            double d = number(c);
            if (!in_bounds(p, d)) bad("3 numbers, each " + bounds_text(p));
            out.push_back(d);
        }
        return out;
    }
    }
    return v;
}

nlohmann::json resolve_params(const ParamTable& table, const nlohmann::json& overrides, const ParamError& error) {
    nlohmann::json out = nlohmann::json::object();
    for (auto& p : table) out[p.name] = p.default_value;
    if (!overrides.is_object()) {
        error("", fmt::format("parameters must be an object (got {})", overrides.dump()));
        throw Error("unreachable: a ParamError returned");
    }
    for (auto& [key, value] : overrides.items()) {
        const Param* p = find_param(table, key);
        if (!p) {
            std::vector<std::string> known;
            for (auto& q : table) known.push_back(q.name);
            error(key, fmt::format("is not a parameter (parameters: {})", known.empty() ? "none" : fmt::format("{}", fmt::join(known, ", "))));
            throw Error("unreachable: a ParamError returned");
        }
        out[key] = check_param(*p, value, error);
    }
    return out;
}

ParamError param_error(const std::string& owner) {
    return [owner](const std::string& key, const std::string& problem) {
        if (key.empty()) fail("{}: {}", owner, problem);
        fail("{}: parameter '{}' {}", owner, key, problem);
    };
}

nlohmann::json params_json(const ParamTable& table) {
    nlohmann::json out = nlohmann::json::array();
    for (auto& p : table) out.push_back(p.to_json());
    return out;
}

const Param* find_param(const ParamTable& table, const std::string& name) {
    for (auto& p : table)
        if (p.name == name) return &p;
    return nullptr;
}

}  // namespace strandlab
