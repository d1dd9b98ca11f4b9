// Facing classes and the proof that a class faces away from an eye. Contract in FacingClasses.h; the cone
// test follows meshoptimizer's cluster cone culling (meshopt_computeClusterBounds), with the box of the
// triangles in place of an apex so that no triangle's position can escape it.
#include "citylod/engine/FacingClasses.h"

#include <algorithm>
#include <cmath>

namespace citylod {

namespace {
constexpr double kFlat = 0.98;       // |n.z| / |n| from which a face counts as up or down (within 11.5 degrees)
constexpr double kUpright = 0.2;     // |n.z| / |n| up to which it counts as upright (a wall)
constexpr double kPadMetres = 0.01;  // vertices are floats relative to a double origin
constexpr double kCosSlack = 1e-9;   // rounding of the normals: widen every cone a little (4.5e-5 rad)

glm::dvec3 faceNormal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) { return glm::cross(b - a, c - a); }

// Sector of the azimuth of (x, y) among `sectors` equal ones, sector 0 centred on +x, counter-clockwise.
std::uint32_t azimuthSector(double x, double y, int sectors) {
    const double turns = std::atan2(y, x) / (2.0 * M_PI) + 0.5 / sectors;
    return std::uint32_t(int(std::floor((turns - std::floor(turns)) * sectors)) % sectors);
}
} // namespace

std::uint32_t facingClassOf(const glm::dvec3& n) {
    const double len = glm::length(n);
    if (!(len > 0.0)) return 0;
    const double z = n.z / len;
    if (z >= kFlat) return 0;
    if (z <= -kFlat) return kFacingClasses - 1;
    if (z > kUpright) return 1 + azimuthSector(n.x, n.y, 8);
    if (z >= -kUpright) return 9 + azimuthSector(n.x, n.y, 16);
    return 25 + azimuthSector(n.x, n.y, 8);
}

void FacingBoundsBuilder::addAxis(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    box_.extend(a);
    box_.extend(b);
    box_.extend(c);
    const glm::dvec3 n = faceNormal(a, b, c);
    const double len = glm::length(n);
    if (len > 0.0) normalSum_ += n / len;
}

void FacingBoundsBuilder::addSpread(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 n = faceNormal(a, b, c);
    const double len = glm::length(n), sum = glm::length(normalSum_);
    if (!(len > 0.0)) return;  // degenerate: draws nothing whichever way it "faces"
    any_ = true;
    minCos_ = sum > 0.0 ? std::min(minCos_, glm::dot(n / len, normalSum_ / sum)) : -1.0;
}

FacingBounds FacingBoundsBuilder::bounds() const {
    FacingBounds f;
    f.box = box_;
    const double sum = glm::length(normalSum_);
    if (sum > 0.0) f.axis = normalSum_ / sum;
    const double c = minCos_ - kCosSlack;
    // No proper member (only degenerate ones): nothing is drawn, any proof holds; keep it simple and
    // let the axis test alone decide (spread 0).
    f.sinSpread = !any_ ? 0.0 : (c > 0.0 ? std::sqrt(std::max(0.0, 1.0 - c * c)) : 2.0);
    return f;
}

bool facesAwayFrom(const FacingBounds& f, const glm::dvec3& eye) {
    if (f.box.empty() || !(f.sinSpread < 1.0)) return false;
    // Triangle with unit normal n through p faces away iff (p - eye)·n > 0. For every n within the cone
    // that holds iff (p - eye)·axis > |p - eye| sin(spread). Over the box, the left side is smallest and
    // |p - eye| largest at corners (chosen per axis), so bounding each separately is a proof.
    const glm::dvec3 lo = f.box.min - kPadMetres, hi = f.box.max + kPadMetres;
    double nearest = 0.0, farthest2 = 0.0;
    for (int i = 0; i < 3; ++i) {
        nearest += f.axis[i] * ((f.axis[i] >= 0.0 ? lo[i] : hi[i]) - eye[i]);
        farthest2 += std::max((lo[i] - eye[i]) * (lo[i] - eye[i]), (hi[i] - eye[i]) * (hi[i] - eye[i]));
    }
    const double farthest = std::sqrt(farthest2);
    return nearest > farthest * f.sinSpread + 1e-9 * farthest;
}

} // namespace citylod
