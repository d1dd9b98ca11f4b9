// citylod: one executable, one subcommand per file (cmd_*.cpp).

#include "Commands.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

int main(int argc, char** argv) {
    using namespace citylod;
    auto logger = spdlog::stderr_color_mt("citylod");
    logger->set_pattern("citylod: %^%l%$: %v");
    spdlog::set_default_logger(logger);
    spdlog::set_level(spdlog::level::info);

    CLI::App app{"citylod: level-of-detail engine for large 3D city districts.\n"
                 "Builds hierarchical, generalized 3D Tiles from city models and flies through them in real time\n"
                 "(windowed with GLFW, or headless through EGL for benchmarks, screenshots and CI)."};
    app.require_subcommand(1);
    bool verbose = false, quiet = false;
    app.add_flag("-v,--verbose", verbose, "Log debug messages (GL driver messages included)");
    app.add_flag("-q,--quiet", quiet, "Log errors only");
    app.footer("Exit codes: 0 success, 1 failure (platform, GL, I/O), 2 bad input or arguments.\n"
               "Run `citylod <command> --help` for a command's options.");

    std::vector<std::pair<CLI::App*, cli::Command>> commands;
    auto add = [&](cli::Command (*reg)(CLI::App&)) {
        const std::size_t before = app.get_subcommands({}).size();
        cli::Command c = reg(app);
        commands.emplace_back(app.get_subcommands({}).at(before), std::move(c));
    };
    add(cli::registerRender);
    add(cli::registerView);
    add(cli::registerPath);
    add(cli::registerInspect);
    add(cli::registerGenerate);
    add(cli::registerCluster);
    add(cli::registerBuild);
    add(cli::registerSection);
    add(cli::registerBench);
    add(cli::registerBenchBuild);
    add(cli::registerCompare);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return cli::kExitBadInput;
    }
    if (verbose) spdlog::set_level(spdlog::level::debug);
    if (quiet) spdlog::set_level(spdlog::level::err);

    for (auto& [sub, run] : commands) {
        if (!sub->parsed()) continue;
        Result<void> r = run();
        if (r) return cli::kExitOk;
        spdlog::error("{}", r.error().message);
        switch (r.error().code) {
        case ErrorCode::NotFound:
        case ErrorCode::InvalidInput:
        case ErrorCode::Unsupported: return cli::kExitBadInput;
        default: return cli::kExitFailure;
        }
    }
    return cli::kExitFailure;
}
