#pragma once
// Platform: owns the OpenGL 4.5 core context and the surface the renderer draws into. Two backends:
//  - EGL headless (EGL_MESA_platform_surfaceless, else the EGL device platform): an offscreen framebuffer
//    with colour + depth/stencil; needs no X or Wayland. Benchmarks, screenshots and tests use it.
//  - GLFW window: a real window with input events and switchable vsync.
// The renderer never knows which one it has: it binds drawFramebuffer() and draws at framebufferSize().
// All GL calls happen on the thread that created the platform.

#include "citylod/core/Image.h"
#include "citylod/core/Result.h"

#include <functional>
#include <memory>
#include <string>

namespace citylod {

struct Extent {
    int width = 0;
    int height = 0;
};

struct GlInfo {
    std::string vendor, renderer, version;
    int major = 0, minor = 0;
};

enum class InputEventType { Key, MouseButton, MouseMove, Scroll, Resize, Close };

struct InputEvent {
    InputEventType type = InputEventType::Key;
    int key = 0;       // GLFW key code or mouse button
    int action = 0;    // GLFW_PRESS / GLFW_RELEASE / GLFW_REPEAT
    int mods = 0;
    double x = 0, y = 0;  // cursor position, scroll offsets or new size
};

class Platform {
public:
    virtual ~Platform() = default;
    Platform(const Platform&) = delete;
    Platform& operator=(const Platform&) = delete;

    virtual Extent framebufferSize() const = 0;
    // The GL framebuffer object name to draw into (0 for a window's default framebuffer).
    virtual unsigned drawFramebuffer() const = 0;
    // Shows the frame (swap) or, headless, makes sure it is complete.
    virtual void present() = 0;
    // Delivers pending input to the handler; returns false once the user asked to close.
    virtual bool pollEvents() = 0;
    virtual void setEventHandler(std::function<void(const InputEvent&)> handler) = 0;
    virtual void setVsync(bool on) = 0;
    virtual bool isHeadless() const = 0;
    // Reads back the colour of the last drawn frame, top row first, RGBA8.
    virtual Result<Image> readPixels() const = 0;
    virtual std::string name() const = 0;

    const GlInfo& glInfo() const { return glInfo_; }

protected:
    Platform() = default;
    GlInfo glInfo_;
};

struct PlatformOptions {
    int width = 1280;
    int height = 720;
    std::string title = "citylod";
    bool vsync = true;
    int samples = 0;        // MSAA samples of the headless framebuffer (0: none)
    bool debugContext = false;  // KHR_debug messages to the log (on by default in debug builds)
};

Result<std::unique_ptr<Platform>> createEglHeadlessPlatform(const PlatformOptions& options);
Result<std::unique_ptr<Platform>> createGlfwWindowPlatform(const PlatformOptions& options);

} // namespace citylod
