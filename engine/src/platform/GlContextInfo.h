#pragma once
// Shared by both platforms: reads GL_VERSION etc. and checks for 4.5 after a context became current.

#include "citylod/core/Result.h"
#include "citylod/engine/Platform.h"

namespace citylod::platform {

// Fills info from the current context; fails with a message naming what was found when below GL 4.5.
Result<void> queryAndCheckGl(GlInfo& info, const char* platformName, bool debug);

} // namespace citylod::platform
