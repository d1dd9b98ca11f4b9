// citylod path: write the default fly-through of a tileset as a camera path JSON (a street-level pass
// just above the roofs, then a bird's-eye orbit), for `citylod render --path` and the viewer.

#include "Commands.h"

#include "citylod/engine/CameraPath.h"
#include "citylod/engine/TilesetView.h"

#include <cstdio>
#include <memory>

namespace citylod::cli {

namespace {
struct PathOptions {
    std::string tileset;
    std::string out = "out/path.json";
    FlyThroughOptions fly;
};

Result<void> run(const PathOptions& o) {
    auto tree = readTilesetArgument(o.tileset);
    if (!tree) return tree.error();
    LodTree lod = makeLodTree(*tree);
    if (auto ok = validateLodTree(lod); !ok) return makeError(ok.error().code, o.tileset + ": " + ok.error().message);
    auto path = makeDefaultFlyThrough(lod, o.fly);
    if (!path) return makeError(path.error().code, o.tileset + ": " + path.error().message);
    if (auto w = writeCameraPath(o.out, *path); !w) return w;
    std::printf("%s: %zu keyframes over %.1f s\nwrote %s\n", o.tileset.c_str(), path->keyframes().size(),
                path->duration(), o.out.c_str());
    return {};
}
} // namespace

Command registerPath(CLI::App& app) {
    auto o = std::make_shared<PathOptions>();
    CLI::App* sub = app.add_subcommand(
        "path", "Write a default fly-through camera path over a tileset (street-level pass, then bird's-eye orbit)");
    sub->add_option("tileset", o->tileset, "3D Tiles tileset: tileset.json or its folder")->required();
    sub->add_option("-o,--out", o->out, "Camera path JSON to write")->capture_default_str();
    sub->add_option("--speed", o->fly.streetSpeed, "Street-level speed in m/s")->check(kPositive)->capture_default_str();
    sub->add_option("--clearance", o->fly.clearance, "Metres above the highest nearby building box")
        ->check(kNonNegative)->capture_default_str();
    sub->add_option("--orbit-seconds", o->fly.orbitSeconds, "Duration of the bird's-eye orbit")
        ->check(kPositive)->capture_default_str();
    sub->add_option("--fov", o->fly.fovyDegrees, "Vertical field of view in degrees")->check(CLI::Range(5.0, 150.0))->capture_default_str();
    return [o] { return run(*o); };
}

} // namespace citylod::cli
