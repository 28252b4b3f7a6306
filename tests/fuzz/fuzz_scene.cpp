// The scene parser with --set overrides (pipeline/core/scene.cpp, load_scene). The input is
// the scene JSON text, then optionally NUL bytes, each followed by one override string
// ("key.path=value", as after --set): "{...}\0resolution=64,64\0camera.fov_y_deg=40".
// A scene that loads is evaluated as the renderer does first (camera matrices and lights at
// a few frames) and its document is serialized, as outputs and bake hashes do.
#include <string_view>
#include <vector>

#include "pipeline/core/scene.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view in(reinterpret_cast<const char*>(data), size);
    size_t end = in.find('\0');
    const std::string_view text = in.substr(0, end);
    std::vector<std::string> overrides;
    while (end != std::string_view::npos && overrides.size() < 8) {
        const size_t start = end + 1;
        end = in.find('\0', start);
        overrides.emplace_back(in.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    }
    const auto file = strandlab::fuzz::write_input(data, text.size(), "scene.json");
    strandlab::fuzz::loads_or_names_file(file, [&] {
        const strandlab::Scene s = strandlab::load_scene(file, overrides);
        for (float frame : {0.f, 0.5f, float(s.frames - 1)}) {
            (void)strandlab::camera_matrices(s, frame);
            for (const strandlab::Light& l : s.lights) (void)strandlab::light_at(l, frame);
        }
        (void)s.json.dump();
    });
    return 0;
}
