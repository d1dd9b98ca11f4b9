// Checks and measures for generalized meshes (issue 6): closed / consistently oriented topology, volume,
// volume IoU between two solids, the main axes of a building, and the flat per-class colours generalized
// meshes are drawn with.

#include "citylod/preprocess/Generalize.h"

#include "generalize/VoxelGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

namespace citylod {

MeshCheck checkMesh(const NodeMesh& mesh) {
    // Weld by exact position: operators write bit-equal positions for shared corners.
    std::map<std::array<double, 3>, std::uint32_t> weld;
    std::vector<std::uint32_t> id(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const auto& p = mesh.positions[i];
        id[i] = weld.emplace(std::array<double, 3>{p.x, p.y, p.z}, std::uint32_t(weld.size())).first->second;
    }
    // Per undirected edge: count of uses in each direction.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> edges;
    MeshCheck check;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t v[3] = {id[mesh.indices[t]], id[mesh.indices[t + 1]], id[mesh.indices[t + 2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
            ++check.degenerateTriangles;
            continue;
        }
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = v[e], b = v[(e + 1) % 3];
            auto& uses = edges[{std::min(a, b), std::max(a, b)}];
            (a < b ? uses.first : uses.second) += 1;
        }
    }
    for (const auto& [edge, uses] : edges) {
        const int total = uses.first + uses.second;
        if (total == 1) ++check.boundaryEdges;
        else if (total > 2) ++check.nonManifoldEdges;
        else if (uses.first != 1) ++check.inconsistentEdges;
    }
    return check;
}

double signedVolume(const NodeMesh& mesh) {
    if (mesh.positions.empty()) return 0.0;
    const glm::dvec3 ref = mesh.positions[0];  // relative coordinates keep precision far from the origin
    double v = 0.0;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::dvec3 a = mesh.positions[mesh.indices[t]] - ref;
        const glm::dvec3 b = mesh.positions[mesh.indices[t + 1]] - ref;
        const glm::dvec3 c = mesh.positions[mesh.indices[t + 2]] - ref;
        v += glm::dot(a, glm::cross(b, c));
    }
    return v / 6.0;
}

Result<double> volumeIoU(const NodeMesh& a, const NodeMesh& b, double step) {
    if (!(step > 0.0)) return makeError(ErrorCode::InvalidInput, "volumeIoU: grid step must be positive");
    if (a.empty() && b.empty()) return 1.0;
    Box3 box = a.bounds();
    const Box3 bb = b.bounds();
    if (a.empty()) box = bb;
    else if (!b.empty()) {
        box.min = glm::min(box.min, bb.min);
        box.max = glm::max(box.max, bb.max);
    }
    voxel::GridFrame frame;
    frame.step = step;
    const glm::dvec3 size = (box.max - box.min) / step + 2.0;
    if (size.x * size.y * size.z > 2e8) return makeError(ErrorCode::InvalidInput, "volumeIoU: grid step too small for the meshes' extent");
    voxel::Grid ga = voxel::makeGrid(frame, box.min, box.max, 1);
    voxel::Grid gb = ga;
    voxel::rasterize(a, ga);
    voxel::rasterize(b, gb);
    std::size_t both = 0, either = 0;
    for (std::size_t i = 0; i < ga.cells.size(); ++i) {
        both += ga.cells[i] & gb.cells[i];
        either += ga.cells[i] | gb.cells[i];
    }
    return either == 0 ? 1.0 : double(both) / double(either);
}

