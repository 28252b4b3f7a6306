// The message of the strandlab::Error that parsing a scene document throws, or "" if it
// parses: shared by the scene parser's tests.
#pragma once
#include <string>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/core/scene.h"

namespace strandlab::test {

inline std::string scene_error(const nlohmann::json& doc, const char* where,
                               const std::vector<std::string>& overrides = {}) {
    try {
        parse_scene(doc, where, overrides);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace strandlab::test
