#include "pipeline/app/pipeline_stats_report.h"

#include <fmt/format.h>

namespace strandlab {

nlohmann::json pipeline_statistics_json(const gpu::Context& ctx) {
    nlohmann::json programs = nlohmann::json::object();
    for (const auto& [key, stats] : ctx.pipeline_statistics) {
        nlohmann::json s = nlohmann::json::object();
        for (const auto& st : stats) s[st.name] = st.value;
        programs[key] = s;
    }
    return {{"supported", ctx.capture_statistics}, {"why_not", ctx.statistics_unsupported}, {"programs", programs}};
}

std::string pipeline_statistics_text(const gpu::Context& ctx) {
    if (!ctx.capture_statistics) return fmt::format("pipeline statistics: none ({})\n", ctx.statistics_unsupported);
    std::string out = "pipeline statistics:\n";
    for (const auto& [key, stats] : ctx.pipeline_statistics) {
        out += "  " + key + ":";
        for (size_t i = 0; i < stats.size(); ++i) out += fmt::format("{} {} {:g}", i ? "," : "", stats[i].name, stats[i].value);
        out += "\n";
    }
    return out;
}

}  // namespace strandlab
