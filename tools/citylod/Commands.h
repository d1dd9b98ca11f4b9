#pragma once
// One file per subcommand. Each registers its options on the app and returns the function that runs it;
// main() calls the one the user chose and turns its Result into an exit code.

#include "citylod/core/Result.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>

namespace citylod::cli {

using Command = std::function<Result<void>()>;

// Number checks for options, with a short message ("--fog: must be a number >= 0, not '-1'"): CLI11's
// NonNegativeNumber and PositiveNumber spell out their range up to DBL_MAX in full. Text that is not a
// whole finite number (empty, "abc", "1x", "1e400") is refused too.
inline std::string checkNumber(const std::string& text, bool zeroAllowed) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0' || !std::isfinite(v) || v < 0.0 || (!zeroAllowed && v == 0.0))
        return std::string("must be a number ") + (zeroAllowed ? ">= 0" : "> 0") + ", not '" + text + "'";
    return {};
}
inline const CLI::Validator kNonNegative{[](std::string& v) { return checkNumber(v, true); }, "NONNEGATIVE", "NonNegative"};
inline const CLI::Validator kPositive{[](std::string& v) { return checkNumber(v, false); }, "POSITIVE", "Positive"};

// Exit codes shared by all subcommands.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;    // platform, GL or I/O failure: the input may be fine
constexpr int kExitBadInput = 2;   // the input (file or arguments) is wrong

Command registerRender(CLI::App& app);
Command registerView(CLI::App& app);
Command registerPath(CLI::App& app);
Command registerInspect(CLI::App& app);
Command registerGenerate(CLI::App& app);
Command registerCluster(CLI::App& app);
Command registerBuild(CLI::App& app);
Command registerSection(CLI::App& app);   // cmd_section.cpp
Command registerBench(CLI::App& app);       // cmd_bench.cpp
Command registerBenchBuild(CLI::App& app);  // cmd_bench_build.cpp
Command registerCompare(CLI::App& app);     // cmd_compare.cpp
// Tileset summary (cmd_build.cpp): nodes, triangles, bytes and error range per level.
Result<void> inspectTileset(const std::string& path, bool json);

} // namespace citylod::cli
