#pragma once
// Command-line options shared by `render` and `view` for tilesets: LoD threshold and metric, debug view,
// streaming budgets. One place, so both commands select and stream the same way.

#include "citylod/core/Result.h"
#include "citylod/engine/TilesetView.h"

#include <CLI/CLI.hpp>

#include <string>

namespace citylod::cli {

struct TilesetCliOptions {
    double tau = 120.0;
    double sse = 16.0;
    std::string metric = "pixels";    // pixels | sse
    std::string distance = "depth";   // depth | sphere
    std::string debug = "none";       // none | level | bounds | wireframe
    double hysteresis = 0.1;
    double uploadBudgetMs = 2.0;
    double memoryMiB = 512.0;
    unsigned workers = 2;
    double decodeShare = 0.0;         // StreamerOptions::decodeCoreShare (0: no pacing)
    unsigned maxLoads = 8;
    unsigned maxDrawLevel = 65535;    // nodes above this level are always refined (LodOptions::maxDrawLevel)
    std::string occlusion = "on";     // on | off (TilesetViewOptions::occlusionCulling)
    unsigned crossFadeFrames = 0;     // TilesetViewOptions::crossFadeFrames (0: off)
    double frameBudgetMs = 0.0;       // TilesetViewOptions::frameBudget.budgetMs (0: off)
    double frameBudgetMaxScale = 4.0; // TilesetViewOptions::frameBudget.maxScale

    Result<TilesetViewOptions> toViewOptions() const;
};

void addTilesetOptions(CLI::App& app, TilesetCliOptions& o);

// A tileset argument: a folder or a .json file (anything else is a model).
bool isTilesetArgument(const std::string& argument);

// Debug view names, in the order of DebugView.
const char* debugViewName(DebugView view);

} // namespace citylod::cli
