#include "citylod/engine/Camera.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

using namespace citylod;

namespace {
glm::dvec3 toNdc(const Camera& c, double aspect, const glm::dvec3& p) {
    const glm::dvec4 clip = c.projection(aspect) * c.view() * glm::dvec4(p, 1.0);
    return glm::dvec3(clip) / clip.w;
}
} // namespace

TEST(Camera, FrameBoxKeepsEveryCornerInView) {
    // A flat, wide box (like a district) and a tall thin one (like a tower): both must fit on screen,
    // and the framing must be tight (some corner close to the edge), not just "inside".
    for (const Box3 box : {Box3{{-500, -200, 0}, {500, 200, 30}}, Box3{{-5, -5, 0}, {5, 5, 200}}}) {
        const double aspect = 16.0 / 9.0;
        const Camera c = frameBox(box, aspect);
        double maxExtent = 0.0;
        for (int i = 0; i < 8; ++i) {
            const glm::dvec3 p((i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y,
                               (i & 4) ? box.max.z : box.min.z);
            const glm::dvec3 ndc = toNdc(c, aspect, p);
            EXPECT_LE(std::abs(ndc.x), 1.0);
            EXPECT_LE(std::abs(ndc.y), 1.0);
            EXPECT_GT(ndc.z, -1.0);  // beyond the near plane
            EXPECT_LT(ndc.z, 1.0);   // before the far plane
            maxExtent = std::max({maxExtent, std::abs(ndc.x), std::abs(ndc.y)});
        }
        EXPECT_GT(maxExtent, 0.85) << "framing is too loose";
    }
}

TEST(Camera, RotationViewEqualsViewWithoutTranslation) {
    // Camera-relative rendering relies on view = rotationView * translate(-eye).
    Camera c;
    c.eye = {1000.0, -2000.0, 50.0};
    c.target = {1010.0, -1990.0, 40.0};
    const glm::dmat4 composed = glm::translate(c.rotationView(), -c.eye);
    const glm::dmat4 full = c.view();
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(composed[i][j], full[i][j], 1e-9);
}

TEST(Camera, ParseCameraAcceptsSixOrNineNumbers) {
    auto c = parseCamera("1,2,3,4,5,6", Camera{});
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->eye, glm::dvec3(1, 2, 3));
    EXPECT_EQ(c->target, glm::dvec3(4, 5, 6));
    auto d = parseCamera("0,0,10,0,0,0,0,1,0", Camera{});
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d->up, glm::dvec3(0, 1, 0));
}

TEST(Camera, ParseCameraRejectsBadText) {
    EXPECT_FALSE(parseCamera("1,2,3", Camera{}).ok());
    EXPECT_FALSE(parseCamera("1,2,x,4,5,6", Camera{}).ok());
    EXPECT_FALSE(parseCamera("1,1,1,1,1,1", Camera{}).ok());            // eye == target
    EXPECT_FALSE(parseCamera("0,0,10,0,0,0", Camera{}).ok());           // looking straight down z with up z
    EXPECT_FALSE(parseCamera("1,2,3,4,5,nan", Camera{}).ok());
}
