#pragma once
// One headless EGL context per GL test binary, created on first use. GL tests always run here (Mesa
// llvmpipe); if no context can be created the test fails with the platform's message, it does not skip.

#include "citylod/engine/Platform.h"

#include <gtest/gtest.h>

#include <memory>

namespace citylod::test {

inline Platform* glTestPlatform(std::string* error = nullptr) {
    static std::unique_ptr<Platform> platform;
    static std::string failure;
    if (!platform && failure.empty()) {
        PlatformOptions o;
        o.width = 64;
        o.height = 64;
        o.debugContext = true;
        auto p = createEglHeadlessPlatform(o);
        if (p) platform = std::move(*p);
        else failure = p.error().message;
    }
    if (error) *error = failure;
    return platform.get();
}

} // namespace citylod::test

#define CITYLOD_REQUIRE_GL()                                                   \
    do {                                                                        \
        std::string glError_;                                                   \
        ASSERT_NE(::citylod::test::glTestPlatform(&glError_), nullptr) << glError_; \
    } while (0)
