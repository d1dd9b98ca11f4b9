#pragma once
// Turns the model argument of render / view / inspect into a Scene: "builtin:boxes" or a glTF file.

#include "citylod/core/Result.h"
#include "citylod/core/Scene.h"

#include <string>

namespace citylod::cli {

constexpr const char* kModelArgumentHelp =
    "Model to draw: a glTF 2.0 file (.glb or .gltf) or builtin:boxes (coloured boxes on a textured ground)";

// Loads the scene and logs its warnings (missing textures, skipped primitives) once each.
Result<Scene> loadSceneArgument(const std::string& argument);

} // namespace citylod::cli
