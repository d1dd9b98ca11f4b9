// Dense binary voxel grids for the fast morphology backend (seed 000 §4.1 computed on a grid instead of by
// Minkowski sums; seed 001 §21.3.3 voxelizes the same way).
//
// Why a grid: a cube structuring element is separable, so dilation and erosion by E(t) are three 1-D
// running-window passes, O(cells) whatever t is, where the exact Minkowski sum costs a Nef union per
// convex piece. The grid is aligned with the building's main axes so walls fall on grid planes and the
// result keeps right angles.

#include "generalize/VoxelGrid.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace citylod::voxel {

glm::dvec3 GridFrame::toFrame(const glm::dvec3& p) const {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * p.x + s * p.y, -s * p.x + c * p.y, p.z};
}

glm::dvec3 GridFrame::toWorld(const glm::dvec3& p) const {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
}

glm::dvec3 GridFrame::gridPoint(long i, long j, long k) const {
    return toWorld(origin + glm::dvec3(double(i), double(j), double(k)) * step);
}

std::size_t Grid::solidCount() const {
    return std::size_t(std::count(cells.begin(), cells.end(), std::uint8_t(1)));
}

void Grid::solidBounds(int lo[3], int hi[3]) const {
    lo[0] = nx, lo[1] = ny, lo[2] = nz;
    hi[0] = hi[1] = hi[2] = -1;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
            const std::uint8_t* row = cells.data() + index(0, j, k);
            const std::uint8_t* first = std::find(row, row + nx, std::uint8_t(1));
            if (first == row + nx) continue;
            const int last = nx - 1 - int(std::find(std::make_reverse_iterator(row + nx), std::make_reverse_iterator(row), std::uint8_t(1)) -
                                          std::make_reverse_iterator(row + nx));
            lo[0] = std::min(lo[0], int(first - row));
            hi[0] = std::max(hi[0], last);
            lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
            lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
        }
}

Grid makeGrid(const GridFrame& frame, glm::dvec3 lo, glm::dvec3 hi, int pad) {
    Grid g;
    g.frame = frame;
    g.frame.origin = lo - glm::dvec3(double(pad) * frame.step);
    const glm::dvec3 size = (hi - lo) / frame.step;
    g.nx = int(std::ceil(size.x - 1e-9)) + 2 * pad;
    g.ny = int(std::ceil(size.y - 1e-9)) + 2 * pad;
    g.nz = int(std::ceil(size.z - 1e-9)) + 2 * pad;
    g.nx = std::max(g.nx, 1);
    g.ny = std::max(g.ny, 1);
    g.nz = std::max(g.nz, 1);
    g.cells.assign(std::size_t(g.nx) * std::size_t(g.ny) * std::size_t(g.nz), 0);
    return g;
}

namespace {

struct Crossing {
    std::uint32_t column;
    float sign;
    double z;  // grid units
};

} // namespace

void rasterize(const NodeMesh& mesh, Grid& grid) {
    // Ray offsets inside the cell (grid units): irrational-looking so a ray almost surely misses the
    // vertices and edges of facets whose corners lie on grid lines (walls, roof diagonals).
    constexpr double kNudgeX = 0.5 + 1.3713e-4, kNudgeY = 0.5 + 2.7183e-4;
    std::vector<Crossing> crossings;
    const auto toGrid = [&](const glm::dvec3& p) { return (grid.frame.toFrame(p) - grid.frame.origin) / grid.frame.step; };
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::dvec3 a = toGrid(mesh.positions[mesh.indices[t]]);
        const glm::dvec3 b = toGrid(mesh.positions[mesh.indices[t + 1]]);
        const glm::dvec3 c = toGrid(mesh.positions[mesh.indices[t + 2]]);
        const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (std::abs(area2) < 1e-14) continue;  // vertical facet: no vertical ray crosses it
        const float sign = area2 > 0.0 ? 1.0f : -1.0f;  // counter-clockwise from above: faces up
        const int i0 = std::max(0, int(std::ceil(std::min({a.x, b.x, c.x}) - kNudgeX)));
        const int i1 = std::min(grid.nx - 1, int(std::floor(std::max({a.x, b.x, c.x}) - kNudgeX)));
        const int j0 = std::max(0, int(std::ceil(std::min({a.y, b.y, c.y}) - kNudgeY)));
        const int j1 = std::min(grid.ny - 1, int(std::floor(std::max({a.y, b.y, c.y}) - kNudgeY)));
        for (int j = j0; j <= j1; ++j) {
            const double y = j + kNudgeY;
            for (int i = i0; i <= i1; ++i) {
                const double x = i + kNudgeX;
                // Barycentric weights from edge functions, normalised by the signed area.
                const double wa = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) / area2;
                const double wb = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) / area2;
                const double wc = 1.0 - wa - wb;
                if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
                crossings.push_back({std::uint32_t(i + grid.nx * j), sign, wa * a.z + wb * b.z + wc * c.z});
            }
        }
    }
    std::sort(crossings.begin(), crossings.end(), [](const Crossing& l, const Crossing& r) {
        return l.column != r.column ? l.column < r.column : l.z > r.z;
    });
    const std::size_t layer = std::size_t(grid.nx) * std::size_t(grid.ny);
    for (std::size_t first = 0; first < crossings.size();) {
        std::size_t last = first;
        while (last < crossings.size() && crossings[last].column == crossings[first].column) ++last;
        // Winding from above: a facet facing up above the point means the point is under a roof.
        double winding = 0.0;
        std::size_t next = first;
        for (int k = grid.nz - 1; k >= 0; --k) {
            const double zc = k + 0.5;
            while (next < last && crossings[next].z > zc) winding += crossings[next++].sign;
            if (std::abs(winding) > 0.5) grid.cells[crossings[first].column + layer * std::size_t(k)] = 1;
        }
        first = last;
    }
}

