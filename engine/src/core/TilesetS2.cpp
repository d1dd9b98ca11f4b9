// The slice of S2 geometry that 3DTILES_bounding_volume_S2 needs: tokens, cell ids and points of a cell.
// Conventions follow the S2 library (s2geometry.io): 3 face bits, then 2 bits per level along a Hilbert
// curve, then a trailing 1 bit; (s, t) -> (u, v) by the quadratic projection; faces 0..5 = +x +y +z -x -y -z.
#include "citylod/core/Tileset.h"

#include <bit>
#include <cctype>

namespace citylod {

namespace {

constexpr int kMaxLevel = 30;
constexpr int kSwapMask = 1, kInvertMask = 2;
// Hilbert sub-cell position -> (i << 1 | j), per orientation; and the orientation change per position.
constexpr int kPosToIJ[4][4] = {{0, 1, 3, 2}, {0, 2, 3, 1}, {3, 2, 0, 1}, {3, 1, 0, 2}};
constexpr int kPosToOrientation[4] = {kSwapMask, 0, 0, kInvertMask | kSwapMask};

bool validCell(std::uint64_t id) {
    if (id == 0 || (id >> 61) > 5) return false;
    const std::uint64_t lsb = id & (~id + 1);
    return (lsb & 0x1555555555555555ull) != 0;  // the trailing 1 sits at an even bit position
}

double stToUv(double s) {
    return s >= 0.5 ? (1.0 / 3.0) * (4.0 * s * s - 1.0) : (1.0 / 3.0) * (1.0 - 4.0 * (1.0 - s) * (1.0 - s));
}

glm::dvec3 faceUvToXyz(int face, double u, double v) {
    switch (face) {
    case 0: return {1.0, u, v};
    case 1: return {-u, 1.0, v};
    case 2: return {-u, -v, 1.0};
    case 3: return {-1.0, -v, -u};
    case 4: return {v, -1.0, -u};
    default: return {v, u, -1.0};
    }
}

} // namespace

std::optional<std::uint64_t> s2CellFromToken(const std::string& token) {
    if (token.empty() || token.size() > 16) return std::nullopt;
    std::uint64_t id = 0;
    for (char c : token) {
        if (!std::isxdigit(static_cast<unsigned char>(c))) return std::nullopt;
        const int digit = std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : std::tolower(static_cast<unsigned char>(c)) - 'a' + 10;
        id = (id << 4) | static_cast<std::uint64_t>(digit);
    }
    id <<= 4 * (16 - token.size());
    if (!validCell(id)) return std::nullopt;
    return id;
}

std::string s2TokenFromCell(std::uint64_t cellId) {
    static const char* hex = "0123456789abcdef";
    std::string token;
    for (int shift = 60; shift >= 0; shift -= 4) token.push_back(hex[(cellId >> shift) & 0xf]);
    while (token.size() > 1 && token.back() == '0') token.pop_back();
    return token;
}

glm::dvec3 s2CellPoint(std::uint64_t cellId, double s, double t) {
    const int face = static_cast<int>(cellId >> 61);
    const int level = kMaxLevel - std::countr_zero(cellId) / 2;
    int orientation = face & kSwapMask;
    std::uint64_t i = 0, j = 0;
    for (int k = 0; k < level; ++k) {
        const int pos = static_cast<int>((cellId >> (59 - 2 * k)) & 3);
        const int ij = kPosToIJ[orientation][pos];
        i = (i << 1) | static_cast<std::uint64_t>(ij >> 1);
        j = (j << 1) | static_cast<std::uint64_t>(ij & 1);
        orientation ^= kPosToOrientation[pos];
    }
    const double scale = 1.0 / static_cast<double>(std::uint64_t{1} << level);
    const double u = stToUv((static_cast<double>(i) + s) * scale);
    const double v = stToUv((static_cast<double>(j) + t) * scale);
    return glm::normalize(faceUvToXyz(face, u, v));
}

} // namespace citylod
