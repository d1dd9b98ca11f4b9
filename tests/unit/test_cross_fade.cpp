// CrossFade (citylod/engine/CrossFade.h): which nodes fade in and out, and by how much, when the draw
// set switches. No GL. The hand-built tree is a root with two children, each with two leaves:
//
//          0
//       1     2
//      3 4   5 6
//
// A node fading in with coverage c keeps the Bayer thresholds b < c, one fading out with coverage c
// keeps b >= 1 - c; a piece of ground is fully drawn when its drawn node is opaque or some fading-out
// node over it has coverage >= 1 - (the drawn node's coverage).
#include "citylod/engine/CrossFade.h"
#include "test_lod_fakes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

using namespace citylod;

namespace {

LodTree smallTree() {
    LodTree t;
    t.nodes.resize(7);
    t.root = 0;
    t.children = {1, 2, 3, 4, 5, 6};
    t.nodes[0].firstChild = 0;
    t.nodes[0].childCount = 2;
    t.nodes[1].firstChild = 2;
    t.nodes[1].childCount = 2;
    t.nodes[2].firstChild = 4;
    t.nodes[2].childCount = 2;
    for (int n : {1, 2}) t.nodes[std::size_t(n)].parent = 0;
    for (int n : {3, 4}) t.nodes[std::size_t(n)].parent = 1;
    for (int n : {5, 6}) t.nodes[std::size_t(n)].parent = 2;
    return t;
}

const auto allResident = [](std::uint32_t) { return true; };

float fadingCoverage(const CrossFade& f, std::uint32_t node) {
    for (const FadingNode& n : f.fadingOut())
        if (n.node == node) return n.coverage;
    return 0.0f;
}

} // namespace

TEST(CrossFade, OffDrawsEverythingOpaqueAndFadesNothing) {
    const LodTree t = smallTree();
    CrossFade f;  // frames = 0
    f.update(t, std::vector<std::uint32_t>{0}, allResident);
    f.update(t, std::vector<std::uint32_t>{1, 2}, allResident);
    EXPECT_FLOAT_EQ(f.coverage(1), 1.0f);
    EXPECT_TRUE(f.fadingOut().empty());
    EXPECT_EQ(f.fadingIn(), 0u);
}

TEST(CrossFade, RefinementDissolvesTheParentIntoItsChildrenOverTheFrames) {
    const LodTree t = smallTree();
    CrossFade f(4);
    f.update(t, std::vector<std::uint32_t>{0}, allResident);
    EXPECT_FLOAT_EQ(f.coverage(0), 1.0f);  // the first frame has nothing to fade from
    EXPECT_TRUE(f.fadingOut().empty());
    const std::vector<std::uint32_t> children{1, 2};
    // Frames 1..3 of the switch: the children keep k/4 of the thresholds, the root the other (4-k)/4.
    for (int k = 1; k <= 3; ++k) {
        f.update(t, children, allResident);
        EXPECT_FLOAT_EQ(f.coverage(1), 0.25f * float(k)) << k;
        EXPECT_FLOAT_EQ(f.coverage(2), 0.25f * float(k)) << k;
        ASSERT_EQ(f.fadingOut().size(), 1u) << k;
        EXPECT_EQ(f.fadingOut()[0].node, 0u);
        EXPECT_FLOAT_EQ(f.fadingOut()[0].coverage, 1.0f - 0.25f * float(k)) << k;
        EXPECT_EQ(f.fadingIn(), 2u);
    }
    // Frame 4: done, the root is no longer drawn.
    f.update(t, children, allResident);
    EXPECT_FLOAT_EQ(f.coverage(1), 1.0f);
    EXPECT_TRUE(f.fadingOut().empty());
    EXPECT_EQ(f.fadingIn(), 0u);
}

TEST(CrossFade, CoarseningFadesTheChildrenOutUnderTheParent) {
    const LodTree t = smallTree();
    CrossFade f(2);
    f.update(t, std::vector<std::uint32_t>{3, 4, 2}, allResident);
    f.update(t, std::vector<std::uint32_t>{1, 2}, allResident);  // 3 and 4 coarsen into 1; 2 stays
    EXPECT_FLOAT_EQ(f.coverage(1), 0.5f);
    EXPECT_FLOAT_EQ(f.coverage(2), 1.0f);  // not part of the switch
    EXPECT_FLOAT_EQ(fadingCoverage(f, 3), 0.5f);
    EXPECT_FLOAT_EQ(fadingCoverage(f, 4), 0.5f);
    EXPECT_EQ(f.fadingOut().size(), 2u);
}

TEST(CrossFade, ASwitchReversedMidFadeCarriesOnFromWhereItWas) {
    const LodTree t = smallTree();
    CrossFade f(4);
    f.update(t, std::vector<std::uint32_t>{0}, allResident);
    f.update(t, std::vector<std::uint32_t>{1, 2}, allResident);  // children 0.25, root 0.75
    f.update(t, std::vector<std::uint32_t>{1, 2}, allResident);  // children 0.5, root 0.5
    // Back to the root: it starts from 1 - 0.5 and the children fade out from 0.5, so the sum stays 1
    // instead of the root jumping back to opaque.
    f.update(t, std::vector<std::uint32_t>{0}, allResident);
    EXPECT_FLOAT_EQ(f.coverage(0), 0.75f);
    EXPECT_FLOAT_EQ(fadingCoverage(f, 1), 0.25f);
    EXPECT_FLOAT_EQ(fadingCoverage(f, 2), 0.25f);
}

