// strandlab: the CLI. `strandlab-rt` is the same program without the offline side, so it
// runs on any machine with a Vulkan driver (no Embree, OpenVDB or OpenEXR).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>

#include "pipeline/app/commands.h"
#include "pipeline/core/error.h"

int main(int argc, char** argv) {
    // Logs and errors go to stderr (spdlog's default logger writes to stdout): stdout carries
    // only what a command prints, so `inspect FILE --json > out.json` stays parseable.
    spdlog::set_default_logger(
        std::make_shared<spdlog::logger>("", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
    CLI::App app{"strandlab: a research testbed for self-shadowing of strand-based hair"};
    app.require_subcommand(1);
    app.set_help_all_flag("--help-all", "Print help for every subcommand");
    bool verbose = false;
    app.add_flag("-v,--verbose", verbose, "Log debug messages");
    app.parse_complete_callback([&] { spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info); });
    strandlab::add_runtime_commands(app);
#ifdef STRANDLAB_FULL
    strandlab::add_offline_commands(app);
#endif
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const strandlab::Error& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const std::exception& e) {
        // Not a user error: still a message and an exit code, never an abort.
        spdlog::error("internal error: {}", e.what());
        return 3;
    }
    return 0;
}
