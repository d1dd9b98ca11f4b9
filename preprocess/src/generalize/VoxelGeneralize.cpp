// Voxel generalization (Glander & Döllner, seed 001 §21.3.3): voxelize the buildings, close and open the
// voxel set by a cube (aggregation, removal of small parts), blur with a Gaussian (rounded, simplified
// shapes), extract the iso-surface at 0.5, then simplify.
//
// Iso-surface: marching tetrahedra on the Kuhn (Freudenthal) split of every cube of eight samples into six
// tetrahedra, instead of the paper's marching-cubes table. The split is the same on both sides of every
// cube face, so neighbouring cubes agree on every edge crossing and there are no ambiguous cases: the
// surface is closed and manifold by construction when no sample equals the iso value (samples equal to it
// count as inside) and the grid's outer layer is empty. Edge crossings are shared through a map keyed by
// the edge's two sample indices, so equal corners are bit-equal.

#include "citylod/preprocess/Generalize.h"

#include "generalize/Attributes.h"
#include "generalize/FeatureGroups.h"
#include "generalize/VoxelGrid.h"

#include <cmath>
#include <limits>
#include <unordered_map>

namespace citylod {
namespace {

// Separable Gaussian blur of a float field (cells outside count as 0), radius ceil(3σ).
void gaussianBlur(std::vector<float>& field, int nx, int ny, int nz, double sigma) {
    if (!(sigma > 0.0)) return;
    const int radius = int(std::ceil(3.0 * sigma));
    std::vector<float> kernel(std::size_t(2 * radius + 1));
    double sum = 0.0;
    for (int i = -radius; i <= radius; ++i) sum += kernel[std::size_t(i + radius)] = float(std::exp(-0.5 * i * i / (sigma * sigma)));
    for (auto& k : kernel) k = float(k / sum);
    const int dims[3] = {nx, ny, nz};
    const std::size_t strides[3] = {1, std::size_t(nx), std::size_t(nx) * std::size_t(ny)};
    std::vector<float> in;
    for (int axis = 0; axis < 3; ++axis) {
        in = field;
        const int n = dims[axis];
        const std::size_t stride = strides[axis];
        for (std::size_t base = 0; base < field.size(); ++base) {
            // `base` is the cell; its coordinate along the axis:
            const int c = int((base / stride) % std::size_t(n));
            float acc = 0.0f;
            for (int d = -radius; d <= radius; ++d) {
                const int q = c + d;
                if (q < 0 || q >= n) continue;
                acc += kernel[std::size_t(d + radius)] * in[base + std::size_t(q - c) * stride];
            }
            field[base] = acc;
        }
    }
}

Result<NodeMesh> voxelOnOneGrid(const NodeMesh& mesh, const VoxelGeneralizeOptions& options) {
    voxel::GridFrame frame;
    frame.angle = mainAxisAngle(mesh);
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (const auto& p : mesh.positions) {
        const glm::dvec3 f = frame.toFrame(p);
        lo = glm::min(lo, f);
        hi = glm::max(hi, f);
    }
    double step = options.gridStep > 0.0 ? options.gridStep : options.t / 4.0;
    const int blurPad = int(std::ceil(3.0 * options.sigma)) + 2;
    int r = 1, pad = 1;
    for (int attempt = 0;; ++attempt) {
        r = std::max(1, int(std::lround(options.t / (2.0 * step))));
        pad = r + blurPad;
        const glm::dvec3 n = (hi - lo) / step + double(2 * pad);
        if (n.x * n.y * n.z <= double(options.maxCells)) break;
        if (attempt > 100) return makeError(ErrorCode::InvalidInput, "voxel generalization: mesh too large for the cell budget");
        step *= 1.25;
    }
    frame.step = step;
    voxel::Grid grid = voxel::makeGrid(frame, lo, hi, pad);
    voxel::rasterize(mesh, grid);
    voxel::dilate(grid, r);  // closing: aggregate what lies closer than t
    voxel::erode(grid, r);
    voxel::erode(grid, r);   // opening: drop what is thinner than t
    voxel::dilate(grid, r);
    std::vector<float> field(grid.cells.begin(), grid.cells.end());
    gaussianBlur(field, grid.nx, grid.ny, grid.nz, options.sigma);

    // Samples at cell centres; cube (i, j, k) spans samples i..i+1 etc.
    const auto sampleIndex = [&](int i, int j, int k) { return grid.index(i, j, k); };
    const auto samplePoint = [&](std::size_t s) {
        const int i = int(s % std::size_t(grid.nx));
        const int j = int((s / std::size_t(grid.nx)) % std::size_t(grid.ny));
        const int k = int(s / (std::size_t(grid.nx) * std::size_t(grid.ny)));
        return grid.frame.origin + (glm::dvec3(i, j, k) + 0.5) * step;  // frame coordinates
    };
    // Just above 0.5, so a sample the blur leaves at exactly 0.5 (symmetric shapes) is not on the surface,
    // which would give zero-length crossings and degenerate triangles.
    constexpr float kIso = 0.5f + 1.0e-4f;
    NodeMesh out;
    std::unordered_map<std::uint64_t, std::uint32_t> crossing;
    const auto edgeVertex = [&](std::size_t a, std::size_t b) {
        if (a > b) std::swap(a, b);
        const std::uint64_t key = std::uint64_t(a) * std::uint64_t(grid.cells.size()) + std::uint64_t(b);
        auto [it, added] = crossing.try_emplace(key, std::uint32_t(out.positions.size()));
        if (added) {
            const double fa = field[a], fb = field[b];
            const double u = (kIso - fa) / (fb - fa);
            const glm::dvec3 pa = samplePoint(a), pb = samplePoint(b);
            out.positions.push_back(grid.frame.toWorld(pa + (pb - pa) * u));
        }
        return it->second;
    };
    const auto inside = [&](std::size_t s) { return field[s] >= kIso; };
    // Kuhn split: the six monotone paths 000 -> 111 through the axes in every order.
    constexpr int kOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k + 1 < grid.nz; ++k)
        for (int j = 0; j + 1 < grid.ny; ++j)
            for (int i = 0; i + 1 < grid.nx; ++i) {
                std::size_t corner[8];
                int insideCount = 0;
                for (int c = 0; c < 8; ++c) {
                    corner[c] = sampleIndex(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                    insideCount += inside(corner[c]);
                }
                if (insideCount == 0 || insideCount == 8) continue;
                for (const auto& order : kOrders) {
                    std::size_t tet[4];
                    int bits = 0;
                    tet[0] = corner[0];
                    for (int s = 0; s < 3; ++s) {
                        bits |= 1 << order[s];
                        tet[s + 1] = corner[bits];
                    }
                    std::size_t in[4], outs[4];
                    int ni = 0, no = 0;
                    for (std::size_t v : tet) (inside(v) ? in[ni++] : outs[no++]) = v;
                    if (ni == 0 || no == 0) continue;
                    std::vector<std::uint32_t> poly;
                    if (ni == 1) poly = {edgeVertex(in[0], outs[0]), edgeVertex(in[0], outs[1]), edgeVertex(in[0], outs[2])};
                    else if (no == 1) poly = {edgeVertex(in[0], outs[0]), edgeVertex(in[1], outs[0]), edgeVertex(in[2], outs[0])};
                    else poly = {edgeVertex(in[0], outs[0]), edgeVertex(in[0], outs[1]), edgeVertex(in[1], outs[1]), edgeVertex(in[1], outs[0])};
                    // Orient every triangle from the inside samples towards the outside ones.
                    glm::dvec3 ci(0.0), co(0.0);
                    for (int q = 0; q < ni; ++q) ci += samplePoint(in[q]);
                    for (int q = 0; q < no; ++q) co += samplePoint(outs[q]);
                    const glm::dvec3 outward = grid.frame.toWorld(co / double(no)) - grid.frame.toWorld(ci / double(ni));
                    for (std::size_t q = 1; q + 1 < poly.size(); ++q) {
                        std::uint32_t a = poly[0], b = poly[q], c = poly[q + 1];
                        const glm::dvec3 n = glm::cross(out.positions[b] - out.positions[a], out.positions[c] - out.positions[a]);
                        if (glm::dot(n, outward) < 0.0) std::swap(b, c);
                        out.indices.insert(out.indices.end(), {a, b, c});
                    }
                }
            }
    // Flat normals would need split vertices; this surface is smooth, so per-vertex area-weighted normals.
    std::vector<glm::dvec3> normals(out.positions.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t + 2 < out.indices.size(); t += 3) {
        const glm::dvec3 n = glm::cross(out.positions[out.indices[t + 1]] - out.positions[out.indices[t]],
                                        out.positions[out.indices[t + 2]] - out.positions[out.indices[t]]);
        for (int c = 0; c < 3; ++c) normals[out.indices[t + std::size_t(c)]] += n;
    }
    out.normals.resize(out.positions.size());
    for (std::size_t v = 0; v < normals.size(); ++v) {
        const double len = glm::length(normals[v]);
        out.normals[v] = len > 0.0 ? glm::vec3(normals[v] / len) : glm::vec3(0, 0, 1);
    }
    generalize::transferAttributes(mesh, out);
    return out;
}

} // namespace

Result<NodeMesh> voxelGeneralize(const NodeMesh& mesh, const VoxelGeneralizeOptions& options) {
    if (!(options.t > 0.0) || !(options.gridStep >= 0.0) || !(options.sigma >= 0.0) || !std::isfinite(options.t))
        return makeError(ErrorCode::InvalidInput, "voxel generalization: t must be positive, grid step and sigma >= 0");
    if (mesh.empty()) return NodeMesh{};
    // Groups that neither the closing (t/2) nor the blur (3σ cells) can connect get their own grids.
    const double step = options.gridStep > 0.0 ? options.gridStep : options.t / 4.0;
    const std::vector<NodeMesh> parts = generalize::splitByFeatureGroups(mesh, options.t / 2.0 + 3.0 * options.sigma * step);
    if (parts.size() <= 1) return voxelOnOneGrid(mesh, options);
    NodeMesh out;
    for (const NodeMesh& part : parts) {
        auto r = voxelOnOneGrid(part, options);
        if (!r) return r.error();
        out.append(*r);
    }
    applyClassColours(out);
    return out;
}

} // namespace citylod
