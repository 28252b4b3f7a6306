// `strandlab render`: one scene, one method, images + JSON report. Also used by the main
// job and the experiment runner.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace strandlab {

struct RenderRequest {
    std::filesystem::path scene;
    std::string method = "unshadowed";
    std::filesystem::path out_dir;
    std::string device;
    std::vector<std::string> sets;  // key=value: method parameters, pipeline.* options, else scene keys
    int timed_frames = 5;
    int warmup_frames = 1;
    double warmup_s = 0;  // warm-up also lasts at least this long (a GPU idle before runs at low clocks)
    int frames = 0;                 // > 0: render frames 0..frames-1 (else the scene's `frames` if > 1)
    bool validation = false;
    bool pipeline_stats = false;  // the report's "pipeline_statistics" (gpu::ContextOptions::pipeline_stats)
};

// Renders and writes DIR/METHOD.{exr|pfm,png,json}; returns the JSON report.
nlohmann::json run_render(const RenderRequest& req);

}  // namespace strandlab
