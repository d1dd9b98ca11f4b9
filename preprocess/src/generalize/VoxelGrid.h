#pragma once
// A dense binary voxel grid in a frame rotated about z (the building's main axes), shared by the fast
// morphology backend, volume IoU and (later) voxel generalization. Internal to preprocess.

#include "citylod/preprocess/Hlod.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace citylod::voxel {

// World <-> grid frame: frame = R(-angle) · world; cell (i, j, k) spans origin + [i, i+1]·step etc.
struct GridFrame {
    double angle = 0.0;       // radians about z
    glm::dvec3 origin{0.0};   // in the rotated frame
    double step = 1.0;
    glm::dvec3 toFrame(const glm::dvec3& p) const;
    glm::dvec3 toWorld(const glm::dvec3& p) const;
    // World position of grid point (i, j, k): computed from integers only, so equal grid points give
    // bit-equal doubles (the extracted surfaces weld by exact position).
    glm::dvec3 gridPoint(long i, long j, long k) const;
};

struct Grid {
    GridFrame frame;
    int nx = 0, ny = 0, nz = 0;
    std::vector<std::uint8_t> cells;  // 1 = solid; index i + nx·(j + ny·k)

    std::size_t index(int i, int j, int k) const { return std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * std::size_t(k)); }
    // Out-of-range cells are empty.
    bool at(int i, int j, int k) const {
        if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return false;
        return cells[index(i, j, k)] != 0;
    }
    std::size_t cellCount() const { return cells.size(); }
    // Smallest cell box holding every solid cell, inclusive ([lo, hi] per axis); lo > hi when empty.
    void solidBounds(int lo[3], int hi[3]) const;
    std::size_t solidCount() const;
};

// An empty grid covering the frame-space box [lo, hi] with `pad` extra cells on every side; the origin is
// lo - pad·step exactly, so faces at lo fall on grid planes.
Grid makeGrid(const GridFrame& frame, glm::dvec3 lo, glm::dvec3 hi, int pad);

// Marks every cell whose centre has a non-zero winding number counted from above (the sum over triangles
// above the centre of sign(normal z)); a vertical ray per column, centres nudged off grid lines so rays do
// not run along shared edges. Union of overlapping closed components; a missing ground surface is harmless.
void rasterize(const NodeMesh& mesh, Grid& grid);

// Box (cube) filters of radius r cells: dilation sets a cell when any cell within ±r on every axis is set,
// erosion keeps it when all are (cells outside the grid count as empty).
void dilate(Grid& grid, int r);
void erode(Grid& grid, int r);

// Removes the voxel configurations whose boundary is not a 2-manifold (two cells meeting only along an
// edge or only at a corner, solid or empty) by filling them; returns how many cells were filled.
std::size_t makeManifold(Grid& grid);

// The boundary of the solid cells as a closed, outward-oriented triangle mesh: the voxel faces of each
// grid plane and orientation are merged into polygons whose vertices are only the surface's corners, then
// triangulated (CDT). Positions in world coordinates; normals set; no attributes.
NodeMesh extractSurface(const Grid& grid);

} // namespace citylod::voxel