TEST(CrossFade, NodesComingIntoViewOrLeavingItDoNotFade) {
    const LodTree t = smallTree();
    CrossFade f(4);
    f.update(t, std::vector<std::uint32_t>{3}, allResident);
    // 5 appears (it came into view: no relative left) and 3 goes (it left the view: no relative came).
    f.update(t, std::vector<std::uint32_t>{5}, allResident);
    EXPECT_FLOAT_EQ(f.coverage(5), 1.0f);
    EXPECT_TRUE(f.fadingOut().empty());
}

TEST(CrossFade, ANodeNoLongerResidentStopsFadingOut) {
    const LodTree t = smallTree();
    CrossFade f(4);
    f.update(t, std::vector<std::uint32_t>{0}, allResident);
    f.update(t, std::vector<std::uint32_t>{1, 2}, allResident);
    ASSERT_EQ(f.fadingOut().size(), 1u);
    f.update(t, std::vector<std::uint32_t>{1, 2}, [](std::uint32_t n) { return n != 0; });
    EXPECT_TRUE(f.fadingOut().empty());
}

TEST(CrossFade, ChangingTheLengthEndsEveryFade) {
    const LodTree t = smallTree();
    CrossFade f(8);
    f.update(t, std::vector<std::uint32_t>{0}, allResident);
    f.update(t, std::vector<std::uint32_t>{1, 2}, allResident);
    f.setFrames(4);
    f.update(t, std::vector<std::uint32_t>{1, 2}, allResident);
    EXPECT_FLOAT_EQ(f.coverage(1), 1.0f);
    EXPECT_TRUE(f.fadingOut().empty());
}

// Random cuts of a fake city (each frame re-cuts a few random subtrees, as camera moves do): no piece
// of ground is ever left partly empty, and every fade ends within its frames once the cut holds still.
TEST(CrossFade, RandomSwitchesNeverLeaveGroundUncovered) {
    test::FakeCityOptions o;
    o.blocksPerSide = 2;
    o.quadDepth = 2;
    const LodTree t = test::makeFakeCity(o);
    std::vector<std::uint32_t> leaves;
    for (std::uint32_t n = 0; n < t.nodes.size(); ++n)
        if (t.nodes[n].childCount == 0) leaves.push_back(n);
    std::mt19937 rng(11);
    // cutDepth[n]: how far below n the cut goes (0: n itself is drawn); the draw set follows from it.
    std::vector<int> stopAt(t.nodes.size(), 0);
    const auto drawSet = [&] {
        std::vector<std::uint32_t> out, stack{t.root};
        while (!stack.empty()) {
            const std::uint32_t n = stack.back();
            stack.pop_back();
            const LodNode& node = t.nodes[n];
            if (node.childCount == 0 || stopAt[n]) {
                out.push_back(n);
                continue;
            }
            for (std::uint32_t c = 0; c < node.childCount; ++c) stack.push_back(t.children[node.firstChild + c]);
        }
        return out;
    };
    CrossFade f(5);
    std::uniform_int_distribution<std::size_t> pick(0, t.nodes.size() - 1);
    for (int frame = 0; frame < 3000; ++frame) {
        const bool still = frame % 200 >= 190;  // now and then the cut holds still for 10 frames
        if (!still)
            for (int k = 0; k < 2; ++k) stopAt[pick(rng)] ^= 1;
        const std::vector<std::uint32_t> drawn = drawSet();
        f.update(t, drawn, allResident);
        std::vector<float> fadeOver(t.nodes.size(), 0.0f);
        for (const FadingNode& fn : f.fadingOut()) fadeOver[fn.node] = fn.coverage;
        std::vector<std::uint8_t> isDrawn(t.nodes.size(), 0);
        for (std::uint32_t n : drawn) isDrawn[n] = 1;
        for (std::uint32_t leaf : leaves) {
            float drawnCoverage = -1.0f, bestFade = 0.0f;
            for (std::int32_t a = std::int32_t(leaf); a >= 0; a = t.nodes[std::size_t(a)].parent) {
                if (isDrawn[std::size_t(a)]) drawnCoverage = f.coverage(std::uint32_t(a));
                bestFade = std::max(bestFade, fadeOver[std::size_t(a)]);
            }
            ASSERT_GE(drawnCoverage, 0.0f) << "frame " << frame << ": leaf " << leaf << " has no drawn node";
            ASSERT_GE(drawnCoverage + bestFade, 1.0f - 1e-4f) << "frame " << frame << ": leaf " << leaf;
        }
        if (frame % 200 == 199) {  // after 10 still frames every 5-frame fade is over
            EXPECT_TRUE(f.fadingOut().empty()) << frame;
            EXPECT_EQ(f.fadingIn(), 0u) << frame;
        }
    }
}
