#pragma once
// Closing open volumetric features before profiling and capping (seed 004 §2.1.2-2.1.3, §3.3): stencil
// caps and exact profiles need closed solids, but rooms come with door and window openings and walls as
// separate surfaces. Per volumetric feature (the grouping of sectionSolids: the building body, then each
// room, wall element, installation):
//   1. virtual edges (§3.3.1): a boundary edge that runs along another boundary edge of the same feature
//      with vertices of that edge strictly inside it (a T-junction where two surfaces meet without sharing
//      vertices) is split at those vertices, so the pieces glue to their twins;
//   2. closure check (§3.3.2, steps 1-3): welded directed edges; an edge with no reverse twin is on the
//      boundary;
//   3. virtual surfaces (§3.3.2, step 4): boundary edges are chained into closed contours, and each
//      contour that is planar (every point within `planarTolerance` of its Newell plane) becomes a
//      ClosureSurface of the feature (oriented against the contour so the solid stays consistently
//      oriented), triangulated. A contour that does not close or is not planar is left open and counted:
//      the runtime then shows that cut without a cap and the profile reports it as an open chain.
// Semantics are kept: closure surfaces belong to the feature's volume (Surface::volume), with class
// Closure on the building body and the volume's class on rooms (Room) and furniture (Installation), so
// the profile and the caps keep the feature's class.

#include "citylod/preprocess/CityModel.h"

#include <cstddef>

namespace citylod {

struct CloseOptions {
    double weldGrid = 1e-6;         // metres: vertices closer than this are one
    double planarTolerance = 0.01;  // metres: a contour farther from its plane stays open
    double collinearTolerance = 1e-6;  // metres: a vertex this close to an edge splits it (virtual edge)
};

struct CloseReport {
    std::size_t featuresChecked = 0;
    std::size_t featuresOpen = 0;       // had boundary edges before
    std::size_t featuresClosed = 0;     // of those, now closed
    std::size_t virtualEdges = 0;       // edge splits at T-junctions
    std::size_t virtualSurfaces = 0;    // closure surfaces added
    std::size_t openContours = 0;       // contours left open (not closed or not planar)
};

// Closes what can be closed in every building (surfaces must be triangulated). Deterministic.
CloseReport closeOpenVolumes(CityModel& model, const CloseOptions& options = {});

} // namespace citylod
