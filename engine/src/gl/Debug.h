#pragma once
// KHR_debug: routes driver messages to the log (spdlog) so GL errors show up where the code runs.

namespace citylod::gl {

// Needs a current context; synchronous output so a message's stack is the offending call's.
void installDebugOutput();

} // namespace citylod::gl
