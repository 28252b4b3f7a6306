// The pipelines' compiler statistics (gpu::Context::pipeline_statistics) for reports:
// `render --pipeline-stats` writes them into its JSON, `bench raster --pipeline-stats` prints them.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/gpu/context.h"

namespace strandlab {

// {"supported": bool, "why_not": "...", "programs": {"name[spec]": {"Register Count": 40, ...}}}
nlohmann::json pipeline_statistics_json(const gpu::Context& ctx);
// One line a program: "name[spec]: Register Count 40, ...", or one line saying why there are none.
std::string pipeline_statistics_text(const gpu::Context& ctx);

}  // namespace strandlab
