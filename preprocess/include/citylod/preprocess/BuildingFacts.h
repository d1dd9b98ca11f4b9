#pragma once
// Per-building analysis (seed 002 §3.1 and §3.3.1): what clustering needs to know about each building.
//
// Units: metres in the CityModel's local frame (x east, y north, z up); angles in degrees; hue in degrees
// [0, 360); saturation and value in [0, 1].

#include "citylod/core/Result.h"
#include "citylod/preprocess/CityModel.h"

#include <glm/glm.hpp>

#include <vector>

namespace citylod {

// A footprint polygon: one outer ring (counter-clockwise) and its holes (clockwise), in the xy plane.
struct FootprintPolygon {
    std::vector<glm::dvec2> outer;
    std::vector<std::vector<glm::dvec2>> holes;
};

// Roof texture statistics (seed 002 eq. 2–4): texels under the roof triangles, converted to HSV.
struct RoofTextureFeatures {
    double hueMean = 0.0;         // circular mean, degrees
    double hueDeviation = 0.0;    // circular standard deviation, degrees (the paper's "variance" index)
    double saturationMean = 0.0;
    double valueMean = 0.0;
    double valueDeviation = 0.0;
    std::size_t samples = 0;      // texels (or, for flat colours, area-weighted samples) used
    bool fromTexture = false;     // false: taken from material colours (no roof texture)
};

struct BuildingFacts {
    int building = -1;                      // index into CityModel::buildings
    std::vector<FootprintPolygon> footprint;  // union of the projected triangles; may have several parts
    double footprintArea = 0.0;             // m², holes subtracted
    glm::dvec2 centroid{0.0};               // area centroid of the footprint (bbox centre if area is 0)
    double groundZ = 0.0;                   // lowest ground-surface vertex (lowest vertex without ground)
    double topZ = 0.0;                      // highest vertex (the paper's building height reference)
    double height = 0.0;                    // topZ - groundZ
    double volume = 0.0;                    // |signed volume| of the triangles (exact for closed solids)
    std::size_t triangleCount = 0;
    std::size_t roofTriangleCount = 0;
    double roofArea = 0.0;                  // m², true (not projected) area of the roof triangles
    RoofTextureFeatures roof;
};

struct AnalysisOptions {
    // A triangle is roof when its normal's zenith angle is below this (seed 002 eq. 1, 10°). Surfaces that
    // carry an explicit Roof semantic count as roof whatever their slope (pitched roofs exceed 10°).
    double roofZenithDegrees = 10.0;
    bool useRoofSemantics = true;
    // Upper bound on texels sampled per building, spread evenly over its roof triangles, so huge roof
    // textures cost bounded time; statistics of a uniform subsample are unbiased.
    std::size_t maxRoofSamples = 1024;
    // Footprint vertices are snapped to this grid (metres) for the exact integer union.
    double footprintResolution = 0.001;
};

// Footprint of one building: the union of its triangles projected on the xy plane (robust to overlapping
// parts and non-manifold input because the union is computed in integer coordinates by Clipper with the
// non-zero fill rule). Triangles with zero projected area (vertical walls) are ignored.
std::vector<FootprintPolygon> computeFootprint(const Building& building, double resolution = 0.001);

double polygonArea(const FootprintPolygon& polygon);  // outer minus holes, m²

// Roof texture features of one building (eq. 2–4 over the texels under each roof triangle; material
// colour for untextured roof triangles, weighted by area).
RoofTextureFeatures computeRoofFeatures(const CityModel& model, const Building& building,
                                        const AnalysisOptions& options);

// All facts of one building. Buildings without triangles get zero area and a warning-free empty footprint.
BuildingFacts analyzeBuilding(const CityModel& model, int buildingIndex, const AnalysisOptions& options = {});

// Every building, in parallel (TBB); result[i].building == i.
std::vector<BuildingFacts> analyzeModel(const CityModel& model, const AnalysisOptions& options = {});

// RGB (0..255) to HSV: hue degrees [0, 360), saturation and value [0, 1]. Hue of greys is 0.
glm::dvec3 rgbToHsv(double r, double g, double b);

} // namespace citylod
