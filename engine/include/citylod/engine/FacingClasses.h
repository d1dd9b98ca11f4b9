#pragma once
// Facing classes: a tile's triangles grouped by the way they face, so the groups that face away from the
// eye can be left out of a draw before the GPU sees them.
//
// Why: back-face culling happens after vertex shading and clipping, and on a software rasterizer that
// work is most of what a culled triangle costs. From the bird's-eye end of the default path about half of
// the 570 k triangles drawn face away (box walls on the far side, every building's floor), and leaving
// them out per triangle made the frame 12 % faster (docs/benchmarks.md, session 8). A class is a normal
// cone plus the box of its triangles: the test below proves, for every point of the box and every normal
// of the cone, that the eye lies behind the triangle's plane, so what it leaves out GL would have culled
// (the image is unchanged) - the cone test of meshoptimizer's meshopt_computeClusterBounds, with a box
// instead of an apex.
//
// Classes, by the face normal n: 0 up (n.z >= 0.98 |n|, within 11.5 degrees of vertical), 1 .. 8 sloping
// up (0.2 |n| < n.z < 0.98 |n|) in eight 45-degree sectors of azimuth, 9 .. 24 upright (|n.z| <= 0.2 |n|:
// walls) in sixteen 22.5-degree sectors, 25 .. 32 sloping down in eight sectors, 33 down. Sector k of m is
// centred on k · 360/m degrees from +x, counter-clockwise. Bands and sectors are narrow where a city's
// faces gather (flat roofs and floors, upright walls) so their cones stay tight: with 8 upright sectors
// the bird's-eye camera left out 162 k of its 293 k back faces, with 16 it leaves out 200 k. A sorted
// index buffer keeps this order, so the classes one eye sees tend to be neighbours (few runs).
// Nothing here touches GL; tests use hand-made triangles.

#include "citylod/core/Bounds.h"

#include <glm/glm.hpp>

#include <cstdint>

namespace citylod {

inline constexpr std::uint32_t kFacingClasses = 34;

// The class of a face normal (any length: the cross product of two edges). A zero normal (a degenerate
// triangle, which draws nothing) gets class 0.
std::uint32_t facingClassOf(const glm::dvec3& faceNormal);

// What a class of one primitive holds: the box of its triangles (world metres) and a cone containing
// every member's unit normal (axis: unit; sinSpread: sine of the cone's half angle, 2 when that angle is
// 90 degrees or more, i.e. nothing can be proven). Empty box: no triangles.
struct FacingBounds {
    Box3 box;
    glm::dvec3 axis{0.0, 0.0, 1.0};
    double sinSpread = 2.0;
};

// Accumulates one class's triangles, then gives its bounds. Two passes over the members: the axis is the
// normalised sum of their unit normals, the spread the largest angle from it.
class FacingBoundsBuilder {
public:
    // First pass: a triangle's corners (world metres).
    void addAxis(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
    // Second pass, after the first is complete: the same triangles again.
    void addSpread(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
    FacingBounds bounds() const;

private:
    Box3 box_;
    glm::dvec3 normalSum_{0.0};
    double minCos_ = 1.0;
    bool any_ = false;
};

// True when every triangle the bounds can hold faces away from `eye` (the eye is strictly behind its
// plane), so back-face culling would discard all of them. Conservative: false when in doubt (an empty box,
// a wide cone, the eye inside or close to the box). The box is padded by a centimetre, the float rounding
// of vertices relative to a double origin. For a perspective view from `eye` (Camera's only projection):
// an orthographic view culls by its direction, not a position, and would need its own test.
bool facesAwayFrom(const FacingBounds& bounds, const glm::dvec3& eye);

} // namespace citylod
