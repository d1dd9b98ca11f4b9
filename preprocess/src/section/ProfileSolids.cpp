// Volumetric features for profiling (seed 004 §3.2: semantic analysis extracts atomistic volumetric
// features, here one solid per building body, room, wall element or piece of furniture), from a city
// model's volumes or from a triangle scene's connected components.
#include "../hlod/PositionHash.h"
#include "citylod/preprocess/SectionProfile.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace citylod {

namespace {

SemanticClass classOfVolume(VolumeKind k) {
    switch (k) {
    case VolumeKind::Room: return SemanticClass::Room;
    case VolumeKind::Installation: return SemanticClass::Installation;
    default: return SemanticClass::Wall;
    }
}

int depthOfVolume(VolumeKind k) {
    switch (k) {
    case VolumeKind::Installation: return 2;
    case VolumeKind::Room:
    case VolumeKind::Wall:
    case VolumeKind::Slab: return 1;
    default: return 0;
    }
}

void appendSurface(SectionSolid& solid, const Surface& s) {
    const auto base = std::uint32_t(solid.positions.size());
    std::uint32_t count = 0;
    for (const auto& ring : s.rings)
        for (const auto& p : ring) {
            solid.positions.push_back(p);
            ++count;
        }
    for (const auto& t : s.triangles)
        if (t[0] < count && t[1] < count && t[2] < count) solid.triangles.push_back({base + t[0], base + t[1], base + t[2]});
}

// The same cap class rule as the runtime (Section.h capClass) for a back face: room surfaces bound rooms.
SemanticClass backFaceClass(SemanticClass s) {
    switch (s) {
    case SemanticClass::InteriorWall:
    case SemanticClass::Floor:
    case SemanticClass::Ceiling:
    case SemanticClass::Door:
    case SemanticClass::Room: return SemanticClass::Room;
    case SemanticClass::Installation: return SemanticClass::Installation;
    case SemanticClass::Terrain: return SemanticClass::Terrain;
    default: return SemanticClass::Wall;
    }
}

using Key3 = hlod::GridKey;
using Key3Hash = hlod::GridKeyHash;

std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

} // namespace

int sectionFeatureOf(const Building& b, const Surface& s) {
    const bool ownVolume = s.volume >= 0 && std::size_t(s.volume) < b.volumes.size() &&
                           depthOfVolume(b.volumes[std::size_t(s.volume)].kind) > 0;
    return ownVolume ? s.volume : -1;
}

std::vector<SectionSolid> sectionSolids(const CityModel& model) {
    std::vector<SectionSolid> out;
    for (const Building& b : model.buildings) {
        SectionSolid body;
        body.id = b.id;
        body.building = b.id;
        body.cls = SemanticClass::Wall;
        std::vector<SectionSolid> volumes(b.volumes.size());
        for (std::size_t v = 0; v < b.volumes.size(); ++v) {
            volumes[v].id = b.volumes[v].id;
            volumes[v].building = b.id;
            volumes[v].cls = classOfVolume(b.volumes[v].kind);
            volumes[v].depth = depthOfVolume(b.volumes[v].kind);
        }
        for (const Surface& s : b.surfaces) {
            const int f = sectionFeatureOf(b, s);
            appendSurface(f >= 0 ? volumes[std::size_t(f)] : body, s);
        }
        if (!body.triangles.empty()) out.push_back(std::move(body));
        for (auto& v : volumes)
            if (!v.triangles.empty()) out.push_back(std::move(v));
    }
    return out;
}

