#include "SceneSource.h"

#include "citylod/core/GltfSceneReader.h"
#include "citylod/core/TestScenes.h"

#include <spdlog/spdlog.h>

namespace citylod::cli {

Result<Scene> loadSceneArgument(const std::string& argument) {
    if (argument.rfind("builtin:", 0) == 0) {
        if (argument == "builtin:boxes") return makeBoxesScene();
        return makeError(ErrorCode::InvalidInput, argument + ": unknown built-in scene (available: builtin:boxes)");
    }
    auto scene = readGltfScene(argument);
    if (!scene) return scene;
    for (const std::string& w : scene->warnings) spdlog::warn("{}: {}", argument, w);
    return scene;
}

} // namespace citylod::cli
