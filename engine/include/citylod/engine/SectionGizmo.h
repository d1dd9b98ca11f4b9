#pragma once
// Drawn section handles, GL-free so the geometry is unit-tested without a context: what the viewer (and
// `citylod render --section-handles`) draws so users see what they drag (SectionPick.h grabs the same
// things). The Renderer draws the returned segments with drawLines(..., overlay = true).
//
//   planes: each plane's outline = the plane ∩ the model's bounds, clipped by the other planes (the part
//           of the plane where its cap can show and where pickSectionPlane grabs it), and a normal arrow at
//           the outline's centre pointing into the kept side;
//   box:    the box's 12 edges and a handle mark (a small square in the face and a short outward tick) at
//           each face centre.
// The active handle (the hovered or dragged plane or box face, else the selected plane) is drawn in the
// highlight colour, after the others, so it stays on top where lines overlap.
//
// Frames: world metres, as Section.h. Planes are citylod::Plane (n·x + d = 0, kept side >= 0, |n| = 1).

#include "citylod/core/Bounds.h"
#include "citylod/engine/Section.h"

#include <vector>

namespace citylod {

// The polygon where the plane cuts the box, its corners ordered counter-clockwise seen from the kept side
// (right-handed about the normal), no corner repeated. Empty when the plane misses the box or only touches
// it in a corner or along an edge (fewer than three distinct corners) and when the box is empty. A plane
// lying on a face gives that face. Corners closer than 1e-9 of the box size are merged.
std::vector<glm::dvec3> planeBoxPolygon(const Plane& plane, const Box3& box);

// The part of a convex polygon (ordered, as planeBoxPolygon returns) on the kept side of `plane`
// (Sutherland–Hodgman against one plane); empty when nothing of it is kept. Order is preserved.
std::vector<glm::dvec3> clipPolygon(const std::vector<glm::dvec3>& polygon, const Plane& plane);

// Handle colours (linear RGB): cyan for handles, amber for the active one.
constexpr glm::vec3 kHandleColor{0.02f, 0.55f, 1.0f};
constexpr glm::vec3 kActiveHandleColor{1.0f, 0.6f, 0.0f};

// One drawLines call: segment end points in pairs, one colour.
struct HandleLines {
    std::vector<glm::dvec3> segments;
    glm::vec3 color{0.0f};
};

// The handle lines of `state` over a model with these bounds: state.box set -> box mode (the planes are
// ignored), else one outline and arrow per plane. state.activeHandle picks the highlighted plane (index
// into state.planes) or box face (sectionBoxPlanes order: +x, -x, +y, -y, +z, -z); out of range: none.
// Returns the normal batch first and the highlight batch last; batches without segments are left out, so
// nothing (no planes, or planes missing the bounds) gives an empty vector. Sizes of arrows and marks scale
// with the bounds (or the box).
std::vector<HandleLines> sectionHandleLines(const SectionState& state, const Box3& bounds);

} // namespace citylod