double mainAxisAngle(const NodeMesh& mesh) {
    // Azimuths of wall normals modulo 90° (walls of a rectangular building give one peak): a 90-bin
    // area-weighted histogram, then the weighted circular mean of 4φ over the peak's ±3 bins.
    constexpr int kBins = 90;
    std::array<double, kBins> hist{};
    std::vector<std::pair<double, double>> samples;  // (azimuth mod 90° in radians, weight)
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::dvec3 a = mesh.positions[mesh.indices[t]];
        const glm::dvec3 n = glm::cross(mesh.positions[mesh.indices[t + 1]] - a, mesh.positions[mesh.indices[t + 2]] - a);
        const double area = 0.5 * glm::length(n);
        const double horizontal = std::hypot(n.x, n.y);
        if (!(area > 0.0) || horizontal < 0.9 * 2.0 * area) continue;  // not a (near) vertical wall
        double phi = std::fmod(std::atan2(n.y, n.x) + 4.0 * std::numbers::pi, std::numbers::pi / 2.0);
        samples.emplace_back(phi, area);
        hist[std::size_t(std::min(kBins - 1, int(phi / (std::numbers::pi / 2.0) * kBins)))] += area;
    }
    if (samples.empty()) return 0.0;
    int peak = 0;
    double best = -1.0;
    for (int i = 0; i < kBins; ++i) {
        double s = 0.0;
        for (int d = -1; d <= 1; ++d) s += hist[std::size_t((i + d + kBins) % kBins)];
        if (s > best) {
            best = s;
            peak = i;
        }
    }
    const double peakPhi = (peak + 0.5) / kBins * std::numbers::pi / 2.0;
    double sx = 0.0, sy = 0.0;
    for (const auto& [phi, w] : samples) {
        double d = phi - peakPhi;
        d -= std::round(d / (std::numbers::pi / 2.0)) * (std::numbers::pi / 2.0);
        if (std::abs(d) > 3.0 / kBins * std::numbers::pi / 2.0) continue;
        sx += w * std::cos(4.0 * phi);
        sy += w * std::sin(4.0 * phi);
    }
    double angle = std::atan2(sy, sx) / 4.0;
    if (angle < 0.0) angle += std::numbers::pi / 2.0;
    // Axis-aligned input stays exactly axis-aligned (no 1e-17 rotation noise moving walls off grid planes).
    if (angle < 1e-9 || angle > std::numbers::pi / 2.0 - 1e-9) angle = 0.0;
    return angle;
}

namespace {
glm::vec3 classColour(SemanticClass c) {
    // The palette of untextured leaves (NodeMesh.cpp), so flat-coloured leaves and generalized parents
    // match: brick-dark roofs, light walls, grey ground.
    switch (c) {
    case SemanticClass::Roof: return {0.30f, 0.12f, 0.09f};
    case SemanticClass::Ground: return {0.25f, 0.25f, 0.25f};
    case SemanticClass::Wall: return {0.62f, 0.58f, 0.52f};
    default: return {0.6f, 0.6f, 0.6f};
    }
}
int colourSlot(SemanticClass c) {
    switch (c) {
    case SemanticClass::Roof: return 0;
    case SemanticClass::Wall: return 1;
    case SemanticClass::Ground: return 2;
    default: return 3;
    }
}
} // namespace

void applyClassColours(NodeMesh& mesh) {
    const std::size_t n = mesh.positions.size();
    mesh.semantics.resize(n, SemanticClass::Wall);
    mesh.features.resize(n, 0);
    mesh.uvs.assign(n, glm::vec2(0.0f));
    mesh.normals.resize(n, glm::vec3(0.0f, 0.0f, 1.0f));
    mesh.patchTable.clear();
    std::array<int, 4> slotPatch{-1, -1, -1, -1};
    mesh.patches.assign(n, 0);
    for (std::size_t v = 0; v < n; ++v) {
        const int slot = colourSlot(mesh.semantics[v]);
        if (slotPatch[std::size_t(slot)] < 0) {
            slotPatch[std::size_t(slot)] = int(mesh.patchTable.size());
            mesh.patchTable.push_back(MeshPatch{-1, classColour(mesh.semantics[v])});
        }
        mesh.patches[v] = std::uint32_t(slotPatch[std::size_t(slot)]);
    }
}

} // namespace citylod
