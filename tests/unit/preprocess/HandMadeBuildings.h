#pragma once
// Tiny hand-made buildings for tests whose expected footprints, volumes and heights are known exactly.

#include "citylod/preprocess/CityModel.h"

namespace citylod::test {

// A planar quad a-b-c-d (counter-clockwise seen from outside) as two triangles.
inline Surface quad(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d, SemanticClass semantic) {
    Surface s;
    s.rings = {{a, b, c, d}};
    s.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.semantic = semantic;
    return s;
}

// A closed axis-aligned box [x0,x1] x [y0,y1] x [z0,z1] with ground, roof and four walls, outward-facing.
// Surface 0 is the ground, surface 1 the roof.
inline void addBox(Building& b, double x0, double y0, double x1, double y1, double z0, double z1) {
    b.surfaces.push_back(quad({x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, SemanticClass::Ground));
    b.surfaces.push_back(quad({x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, SemanticClass::Roof));
    b.surfaces.push_back(quad({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, SemanticClass::Wall));
    b.surfaces.push_back(quad({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, SemanticClass::Wall));
    b.surfaces.push_back(quad({x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, SemanticClass::Wall));
    b.surfaces.push_back(quad({x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, SemanticClass::Wall));
}

} // namespace citylod::test
