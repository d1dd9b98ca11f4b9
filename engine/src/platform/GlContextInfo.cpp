#include "GlContextInfo.h"

#include "../gl/Debug.h"

#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

namespace citylod::platform {

Result<void> queryAndCheckGl(GlInfo& info, const char* platformName, bool debug) {
    auto str = [](GLenum e) {
        const auto* s = reinterpret_cast<const char*>(glGetString(e));
        return std::string(s ? s : "?");
    };
    info.vendor = str(GL_VENDOR);
    info.renderer = str(GL_RENDERER);
    info.version = str(GL_VERSION);
    glGetIntegerv(GL_MAJOR_VERSION, &info.major);
    glGetIntegerv(GL_MINOR_VERSION, &info.minor);
    if (info.major * 10 + info.minor < 45)
        return makeError(ErrorCode::Platform, std::string(platformName) + ": got OpenGL " + info.version + " on " +
                                                  info.renderer + ", citylod needs OpenGL 4.5 core (Mesa >= 20 with llvmpipe provides it)");
    if (debug) gl::installDebugOutput();
    spdlog::debug("{}: {} / {} / {}", platformName, info.vendor, info.renderer, info.version);
    return {};
}

} // namespace citylod::platform
