// Surface extraction from a voxel grid that keeps planar faces and right angles (issue 6, fast morphology):
// instead of two triangles per voxel face (or marching cubes, which bevels every edge), all voxel faces of
// one grid plane and orientation are merged into polygons, and only the surface's corners are kept as
// polygon vertices.
//
// Why the result is watertight: a grid point is a corner when its 2x2x2 cell configuration is not
// invariant along any axis (elsewhere the surface is locally a plane or a straight crease). Every polygon
// keeps exactly the corners on its contour, so the two polygons meeting along a crease see the same
// vertices on it and their triangles share edges exactly (positions come from integers, bit-equal). The
// grid must be manifold (makeManifold) so every crease has exactly two polygons.

#include "generalize/VoxelGrid.h"

#include "citylod/preprocess/Triangulate.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace citylod::voxel {
namespace {

bool isCorner(const Grid& g, int i, int j, int k) {
    bool c[2][2][2];
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) c[dx][dy][dz] = g.at(i - 1 + dx, j - 1 + dy, k - 1 + dz);
    bool invX = true, invY = true, invZ = true;
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
            invX = invX && c[0][a][b] == c[1][a][b];
            invY = invY && c[a][0][b] == c[a][1][b];
            invZ = invZ && c[a][b][0] == c[a][b][1];
        }
    return !(invX || invY || invZ);
}

// Directions in the (u, v) plane: 0 +u, 1 +v, 2 -u, 3 -v.
constexpr int kDu[4] = {1, 0, -1, 0};
constexpr int kDv[4] = {0, 1, 0, -1};

struct PlaneMask {
    int nu = 0, nv = 0;
    std::vector<std::uint8_t> bits;
    std::uint8_t want = 1;  // the face value traced: 1 faces +axis, 2 faces -axis
    bool at(int p, int q) const { return p >= 0 && q >= 0 && p < nu && q < nv && bits[std::size_t(p) + std::size_t(nu) * std::size_t(q)] == want; }
};

// Directed contour loops of the mask's cells, region on the left; at a pinch vertex the left turn wins so
// cells touching only at a corner get separate loops. Vertices as (p, q) grid points.
std::vector<std::vector<std::pair<int, int>>> traceLoops(const PlaneMask& m) {
    const long width = m.nu + 1;
    const auto key = [&](int p, int q, int dir) { return (long(p) + width * long(q)) * 4 + dir; };
    std::unordered_map<long, bool> edges;  // key -> used
    for (int q = 0; q < m.nv; ++q)
        for (int p = 0; p < m.nu; ++p) {
            if (!m.at(p, q)) continue;
            if (!m.at(p, q - 1)) edges.emplace(key(p, q, 0), false);
            if (!m.at(p + 1, q)) edges.emplace(key(p + 1, q, 1), false);
            if (!m.at(p, q + 1)) edges.emplace(key(p + 1, q + 1, 2), false);
            if (!m.at(p - 1, q)) edges.emplace(key(p, q + 1, 3), false);
        }
    std::vector<std::vector<std::pair<int, int>>> loops;
    // Deterministic order: walk the cells again and start at their unused edges.
    for (int q = 0; q < m.nv; ++q)
        for (int p = 0; p < m.nu; ++p) {
            if (!m.at(p, q) || m.at(p, q - 1)) continue;
            auto start = edges.find(key(p, q, 0));
            if (start == edges.end() || start->second) continue;
            std::vector<std::pair<int, int>> loop;
            int cp = p, cq = q, dir = 0;
            for (;;) {
                edges[key(cp, cq, dir)] = true;
                loop.emplace_back(cp, cq);
                cp += kDu[dir];
                cq += kDv[dir];
                int next = -1;
                for (int turn : {1, 0, 3}) {
                    const int d = (dir + turn) % 4;
                    if (edges.count(key(cp, cq, d))) {
                        next = d;
                        break;
                    }
                }
                if (next < 0 || edges[key(cp, cq, next)]) break;  // back at the start edge
                dir = next;
            }
            loops.push_back(std::move(loop));
        }
    // Loops that start at a non-bottom edge do not exist: every loop has a lowest row, whose cells have a
    // bottom edge, so the scan above starts every loop.
    return loops;
}

} // namespace

