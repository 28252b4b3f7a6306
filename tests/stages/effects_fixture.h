// Scenes edited in code for the effect tests: a copy of a scene file with a JSON edit,
// written next to the test's temporary files (procedural assets only, so no relative paths).
#pragma once
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "frame_fixture.h"

namespace strandlab::test {

inline std::string edited_scene(const std::string& name, const std::string& tag,
                                const std::function<void(nlohmann::json&)>& edit) {
    std::ifstream in(scene_path(name));
    nlohmann::json j = nlohmann::json::parse(in);
    edit(j);
    std::string file = ::testing::TempDir() + "strandlab_" + tag + ".json";
    std::ofstream(file) << j.dump(2);
    return file;
}

}  // namespace strandlab::test
