#pragma once
// The tileset branch of `citylod view` (ViewTileset.cpp): window, ImGui panel, orbit and fly cameras.
#include "TilesetOptions.h"

#include <string>

namespace citylod::cli {

struct TilesetViewArgs {
    std::string tileset;
    int width = 1280, height = 720;
    bool noVsync = false;
    std::string screenshot;
    int frames = 0;
    std::string record;  // camera path JSON written at exit
    TilesetCliOptions tiles;
};

Result<void> viewTileset(const TilesetViewArgs& args);

} // namespace citylod::cli
