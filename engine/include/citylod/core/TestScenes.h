#pragma once
// Built-in scenes that need no input files: used by `citylod render builtin:boxes`, the demo and the
// golden-image tests.

#include "citylod/core/Scene.h"

namespace citylod {

// A 40 m x 40 m ground plane with a procedural checker texture and five coloured boxes of different
// heights (one of them textured with a brick-like pattern), all in the z-up world frame around the origin.
Scene makeBoxesScene();

} // namespace citylod