namespace {

// Running-window count over `rows` rows of `width` contiguous bytes, `rowStride` apart: out row i keeps
// the cells whose count over input rows [i-r, i+r] reaches `need`. `in` and `out` must not alias. The
// inner loops run along contiguous memory, so the y and z passes vectorize like the x pass.
void slideRows(const std::uint8_t* in, std::uint8_t* out, std::size_t width, int rows, std::size_t rowStride, int r, int need,
               std::vector<std::uint16_t>& count) {
    count.assign(width, 0);
    for (int i = 0; i < std::min(rows, r); ++i) {
        const std::uint8_t* row = in + std::size_t(i) * rowStride;
        for (std::size_t x = 0; x < width; ++x) count[x] = std::uint16_t(count[x] + row[x]);
    }
    for (int i = 0; i < rows; ++i) {
        if (i + r < rows) {
            const std::uint8_t* add = in + std::size_t(i + r) * rowStride;
            for (std::size_t x = 0; x < width; ++x) count[x] = std::uint16_t(count[x] + add[x]);
        }
        if (i - r - 1 >= 0) {
            const std::uint8_t* sub = in + std::size_t(i - r - 1) * rowStride;
            for (std::size_t x = 0; x < width; ++x) count[x] = std::uint16_t(count[x] - sub[x]);
        }
        std::uint8_t* o = out + std::size_t(i) * rowStride;
        for (std::size_t x = 0; x < width; ++x) o[x] = std::uint8_t(count[x] >= need);
    }
}

// One pass along `axis`: dilation keeps a cell when any within ±r is set, erosion when all 2r+1 are.
// The input moves to a per-thread scratch buffer (swap, no copy, no allocation after the first call) and
// every output cell is written.
void filterAxis(Grid& grid, int axis, int r, bool dilation) {
    const int need = dilation ? 1 : 2 * r + 1;
    const std::size_t nx = std::size_t(grid.nx), plane = nx * std::size_t(grid.ny);
    thread_local std::vector<std::uint8_t> in;
    thread_local std::vector<std::uint16_t> count;
    in.swap(grid.cells);
    grid.cells.resize(in.size());
    if (axis == 2) {
        slideRows(in.data(), grid.cells.data(), plane, grid.nz, plane, r, need, count);
        return;
    }
    if (axis == 1) {
        for (int k = 0; k < grid.nz; ++k)
            slideRows(in.data() + std::size_t(k) * plane, grid.cells.data() + std::size_t(k) * plane, nx, grid.ny, nx, r, need, count);
        return;
    }
    // x: a running count along each row, in three branch-free stretches (window clipped on the left,
    // whole, clipped on the right).
    const int n = grid.nx;
    for (std::size_t row = 0; row < std::size_t(grid.ny) * std::size_t(grid.nz); ++row) {
        const std::uint8_t* line = in.data() + row * nx;
        std::uint8_t* o = grid.cells.data() + row * nx;
        int c = 0;
        for (int i = 0; i < std::min(r, n); ++i) c += line[i];
        int i = 0;
        for (; i < n && i - r - 1 < 0; ++i) {
            if (i + r < n) c += line[i + r];
            o[i] = std::uint8_t(c >= need);
        }
        for (; i + r < n; ++i) {
            c += line[i + r] - line[i - r - 1];
            o[i] = std::uint8_t(c >= need);
        }
        for (; i < n; ++i) {
            c -= line[i - r - 1];
            o[i] = std::uint8_t(c >= need);
        }
    }
}

// 2x2x2 configurations (bit x + 2y + 4z) whose boundary is not a manifold around the shared vertex or
// one of its six half-edges: solid or empty cells not 6-connected, or a 2x2 slab in a diagonal pattern.
std::array<bool, 256> makeBadTable() {
    std::array<bool, 256> bad{};
    for (int mask = 0; mask < 256; ++mask) {
        const auto components = [&](bool solid) {
            int seen = 0, count = 0;
            for (int start = 0; start < 8; ++start) {
                if (((mask >> start) & 1) != int(solid) || ((seen >> start) & 1)) continue;
                ++count;
                int stack[8], top = 0;
                stack[top++] = start;
                seen |= 1 << start;
                while (top > 0) {
                    const int c = stack[--top];
                    for (int bit : {1, 2, 4}) {
                        const int d = c ^ bit;
                        if (((mask >> d) & 1) == int(solid) && !((seen >> d) & 1)) {
                            seen |= 1 << d;
                            stack[top++] = d;
                        }
                    }
                }
            }
            return count;
        };
        bool b = components(true) > 1 || components(false) > 1;
        // Slabs: the four cells sharing one coordinate bit surround one half-edge from the vertex.
        for (int axis : {1, 2, 4})
            for (int side : {0, 1}) {
                int cells[4], n = 0;
                for (int c = 0; c < 8; ++c)
                    if (((c & axis) != 0) == (side == 1)) cells[n++] = c;
                // cells[0] and cells[3] are diagonal, as are cells[1] and cells[2].
                const int v0 = (mask >> cells[0]) & 1, v1 = (mask >> cells[1]) & 1;
                const int v2 = (mask >> cells[2]) & 1, v3 = (mask >> cells[3]) & 1;
                if (v0 == v3 && v1 == v2 && v0 != v1) b = true;
            }
        bad[std::size_t(mask)] = b;
    }
    return bad;
}

} // namespace

