#pragma once
// Internal: closed-shell building blocks shared by BuildingGeometry.cpp, Detail.cpp and Interiors.cpp.
// Every face is emitted counter-clockwise seen from outside its solid.

#include "citylod/preprocess/Generate.h"
#include "generate/GenUtil.h"
#include "generate/Layout.h"

namespace citylod::gen::detail {

using Ring3 = std::vector<glm::dvec3>;

inline GenSurface makeFace(Ring3 outer, SemanticClass sem, int material) {
    GenSurface s;
    s.rings.push_back(std::move(outer));
    s.semantic = sem;
    s.material = material;
    return s;
}

// Box o + i*a1 + j*a2 + k*a3 (i, j, k in {0, 1}); (a1, a2, a3) must be right-handed.
void addBox(std::vector<GenSurface>& shell, const glm::dvec3& o, const glm::dvec3& a1, const glm::dvec3& a2,
            const glm::dvec3& a3, SemanticClass side, SemanticClass top, SemanticClass bottom, int material);

// Metres covered by one image of texture t (facade: 2 bays x 2 storeys; roof: 8 m), for UVs.
glm::dvec2 textureMetres(int texture);

// A vertical wall polygon in its own plane: `a` on the ground, unit direction `t` along the wall, points
// given as (s, z) with s metres from `a`. The outward normal is t rotated -90 degrees about z (the right of
// the walking direction), so polygons counter-clockwise in (s, z) face outwards. `s0` shifts the facade
// texture so it runs on around the building.
struct WallFrame {
    glm::dvec2 a{0.0}, t{1.0, 0.0};
    double s0 = 0.0;
    glm::dvec3 at(double s, double z) const { return {a.x + t.x * s, a.y + t.y * s, z}; }
    glm::dvec3 normal() const { return {t.y, -t.x, 0.0}; }
};

// Adds a textured wall polygon (outer ring CCW in (s, z), holes CW) to the shell.
void addWall(std::vector<GenSurface>& shell, const WallFrame& f, const std::vector<std::vector<glm::dvec2>>& sz,
             int texture, int material);

// Detail mode: a rectangular wall [0, len] x [0, h] with one window opening per bay and storey: the wall
// gets the holes, each opening a recessed pane (Window) and four reveals, so the shell stays closed.
// Returns false (adding nothing) when the wall is too small for a window.
bool addWallWithWindows(std::vector<GenSurface>& shell, const WallFrame& f, double len, double h,
                        double storeyHeight, int texture, int material);

// Detail mode: ledges (storey bands and a cornice) in front of a rectangular wall, as boxes.
void addLedges(std::vector<std::vector<GenSurface>>& solids, const WallFrame& f, double len, double h,
               double storeyHeight, int material);

// Planar-projected roof UVs (metres / texture size), aligned with the polygon's first edge.
void setRoofUvs(GenSurface& s, int texture, double offset);

} // namespace citylod::gen::detail
