#include "citylod/engine/CameraPath.h"

#include <gtest/gtest.h>

using namespace citylod;

namespace {
CameraKeyframe key(double t, glm::dvec3 eye, glm::dvec3 target = {0, 0, 0}) { return {t, eye, target, 45.0}; }
} // namespace

TEST(CameraPath, PassesThroughEveryKeyframe) {
    // An interpolating spline: at each key time the camera is exactly at the keyframe.
    auto p = CameraPath::fromKeyframes({key(0, {0, -100, 50}), key(2, {100, 0, 60}), key(5, {0, 100, 40}),
                                        key(6, {-100, 0, 30})});
    ASSERT_TRUE(p.ok());
    for (const auto& k : p->keyframes()) {
        const Camera c = p->sample(k.time, Camera{});
        EXPECT_NEAR(glm::length(c.eye - k.eye), 0.0, 1e-9) << k.time;
    }
    EXPECT_DOUBLE_EQ(p->duration(), 6.0);
}

TEST(CameraPath, ClampsOutsideItsSpan) {
    auto p = CameraPath::fromKeyframes({key(1, {0, -10, 5}), key(3, {10, 0, 5})});
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(p->sample(-5, Camera{}).eye, glm::dvec3(0, -10, 5));
    EXPECT_EQ(p->sample(99, Camera{}).eye, glm::dvec3(10, 0, 5));
}

TEST(CameraPath, CentripetalDoesNotOvershootUnevenSpacing) {
    // Points on a line at x = 0, 1, 10, 11: between 1 and 10 the centripetal curve must stay on the
    // segment and move monotonically; a uniform Catmull-Rom would loop back near the short segments.
    const glm::dvec3 p0(0, 0, 0), p1(1, 0, 0), p2(10, 0, 0), p3(11, 0, 0);
    double last = 1.0;
    for (int i = 0; i <= 100; ++i) {
        const glm::dvec3 q = centripetalCatmullRom(p0, p1, p2, p3, i / 100.0);
        EXPECT_NEAR(q.y, 0.0, 1e-12);
        EXPECT_GE(q.x, last - 1e-12);
        EXPECT_LE(q.x, 10.0 + 1e-12);
        last = q.x;
    }
}

TEST(CameraPath, MotionIsContinuous) {
    // No jumps between neighbouring samples: the largest step over 1 ms stays small relative to speed.
    auto p = CameraPath::fromKeyframes({key(0, {0, 0, 10}, {0, 1, 10}), key(1, {10, 0, 10}, {10, 1, 10}),
                                        key(2, {10, 10, 10}, {11, 10, 10}), key(3, {0, 10, 20}, {0, 11, 20})});
    ASSERT_TRUE(p.ok());
    glm::dvec3 prev = p->sample(0, Camera{}).eye;
    for (int i = 1; i <= 3000; ++i) {
        const glm::dvec3 e = p->sample(i * 0.001, Camera{}).eye;
        EXPECT_LT(glm::length(e - prev), 0.1);
        prev = e;
    }
}

TEST(CameraPath, RejectsBadKeyframes) {
    EXPECT_FALSE(CameraPath::fromKeyframes({key(1, {0, 0, 1}), key(1, {1, 0, 1})}).ok());   // time not increasing
    EXPECT_FALSE(CameraPath::fromKeyframes({key(0, {0, 0, 0}, {0, 0, 0})}).ok());            // eye == target
}

TEST(CameraPath, JsonRoundTripAndErrors) {
    auto p = CameraPath::fromKeyframes({key(0, {1, 2, 3}, {4, 5, 6}), key(2.5, {7, 8, 9})});
    ASSERT_TRUE(p.ok());
    auto back = parseCameraPath(cameraPathToJson(*p), "path.json");
    ASSERT_TRUE(back.ok()) << back.error().message;
    ASSERT_EQ(back->keyframes().size(), 2u);
    EXPECT_EQ(back->keyframes()[1].eye, glm::dvec3(7, 8, 9));
    EXPECT_DOUBLE_EQ(back->keyframes()[1].time, 2.5);

    auto bad = parseCameraPath(R"({"keyframes": [{"t": 0, "eye": [1, 2], "target": [0, 0, 0]}]})", "p.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("p.json: /keyframes/0/eye"), std::string::npos) << bad.error().message;
    EXPECT_FALSE(parseCameraPath("{not json", "p.json").ok());
}
