// Headless OpenGL 4.5 core through EGL: EGL_MESA_platform_surfaceless first (no display server, no device
// node needed; Mesa llvmpipe here), then EGL_EXT_platform_device. Draws into an offscreen framebuffer.

#include "../gl/Framebuffer.h"
#include "GlContextInfo.h"
#include "citylod/engine/Platform.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

#include <optional>
#include <vector>

namespace citylod {
namespace {

std::string eglErrorName(EGLint e) {
    switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(e);
    }
}

class EglHeadlessPlatform final : public Platform {
public:
    ~EglHeadlessPlatform() override {
        framebuffer_.reset();  // GL objects go while the context is still current
        if (display_ != EGL_NO_DISPLAY) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
            eglTerminate(display_);
        }
    }

    static Result<std::unique_ptr<Platform>> create(const PlatformOptions& options) {
        std::unique_ptr<EglHeadlessPlatform> p(new EglHeadlessPlatform());
        auto r = p->init(options);
        if (!r) return r.error();
        return std::unique_ptr<Platform>(std::move(p));
    }

    Extent framebufferSize() const override { return {framebuffer_->width(), framebuffer_->height()}; }
    unsigned drawFramebuffer() const override { return framebuffer_->id(); }
    void present() override { glFlush(); }
    bool pollEvents() override { return true; }
    void setEventHandler(std::function<void(const InputEvent&)>) override {}
    void setVsync(bool) override {}
    bool isHeadless() const override { return true; }
    Result<Image> readPixels() const override { return framebuffer_->readPixels(); }
    std::string name() const override { return "EGL headless (" + displayKind_ + ")"; }

private:
    EglHeadlessPlatform() = default;

    Result<void> openDisplay() {
        // Client extensions are queried on EGL_NO_DISPLAY.
        const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        const std::string ext = clientExt ? clientExt : "";
        auto has = [&](const char* e) { return ext.find(e) != std::string::npos; };
        if (!has("EGL_EXT_platform_base"))
            return makeError(ErrorCode::Platform, "EGL has no EGL_EXT_platform_base: install libegl1 and libegl-mesa0");
        if (has("EGL_MESA_platform_surfaceless")) {
            display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            if (display_ != EGL_NO_DISPLAY && eglInitialize(display_, nullptr, nullptr)) {
                displayKind_ = "surfaceless";
                return {};
            }
            display_ = EGL_NO_DISPLAY;
        }
        if (has("EGL_EXT_platform_device") && has("EGL_EXT_device_enumeration")) {
            EGLDeviceEXT devices[8];
            EGLint count = 0;
            if (eglQueryDevicesEXT(8, devices, &count)) {
                for (EGLint i = 0; i < count; ++i) {
                    display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                    if (display_ != EGL_NO_DISPLAY && eglInitialize(display_, nullptr, nullptr)) {
                        displayKind_ = "device " + std::to_string(i);
                        return {};
                    }
                }
            }
            display_ = EGL_NO_DISPLAY;
        }
        return makeError(ErrorCode::Platform,
                         "EGL surfaceless platform not available (client extensions: " + ext +
                             "): install libegl-mesa0 and libgl1-mesa-dri");
    }

    Result<void> init(const PlatformOptions& options) {
        if (auto r = openDisplay(); !r) return r;
        if (!eglBindAPI(EGL_OPENGL_API))
            return makeError(ErrorCode::Platform, "EGL: desktop OpenGL API not available: " + eglErrorName(eglGetError()));
        const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                        EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint numConfigs = 0;
        // Surfaceless contexts need no surface type; retry without it for drivers that expose none.
        if (!eglChooseConfig(display_, configAttribs, &config, 1, &numConfigs) || numConfigs == 0) {
            const EGLint relaxed[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            if (!eglChooseConfig(display_, relaxed, &config, 1, &numConfigs) || numConfigs == 0)
                return makeError(ErrorCode::Platform, "EGL: no config supports desktop OpenGL");
        }
        std::vector<EGLint> ctxAttribs = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                          EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT};
        if (options.debugContext) ctxAttribs.insert(ctxAttribs.end(), {EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE});
        ctxAttribs.push_back(EGL_NONE);
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctxAttribs.data());
        if (context_ == EGL_NO_CONTEXT)
            return makeError(ErrorCode::Platform, "EGL: cannot create an OpenGL 4.5 core context (" +
                                                      eglErrorName(eglGetError()) + "); Mesa >= 20 (llvmpipe) provides one");
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            return makeError(ErrorCode::Platform,
                             "EGL: cannot make the context current without a surface (EGL_KHR_surfaceless_context): " +
                                 eglErrorName(eglGetError()));
        if (auto r = platform::queryAndCheckGl(glInfo_, "EGL headless", options.debugContext); !r) return r;
        auto fb = gl::Framebuffer::create(options.width, options.height, options.samples);
        if (!fb) return fb.error();
        framebuffer_.emplace(std::move(*fb));
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_->id());
        glViewport(0, 0, options.width, options.height);
        return {};
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string displayKind_;
    std::optional<gl::Framebuffer> framebuffer_;
};

} // namespace

Result<std::unique_ptr<Platform>> createEglHeadlessPlatform(const PlatformOptions& options) {
    return EglHeadlessPlatform::create(options);
}

} // namespace citylod
