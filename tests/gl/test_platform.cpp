#include "GlTestContext.h"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cstdlib>

using namespace citylod;

TEST(EglHeadless, CreatesOpenGl45CoreWithoutADisplay) {
    // Tests run with DISPLAY unset in CI; this proves no X or Wayland is involved.
    CITYLOD_REQUIRE_GL();
    Platform& p = *test::glTestPlatform();
    EXPECT_TRUE(p.isHeadless());
    EXPECT_GE(p.glInfo().major * 10 + p.glInfo().minor, 45) << p.glInfo().version;
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
    EXPECT_EQ(p.framebufferSize().width, 64);
}

TEST(EglHeadless, FramebufferHasDepthAndStencil) {
    CITYLOD_REQUIRE_GL();
    Platform& p = *test::glTestPlatform();
    GLint depthBits = 0, stencilBits = 0;
    glGetNamedFramebufferAttachmentParameteriv(p.drawFramebuffer(), GL_DEPTH_STENCIL_ATTACHMENT,
                                               GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depthBits);
    glGetNamedFramebufferAttachmentParameteriv(p.drawFramebuffer(), GL_DEPTH_STENCIL_ATTACHMENT,
                                               GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE, &stencilBits);
    EXPECT_GE(depthBits, 24);
    EXPECT_GE(stencilBits, 8);
}

TEST(EglHeadless, ReadPixelsReturnsTheClearColourTopRowFirst) {
    CITYLOD_REQUIRE_GL();
    Platform& p = *test::glTestPlatform();
    glBindFramebuffer(GL_FRAMEBUFFER, p.drawFramebuffer());
    glViewport(0, 0, 64, 64);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    // Top half green: GL's y grows upwards, so rows 32..63 in GL are the image's first rows.
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 32, 64, 32);
    glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    auto img = p.readPixels();
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->at(10, 5)[1], 255);   // top: green
    EXPECT_EQ(img->at(10, 5)[0], 0);
    EXPECT_EQ(img->at(10, 60)[0], 255);  // bottom: red
}

TEST(GlfwWindow, WithoutADisplaySaysSoClearly) {
    // Runs in a child-free way: unset DISPLAY for this process only while creating the window.
    const char* saved = std::getenv("DISPLAY");
    const std::string keep = saved ? saved : "";
    unsetenv("DISPLAY");
    const char* savedWayland = std::getenv("WAYLAND_DISPLAY");
    const std::string keepWayland = savedWayland ? savedWayland : "";
    unsetenv("WAYLAND_DISPLAY");
    auto w = createGlfwWindowPlatform(PlatformOptions{});
    if (saved) setenv("DISPLAY", keep.c_str(), 1);
    if (savedWayland) setenv("WAYLAND_DISPLAY", keepWayland.c_str(), 1);
    ASSERT_FALSE(w.ok());
    EXPECT_EQ(w.error().code, ErrorCode::Platform);
    EXPECT_NE(w.error().message.find("no display"), std::string::npos) << w.error().message;
}
