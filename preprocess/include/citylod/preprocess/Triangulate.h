#pragma once
// Triangulation of planar polygons with holes (CityModel surfaces), robust to nearly collinear and
// slightly non-planar input: the polygon is projected on its best-fit plane (Newell normal) and
// triangulated by a CGAL constrained Delaunay triangulation; triangles outside the outer ring or inside
// a hole are dropped.

#include "citylod/core/Result.h"
#include "citylod/preprocess/CityModel.h"

namespace citylod {

// Fills surface.triangles (indices into the rings' vertices counted ring by ring). Fails with
// InvalidInput when the polygon is degenerate (fewer than 3 distinct vertices, zero area, non-finite).
// Triangles keep the outer ring's orientation.
Result<void> triangulateSurface(Surface& surface);

// Triangulates every surface of every building; surfaces that fail are removed and counted in the
// returned number, with one warning each in model.warnings naming building and surface.
std::size_t triangulateModel(CityModel& model);

} // namespace citylod
