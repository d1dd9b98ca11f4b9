#include "gl/Program.h"

#include <gtest/gtest.h>

using citylod::gl::annotateShaderLog;

// A shader compile error must point at the file in shaders/ and the line, whatever the driver's style.
TEST(ShaderLog, MesaStyleBecomesPathAndLine) {
    const std::string s = annotateShaderLog("0:12(5): error: `foo' undeclared\n", "shaders/mesh.frag");
    EXPECT_EQ(s, "shaders/mesh.frag:12: error: `foo' undeclared");
}

TEST(ShaderLog, NvidiaStyleBecomesPathAndLine) {
    const std::string s = annotateShaderLog("0(7) : error C1008: undefined variable \"x\"", "a.vert");
    EXPECT_EQ(s, "a.vert:7: error C1008: undefined variable \"x\"");
}

TEST(ShaderLog, UnknownLinesKeepTheirTextAndGetThePath) {
    EXPECT_EQ(annotateShaderLog("something odd", "b.frag"), "b.frag: something odd");
}
