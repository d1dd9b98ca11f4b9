// A GLFW 3.3 window with an OpenGL 4.5 core context. Input arrives as InputEvents through pollEvents().

#include "GlContextInfo.h"
#include "citylod/engine/Platform.h"

// epoxy must come before GLFW, which would otherwise pull in GL/gl.h.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>

namespace citylod {
namespace {

std::string g_lastGlfwError;

void onGlfwError(int code, const char* description) {
    g_lastGlfwError = std::string(description ? description : "") + " (GLFW error " + std::to_string(code) + ")";
}

class GlfwWindowPlatform final : public Platform {
public:
    ~GlfwWindowPlatform() override {
        if (window_) glfwDestroyWindow(window_);
        glfwTerminate();
    }

    static Result<std::unique_ptr<Platform>> create(const PlatformOptions& options) {
        glfwSetErrorCallback(onGlfwError);
        const char* display = std::getenv("DISPLAY");
        const char* wayland = std::getenv("WAYLAND_DISPLAY");
        if ((!display || !*display) && (!wayland || !*wayland))
            return makeError(ErrorCode::Platform,
                             "no display: DISPLAY and WAYLAND_DISPLAY are not set; use `citylod render` for "
                             "headless output, or run under a display server (e.g. xvfb-run)");
        if (!glfwInit())
            return makeError(ErrorCode::Platform, "cannot open the display for a window: " + g_lastGlfwError);
        std::unique_ptr<GlfwWindowPlatform> p(new GlfwWindowPlatform());
        auto r = p->init(options);
        if (!r) return r.error();
        return std::unique_ptr<Platform>(std::move(p));
    }

    Extent framebufferSize() const override {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window_, &w, &h);
        return {w, h};
    }
    unsigned drawFramebuffer() const override { return 0; }
    void present() override { glfwSwapBuffers(window_); }
    bool pollEvents() override {
        glfwPollEvents();
        return !glfwWindowShouldClose(window_);
    }
    void setEventHandler(std::function<void(const InputEvent&)> handler) override { handler_ = std::move(handler); }
    void setVsync(bool on) override { glfwSwapInterval(on ? 1 : 0); }
    bool isHeadless() const override { return false; }
    std::string name() const override { return "GLFW window"; }

    Result<Image> readPixels() const override {
        const Extent e = framebufferSize();
        if (e.width <= 0 || e.height <= 0) return makeError(ErrorCode::Platform, "window has no framebuffer (minimised?)");
        Image img = makeImage(e.width, e.height, 4);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        glReadBuffer(GL_BACK);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, e.width, e.height, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
        flipRows(img);
        return img;
    }

private:
    GlfwWindowPlatform() = default;

    void emit(const InputEvent& e) {
        if (handler_) handler_(e);
    }
    static GlfwWindowPlatform* self(GLFWwindow* w) { return static_cast<GlfwWindowPlatform*>(glfwGetWindowUserPointer(w)); }

    Result<void> init(const PlatformOptions& options) {
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        glfwWindowHint(GLFW_DEPTH_BITS, 24);
        glfwWindowHint(GLFW_STENCIL_BITS, 8);
        glfwWindowHint(GLFW_SAMPLES, options.samples);
        glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.debugContext ? GLFW_TRUE : GLFW_FALSE);
        window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
        if (!window_)
            return makeError(ErrorCode::Platform, "cannot create a window with an OpenGL 4.5 core context: " + g_lastGlfwError);
        glfwMakeContextCurrent(window_);
        glfwSetWindowUserPointer(window_, this);
        setVsync(options.vsync);
        glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
            self(w)->emit({InputEventType::Key, key, action, mods, 0, 0});
        });
        glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
            double x = 0, y = 0;
            glfwGetCursorPos(w, &x, &y);
            self(w)->emit({InputEventType::MouseButton, button, action, mods, x, y});
        });
        glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
            self(w)->emit({InputEventType::MouseMove, 0, 0, 0, x, y});
        });
        glfwSetScrollCallback(window_, [](GLFWwindow* w, double dx, double dy) {
            self(w)->emit({InputEventType::Scroll, 0, 0, 0, dx, dy});
        });
        glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int width, int height) {
            self(w)->emit({InputEventType::Resize, 0, 0, 0, double(width), double(height)});
        });
        glfwSetWindowCloseCallback(window_, [](GLFWwindow* w) { self(w)->emit({InputEventType::Close, 0, 0, 0, 0, 0}); });
        return platform::queryAndCheckGl(glInfo_, "GLFW window", options.debugContext);
    }

    GLFWwindow* window_ = nullptr;
    std::function<void(const InputEvent&)> handler_;
};

} // namespace

Result<std::unique_ptr<Platform>> createGlfwWindowPlatform(const PlatformOptions& options) {
    return GlfwWindowPlatform::create(options);
}

} // namespace citylod
