#include "Debug.h"

#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

namespace citylod::gl {

namespace {
void GLAPIENTRY onDebugMessage(GLenum /*source*/, GLenum type, GLuint id, GLenum severity, GLsizei length,
                               const GLchar* message, const void* /*user*/) {
    const std::string_view text(message, length > 0 ? std::size_t(length) : std::strlen(message));
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) {
        spdlog::debug("GL [{}]: {}", id, text);
    } else if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH) {
        spdlog::error("GL error [{}]: {}", id, text);
    } else {
        spdlog::warn("GL [{}]: {}", id, text);
    }
}
} // namespace

void installDebugOutput() {
    if (!epoxy_has_gl_extension("GL_KHR_debug") && epoxy_gl_version() < 43) return;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(onDebugMessage, nullptr);
}

} // namespace citylod::gl