void dilate(Grid& grid, int r) {
    if (r <= 0) return;
    for (int axis = 0; axis < 3; ++axis) filterAxis(grid, axis, r, true);
}

void erode(Grid& grid, int r) {
    if (r <= 0) return;
    for (int axis = 0; axis < 3; ++axis) filterAxis(grid, axis, r, false);
}

std::size_t makeManifold(Grid& grid) {
    static const std::array<bool, 256> bad = makeBadTable();
    std::size_t filled = 0;
    // Only grid points whose eight cells are all inside the grid: the outermost layer stays empty (the
    // callers pad), so points on the grid's hull see only empty cells and are fine.
    const std::size_t nx = std::size_t(grid.nx);
    std::vector<std::uint8_t> rowAny(std::size_t(grid.ny) * std::size_t(grid.nz));
    for (bool changed = true; changed;) {
        changed = false;
        // Rows without solid cells: a point whose four rows are empty sees an empty configuration.
        for (std::size_t row = 0; row < rowAny.size(); ++row) {
            const std::uint8_t* line = grid.cells.data() + row * nx;
            rowAny[row] = std::uint8_t(std::find(line, line + nx, std::uint8_t(1)) != line + nx);
        }
        const auto rowIndex = [&](int j, int k) { return std::size_t(j) + std::size_t(grid.ny) * std::size_t(k); };
        // Only points around solid cells can see a mixed configuration: the solid box grown by one.
        int lo[3], hi[3];
        grid.solidBounds(lo, hi);
        if (lo[0] > hi[0]) break;
        for (int k = std::max(1, lo[2]); k <= std::min(grid.nz - 1, hi[2] + 1); ++k)
            for (int j = std::max(1, lo[1]); j <= std::min(grid.ny - 1, hi[1] + 1); ++j) {
                if (!(rowAny[rowIndex(j - 1, k - 1)] | rowAny[rowIndex(j, k - 1)] | rowAny[rowIndex(j - 1, k)] | rowAny[rowIndex(j, k)])) continue;
                for (int i = std::max(1, lo[0]); i <= std::min(grid.nx - 1, hi[0] + 1); ++i) {
                    // Rows (y, z) = (j-1, k-1), (j, k-1), (j-1, k), (j, k); bit x + 2y + 4z.
                    const std::uint8_t* r00 = &grid.cells[grid.index(0, j - 1, k - 1)];
                    const std::uint8_t* r10 = &grid.cells[grid.index(0, j, k - 1)];
                    const std::uint8_t* r01 = &grid.cells[grid.index(0, j - 1, k)];
                    const std::uint8_t* r11 = &grid.cells[grid.index(0, j, k)];
                    const int mask = r00[i - 1] | r00[i] << 1 | r10[i - 1] << 2 | r10[i] << 3 | r01[i - 1] << 4 |
                                     r01[i] << 5 | r11[i - 1] << 6 | r11[i] << 7;
                    if (mask == 0 || mask == 255 || !bad[std::size_t(mask)]) continue;
                    for (int c = 0; c < 8; ++c) {
                        std::uint8_t& cell = grid.cells[grid.index(i - 1 + (c & 1), j - 1 + ((c >> 1) & 1), k - 1 + ((c >> 2) & 1))];
                        if (!cell) {
                            cell = 1;
                            ++filled;
                        }
                    }
                    changed = true;
                }
            }
    }
    return filled;
}

} // namespace citylod::voxel
