#pragma once
// The two ways a command opens GL: headless (render, bench) or a window (view). Both log which driver
// they got, and ask for a debug context (KHR_debug to the log) when --verbose is on.

#include "citylod/engine/Platform.h"

#include <memory>
#include <string>

namespace citylod::cli {

Result<std::unique_ptr<Platform>> openHeadless(int width, int height, int msaaSamples);
Result<std::unique_ptr<Platform>> openWindow(int width, int height, bool vsync, const std::string& title);

} // namespace citylod::cli
