#pragma once
// Exact cross-section profiles on the CPU (seed 004 §3.4-3.5): the polygons (with holes) where a plane
// cuts each volumetric feature, with the feature's class, id and area; open chains reported.
//
// Plane convention (as the runtime's section planes): n·x + d = 0 with |n| = 1, world/local metres; the
// side n·x + d >= 0 is the kept one. Profiles are exact up to the welding grid and floating point:
//   1. Vertices of a solid are welded on a grid (`weldGrid`, default 1 µm) so faces that meet at the same
//      point share it (robust snapping), and signed distances below `planeEpsilon` are snapped to 0.
//   2. A vertex on the plane counts as lying on the kept side (symbolic perturbation): every edge is
//      either crossed once or not at all, so a closed solid always gives closed loops, even when the
//      plane runs through vertices, edges or faces (a face lying in the plane gives no segment; its
//      neighbours give its outline).
//   3. The crossing point of an edge is computed once per welded edge, so the segments of the two faces
//      sharing it meet bit-exactly and stitch by edge identity, never by coordinate tolerance.
//   4. Segments are oriented by their face's winding and traced into loops; a walk that ends before it
//      closes is an open chain (the solid is open where it is cut) and is reported, not filled.
//   5. Loop roles come from nesting (a loop inside an even number of the solid's loops is an outer ring,
//      odd: a hole), so inconsistent winding does not turn holes into islands; the area is the sum of
//      outer ring areas minus hole areas (shoelace in the plane's (u, v) basis).

#include "citylod/core/Result.h"
#include "citylod/core/Scene.h"
#include "citylod/core/Semantics.h"
#include "citylod/preprocess/CityModel.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace citylod {

struct ProfilePlane {
    glm::dvec3 normal{0.0, 0.0, 1.0};  // unit
    double d = 0.0;
    double signedDistance(const glm::dvec3& p) const { return glm::dot(normal, p) + d; }
};

// The same (u, v) basis as the runtime's planeBasis (Section.h): u = z × n (horizontal), else from y.
void profilePlaneBasis(const ProfilePlane& plane, glm::dvec3& u, glm::dvec3& v);

// A volumetric feature as a triangle soup (seed 004's analytic unit): closed when complete.
struct SectionSolid {
    std::string id;        // volume id (room, wall element) or building id for the building body
    std::string building;  // id of the building it belongs to
    SemanticClass cls = SemanticClass::Wall;  // Room, Installation, or Wall (building structure)
    int depth = 0;         // nesting depth (building body 0, room 1, furniture 2): paint order
    std::vector<glm::dvec3> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
};

struct ProfilePolygon {
    std::size_t solid = 0;  // index into the solids given
    std::string id, building;
    SemanticClass cls = SemanticClass::Wall;
    int depth = 0;
    std::vector<glm::dvec3> outer;               // world points on the plane, counter-clockwise in (u, v)
    std::vector<std::vector<glm::dvec3>> holes;  // clockwise in (u, v)
    double area = 0.0;                           // square metres, holes subtracted
};

struct OpenChain {
    std::size_t solid = 0;
    std::string id;
    std::vector<glm::dvec3> points;  // the chain's points in walk order (at least 2)
};

struct SectionProfile {
    ProfilePlane plane;
    std::vector<ProfilePolygon> polygons;
    std::vector<OpenChain> openChains;
    std::size_t solidsCut = 0;   // solids the plane crosses
    std::size_t openSolids = 0;  // of them, with at least one open chain (not capped correctly)
};

struct ProfileOptions {
    double weldGrid = 1e-6;      // metres
    double planeEpsilon = 1e-9;  // metres: |signed distance| below this is on the plane
};

// Cuts every solid with the plane. Never fails on bad geometry: open cuts become open chains.
SectionProfile sectionProfile(const std::vector<SectionSolid>& solids, const ProfilePlane& plane,
                              const ProfileOptions& options = {});

// Volumetric features of a city model (surfaces must be triangulated, as readCityModel leaves them):
// per building, the body (surfaces of no volume or of building parts; class Wall), then each volume with
// surfaces: rooms (Room), installations and furniture (Installation), constructive elements such as slabs
// and interior walls (Wall: building structure). Depth: body 0, room / element 1, furniture 2.
std::vector<SectionSolid> sectionSolids(const CityModel& model);
// The feature a surface of `b` belongs to in that grouping: -1 for the body, else its volume index.
int sectionFeatureOf(const Building& b, const Surface& s);
// Volumetric features of a triangle scene (e.g. a tileset's leaf tiles): per feature id (or primitive
// without ids), each connected component (vertices welded on `weldGrid`) is a solid; its class is the
// one most of its surfaces give as back faces (capClass rule: room surfaces -> Room, the rest -> Wall).
// Depth: components enclosed by another component's box get one more.
std::vector<SectionSolid> sectionSolids(const Scene& scene, double weldGrid = 1e-6);

// SVG (plane (u, v) coordinates, metres, y flipped so v points up; one path per polygon, evenodd fill,
// coloured by class, open chains as red polylines) and GeoJSON (a FeatureCollection of Polygons in
// world x, y, z with properties class, id, building, area; open chains as LineStrings with open: true).
std::string profileToSvg(const SectionProfile& profile);
std::string profileToGeoJson(const SectionProfile& profile);

} // namespace citylod
