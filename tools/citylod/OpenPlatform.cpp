#include "OpenPlatform.h"

#include <spdlog/spdlog.h>

namespace citylod::cli {

namespace {
Result<std::unique_ptr<Platform>> logged(Result<std::unique_ptr<Platform>> platform) {
    if (platform) {
        const Platform& p = **platform;
        spdlog::info("{}: {} ({})", p.name(), p.glInfo().renderer, p.glInfo().version);
    }
    return platform;
}
} // namespace

Result<std::unique_ptr<Platform>> openHeadless(int width, int height, int msaaSamples) {
    PlatformOptions po;
    po.width = width;
    po.height = height;
    po.samples = msaaSamples;
    po.debugContext = spdlog::get_level() <= spdlog::level::debug;
    return logged(createEglHeadlessPlatform(po));
}

Result<std::unique_ptr<Platform>> openWindow(int width, int height, bool vsync, const std::string& title) {
    PlatformOptions po;
    po.width = width;
    po.height = height;
    po.vsync = vsync;
    po.title = title;
    po.debugContext = spdlog::get_level() <= spdlog::level::debug;
    return logged(createGlfwWindowPlatform(po));
}

} // namespace citylod::cli
