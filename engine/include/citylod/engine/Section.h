#pragma once
// Live cross-sections (seed 004 §3.4 done on the GPU): up to six section planes of any orientation, or a
// section box (six planes facing inward). GL-free: parsing, box planes, culling tests and the cap class
// rule live here so they are unit-tested without a context; the GPU passes are in Renderer/SectionCaps.
//
// Convention: a section plane is a citylod::Plane n·x + d = 0 (world frame, metres, |n| = 1). What lies on
// the side n·x + d >= 0 is KEPT; the other side is cut away (clipped by gl_ClipDistance in every geometry
// shader, and nodes entirely there are culled by the LodSelector). So `--section plane:1,0,0,-5` keeps
// x >= 5 and cuts away x < 5. A section box keeps what is inside the box.

#include "citylod/core/Bounds.h"
#include "citylod/core/Result.h"
#include "citylod/core/Semantics.h"
#include "citylod/core/Tileset.h"
#include "citylod/engine/ViewState.h"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace citylod {

constexpr int kMaxSectionPlanes = 6;  // gl_MaxClipDistances is at least 8; six is what a box needs

struct SectionState {
    std::vector<Plane> planes;  // at most kMaxSectionPlanes, unit normals
    bool caps = true;           // stencil caps on every plane
    bool hatching = true;       // hatch pattern on the caps, in plane space
    float hatchSpacing = 0.5f;  // metres between hatch lines (plane space, so they do not swim)
    // Drawn handles (SectionGizmo.h: plane outlines and normal arrows, or the box's edges and face marks).
    bool handles = false;
    std::optional<Box3> box;    // set when `planes` are sectionBoxPlanes(*box): handles draw the box
    int activeHandle = -1;      // highlighted plane index, or box face (sectionBoxPlanes order); -1: none

    bool active() const { return !planes.empty(); }
};

// "nx,ny,nz,d" with an optional "plane:" prefix. The normal is normalised (d scaled with it); errors name
// the text and the reason (not four numbers, zero or non-finite normal).
Result<Plane> parseSectionPlane(std::string_view text);
// "minx,miny,minz,maxx,maxy,maxz" (optional "box:" prefix), world metres, min < max on every axis.
Result<Box3> parseSectionBox(std::string_view text);
// The six inward-facing planes that keep the inside of `box`: +x face first, then -x, +y, -y, +z, -z.
std::vector<Plane> sectionBoxPlanes(const Box3& box);
// Adds a plane; an error when six are already there.
Result<void> addSectionPlane(SectionState& state, const Plane& plane);

// Planes and boxes may be given relative to an origin instead of the world origin (citylod render
// --section-origin), because a tileset's world origin is wherever its builder put it (citylod's builds:
// the model's lowest south-west corner; foreign tilesets: anywhere). The text is
//   "world"   (0, 0, 0): planes as given, in world metres;
//   "center"  x and y of the centre of `bounds`, z of their bottom (the ground), so plane:0,0,-1,4
//             keeps everything below 4 m above the model's base and plane:1,0,0,0 cuts through the middle;
//   "x,y,z"   a point in world metres.
// Errors: anything else (InvalidInput, naming the text); "center" with empty bounds.
Result<glm::dvec3> parseSectionOrigin(std::string_view text, const Box3& bounds);
// The plane n·(x - origin) + d = 0, written in world terms: n·x + (d - n·origin) = 0.
Plane planeFromOrigin(const Plane& relative, const glm::dvec3& origin);

// Where a bounding volume lies relative to one section plane.
enum class PlaneSide : std::uint8_t { Kept, Cut, Crossing };
PlaneSide classify(const Plane& plane, const Sphere& sphere);
PlaneSide classify(const Plane& plane, const OrientedBox& box);
PlaneSide classify(const Plane& plane, const Box3& box);
// True when the volume is entirely on the cut side of at least one plane (nothing of it is drawn).
bool entirelyCut(const std::vector<Plane>& planes, const Sphere& sphere);
bool entirelyCut(const std::vector<Plane>& planes, const OrientedBox& box);

// An orthonormal basis (u, v) of the plane, fixed by the normal alone (not by the camera), so a hatch
// pattern in (u, v) stays put on the plane while the camera moves. u is horizontal when the plane is not.
void planeBasis(const Plane& plane, glm::dvec3& u, glm::dvec3& v);

// The class a cap gets at a point P of the plane, from the nearest surface seen from P into the kept side
// (the "back-face id" rule, see docs/architecture.md "Cross-sections"). Meshes carry the class of each
// surface (SemanticClass per vertex). Volumes nest (furniture in rooms, rooms in the building body), so:
//   the nearest surface is a BACK face  -> P is inside the volume that surface bounds: room surfaces
//                                          (interior wall, floor, ceiling, door) give Room, furniture gives
//                                          Installation, the outer shell (wall, roof, ground, closure,
//                                          window, ...) gives Wall (the building body);
//   the nearest surface is a FRONT face -> P is outside that surface's volume, in the one enclosing it:
//                                          Room around furniture, the building body (Wall) otherwise.
SemanticClass capClass(SemanticClass surface, bool backFace);
// Linear RGB of a cap class (a fixed, saturated palette so classes are told apart under hatching).
glm::vec3 capColor(SemanticClass capClass);

struct Scene;

// Stencil caps are only right for closed meshes. Per feature (the _FEATURE_ID_0 of the vertices; without
// feature ids each primitive is one feature), the triangles' edges are welded by position (0.1 mm grid, across
// primitives) and a feature with any edge used an odd number of times is open. A closed feature whose
// signed volume (divergence theorem) is negative faces inward (CityGML rooms often do: their surfaces
// face into the room); the caps then swap its faces. Returns, per primitive and vertex, kCapOpen (such
// vertices take part in no stencil or id pass: the cut shows without a wrong cap), kCapOutward or
// kCapInward, and counts the kinds of features.
constexpr std::uint8_t kCapOpen = 0, kCapOutward = 1, kCapInward = 2;
struct CapabilityReport {
    std::vector<std::vector<std::uint8_t>> capable;  // [primitive][vertex]
    std::size_t closedFeatures = 0, openFeatures = 0, inwardFeatures = 0;  // inward ones are also closed
};
CapabilityReport closedFeatureVertices(const Scene& scene);

} // namespace citylod