NodeMesh extractSurface(const Grid& g) {
    NodeMesh out;
    const int dims[3] = {g.nx, g.ny, g.nz};
    const std::size_t strides[3] = {1, std::size_t(g.nx), std::size_t(g.nx) * std::size_t(g.ny)};
    // Faces only lie on planes through the solid's box: scan that box (grown by one plane), not the grid.
    int lo[3], hi[3];
    g.solidBounds(lo, hi);
    if (lo[0] > hi[0]) return out;
    for (int axis = 0; axis < 3; ++axis) {
        const int au = (axis + 1) % 3, av = (axis + 2) % 3;  // (u, v, axis) right-handed
        PlaneMask mask;
        mask.nu = dims[au];
        mask.nv = dims[av];
        mask.bits.assign(std::size_t(mask.nu) * std::size_t(mask.nv), 0);
        for (int s = lo[axis]; s <= hi[axis] + 1; ++s) {
            // Cells before (s-1) and after (s) the plane (outside the grid: empty): 1 where the solid ends
            // (face towards +axis), 2 where it starts (towards -axis), both masks in one pass.
            std::uint8_t any = 0;
            std::fill(mask.bits.begin(), mask.bits.end(), std::uint8_t(0));
            for (int q = lo[av]; q <= hi[av]; ++q)
                for (int p = lo[au]; p <= hi[au]; ++p) {
                    const std::size_t idx = std::size_t(p) * strides[au] + std::size_t(q) * strides[av];
                    const std::uint8_t b = s > 0 ? g.cells[idx + std::size_t(s - 1) * strides[axis]] : 0;
                    const std::uint8_t a = s < dims[axis] ? g.cells[idx + std::size_t(s) * strides[axis]] : 0;
                    const std::uint8_t face = std::uint8_t(b + 2 * a) % 3;  // (1,0) -> 1, (0,1) -> 2, else 0
                    mask.bits[std::size_t(p) + std::size_t(mask.nu) * std::size_t(q)] = face;
                    any |= face;
                }
            if (!any) continue;
            for (int sign : {1, -1}) {
                mask.want = sign > 0 ? 1 : 2;
                if (!(any & mask.want)) continue;
                const auto loops = traceLoops(mask);
                Surface surface;
                for (const auto& loop : loops) {
                    std::vector<glm::dvec3> ring;
                    for (const auto& [p, q] : loop) {
                        int c[3];
                        c[axis] = s;
                        c[au] = p;
                        c[av] = q;
                        if (!isCorner(g, c[0], c[1], c[2])) continue;
                        ring.push_back(g.frame.gridPoint(c[0], c[1], c[2]));
                    }
                    if (ring.size() >= 3) surface.rings.push_back(std::move(ring));
                }
                if (surface.rings.empty()) continue;
                // The first ring must be an outer one for the plane estimate: take the largest.
                const auto area = [&](const std::vector<glm::dvec3>& r) {
                    glm::dvec3 n(0.0);
                    for (std::size_t i = 0; i < r.size(); ++i) n += glm::cross(r[i] - r[0], r[(i + 1) % r.size()] - r[0]);
                    return glm::length(n);
                };
                std::size_t largest = 0;
                for (std::size_t r = 1; r < surface.rings.size(); ++r)
                    if (area(surface.rings[r]) > area(surface.rings[largest])) largest = r;
                std::swap(surface.rings[0], surface.rings[largest]);
                if (!triangulateSurface(surface)) continue;  // cannot happen for contour loops of a mask
                glm::dvec3 frameNormal(0.0);
                frameNormal[axis] = double(sign);
                const glm::dvec3 normal = g.frame.toWorld(frameNormal);
                std::vector<glm::dvec3> flat;
                for (const auto& r : surface.rings) flat.insert(flat.end(), r.begin(), r.end());
                const auto base = std::uint32_t(out.positions.size());
                for (const auto& p : flat) {
                    out.positions.push_back(p);
                    out.normals.push_back(glm::vec3(normal));
                }
                for (const auto& t : surface.triangles) {
                    const glm::dvec3 n = glm::cross(flat[t[1]] - flat[t[0]], flat[t[2]] - flat[t[0]]);
                    const bool flip = glm::dot(n, normal) < 0.0;
                    out.indices.push_back(base + t[0]);
                    out.indices.push_back(base + (flip ? t[2] : t[1]));
                    out.indices.push_back(base + (flip ? t[1] : t[2]));
                }
            }
        }
    }
    return out;
}

} // namespace citylod::voxel
