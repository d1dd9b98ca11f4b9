#pragma once
// Internal: street layout and parcels of the generator (StreetNetwork.cpp, Parcels.cpp), used by Plan.cpp.
//
// The layout is made in a straight "parameter" plane and then bent by a smooth warp into the local frame:
// recursive splits of convex cells give straight chords (streets) and convex leaves (blocks); the warp
// turns long chords into gentle curves while keeping every cell a cell (its Jacobian stays positive).

#include "citylod/preprocess/Generate.h"
#include "generate/GenUtil.h"

namespace citylod::gen::detail {

// p -> p + (a1 sin(k1 y + p1), a2 sin(k2 x + p2)); with a*k <= 0.16 the map is a bijection with
// |Jacobian - I| small, so distances change by a few percent at most.
struct Warp {
    double a1 = 0, k1 = 0, p1 = 0, a2 = 0, k2 = 0, p2 = 0;
    glm::dvec2 operator()(const glm::dvec2& p) const {
        return {p.x + a1 * std::sin(k1 * p.y + p1), p.y + a2 * std::sin(k2 * p.x + p2)};
    }
    // Image of a direction d at p (the Jacobian applied to d), normalised.
    glm::dvec2 direction(const glm::dvec2& p, const glm::dvec2& d) const {
        const glm::dvec2 j{d.x + a1 * k1 * std::cos(k1 * p.y + p1) * d.y, d.y + a2 * k2 * std::cos(k2 * p.x + p2) * d.x};
        return glm::normalize(j);
    }
};

// Convex CCW polygon whose edge i (pts[i] -> pts[i+1]) borders a street of half-width halfWidth[i]
// (0 on the district boundary).
struct EdgePoly {
    Ring2 pts;
    std::vector<double> halfWidth;
};

struct BlockCell {
    EdgePoly poly;  // parameter plane
    int hood = 0;   // neighbourhood: the arterial-bounded superblock it lies in
};

struct StreetLayout {
    Warp warp;
    std::vector<Street> streets;          // local frame (warped, densified)
    std::vector<BlockCell> blocks;        // parameter plane
    std::vector<glm::dvec2> hoodCentres;  // parameter plane, one per neighbourhood
};

double streetWidth(StreetClass c);
StreetLayout layoutStreets(double extent, std::uint64_t seed);

// Minimum-area oriented box of a convex polygon: `u` is the unit direction of its longer side.
struct Obb {
    glm::dvec2 u{1.0, 0.0};
    double lenU = 0.0, lenV = 0.0;
};
Obb orientedBox(const Ring2& poly);

struct ZoneParams {
    double frontageMin, frontageMax;  // parcel width along the street
    double rowDepth;                  // parcel depth; blocks deeper than ~2 rows get two rows
    double sideSetback, frontSetback; // distance kept from the parcel boundary (each side)
};
const ZoneParams& zoneParams(Zone z);

// Block buildable area: the block minus street half-widths + sidewalk (and a margin on the district
// boundary). Empty when nothing useful remains.
Ring2 buildableArea(const EdgePoly& block, double sidewalk, double boundaryMargin);
// Splits a convex buildable area into convex parcels (rows along the block's long axis, then cuts).
std::vector<Ring2> splitIntoParcels(const Ring2& buildable, const ZoneParams& zp, Rng& rng);

// Largest (roughly) axis-aligned rectangle, in the frame (u, perpLeft(u)), inside a simple polygon.
struct FrameRect {
    glm::dvec2 centre{0.0};  // local frame
    glm::dvec2 u{1.0, 0.0};
    double halfU = 0.0, halfV = 0.0;
};
FrameRect inscribedRect(const Ring2& poly, const glm::dvec2& u);

// Mansard roofs: horizontal inset of the upper ring for a roof of height h.
inline double mansardInset(double h) { return std::min(1.1, 0.36 * h); }

// Offsetting gave a valid ring: same vertex count as the cleaned input, same orientation, every edge
// keeps its direction.
bool offsetIsValid(const Ring2& ring, const Ring2& offset);

} // namespace citylod::gen::detail