std::vector<SectionSolid> sectionSolids(const Scene& scene, double weldGrid) {
    // Weld all vertices (world positions) and union the vertices of each triangle within its feature.
    struct Vertex {
        glm::dvec3 p;
        std::uint32_t feature;
        SemanticClass back;
    };
    std::vector<Vertex> verts;
    std::vector<std::array<std::uint32_t, 3>> tris;
    std::unordered_map<Key3, std::uint32_t, Key3Hash> weld;  // per (position) -> welded id; features split below
    std::vector<std::uint32_t> weldedId;
    for (std::size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const MeshPrimitive& prim = scene.primitives[pi];
        const auto base = std::uint32_t(verts.size());
        for (std::size_t v = 0; v < prim.positions.size(); ++v) {
            const glm::dvec3 w = prim.origin + glm::dvec3(prim.positions[v]);
            const std::uint32_t f = prim.featureIds.size() == prim.positions.size() ? prim.featureIds[v]
                                                                                     : 0x80000000u + std::uint32_t(pi);
            const SemanticClass s =
                prim.semantics.size() == prim.positions.size() ? SemanticClass(prim.semantics[v]) : SemanticClass::Wall;
            verts.push_back({w, f, backFaceClass(s)});
            const Key3 k{std::llround(w.x / weldGrid), std::llround(w.y / weldGrid), std::llround(w.z / weldGrid)};
            weldedId.push_back(weld.emplace(k, std::uint32_t(weld.size())).first->second);
        }
        for (std::size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
            const std::uint32_t a = prim.indices[t], b = prim.indices[t + 1], c = prim.indices[t + 2];
            if (a >= prim.positions.size() || b >= prim.positions.size() || c >= prim.positions.size()) continue;
            tris.push_back({base + a, base + b, base + c});
        }
    }
    // Components: vertices joined by triangles, and vertices at one welded position within one feature.
    std::vector<std::uint32_t> parent(verts.size());
    std::iota(parent.begin(), parent.end(), 0u);
    const auto unite = [&](std::uint32_t a, std::uint32_t b) {
        a = findRoot(parent, a), b = findRoot(parent, b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    };
    for (const auto& t : tris) unite(t[0], t[1]), unite(t[1], t[2]);
    std::unordered_map<std::uint64_t, std::uint32_t> firstAt;  // (feature, welded id) -> vertex
    for (std::uint32_t v = 0; v < verts.size(); ++v) {
        const std::uint64_t key = std::uint64_t(verts[v].feature) << 32 | weldedId[v];
        auto [it, fresh] = firstAt.emplace(key, v);
        if (!fresh) unite(it->second, v);
    }
    std::unordered_map<std::uint32_t, std::size_t> solidOf;
    std::vector<SectionSolid> out;
    std::vector<std::array<std::size_t, 4>> votes;  // per solid: Wall, Room, Installation, Terrain
    std::vector<Box3> boxes;
    std::vector<std::uint32_t> features;
    std::vector<std::unordered_map<std::uint32_t, std::uint32_t>> local;
    for (const auto& t : tris) {
        const std::uint32_t root = findRoot(parent, t[0]);
        auto [it, fresh] = solidOf.emplace(root, out.size());
        if (fresh) {
            out.emplace_back();
            votes.push_back({0, 0, 0, 0});
            boxes.emplace_back();
            features.push_back(verts[t[0]].feature);
            local.emplace_back();
        }
        const std::size_t s = it->second;
        std::array<std::uint32_t, 3> lt{};
        for (int k = 0; k < 3; ++k) {
            auto [lit, lfresh] = local[s].emplace(t[std::size_t(k)], std::uint32_t(out[s].positions.size()));
            if (lfresh) {
                out[s].positions.push_back(verts[t[std::size_t(k)]].p);
                boxes[s].extend(verts[t[std::size_t(k)]].p);
            }
            lt[std::size_t(k)] = lit->second;
        }
        out[s].triangles.push_back(lt);
        const SemanticClass c = verts[t[0]].back;
        ++votes[s][c == SemanticClass::Room ? 1 : c == SemanticClass::Installation ? 2 : c == SemanticClass::Terrain ? 3 : 0];
    }
    std::unordered_map<std::uint32_t, int> partCount;
    for (std::size_t s = 0; s < out.size(); ++s) {
        const auto& vt = votes[s];
        const std::size_t best = std::size_t(std::max_element(vt.begin(), vt.end()) - vt.begin());
        static constexpr SemanticClass kClasses[4] = {SemanticClass::Wall, SemanticClass::Room,
                                                      SemanticClass::Installation, SemanticClass::Terrain};
        out[s].cls = kClasses[best];
        const std::uint32_t f = features[s];
        const std::string feature = f >= 0x80000000u ? "primitive " + std::to_string(f - 0x80000000u)
                                                     : "feature " + std::to_string(f);
        out[s].building = feature;
        out[s].id = feature + " part " + std::to_string(partCount[f]++);
        for (std::size_t o = 0; o < out.size(); ++o) {
            if (o == s || features[o] != f) continue;
            const Box3 &in = boxes[s], &around = boxes[o];
            if (glm::all(glm::greaterThanEqual(in.min, around.min)) && glm::all(glm::lessThanEqual(in.max, around.max)) &&
                (in.min != around.min || in.max != around.max))
                ++out[s].depth;
        }
    }
    return out;
}

} // namespace citylod
