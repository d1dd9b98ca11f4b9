// Closing open volumetric features with virtual edges and virtual surfaces: seed 004 (Zhao et al., "A
// semantics-constrained profiling approach to complex 3D city models") §2.1.2-2.1.3 and §3.3. The
// paper's edge index and cited-count check become welded directed edges without a reverse twin; the
// closed contours of those edges are the borders of the virtual (closure) surfaces. Steps: CloseVolumes.h.
#include "../hlod/PositionHash.h"
#include "citylod/preprocess/CloseVolumes.h"

#include "citylod/preprocess/SectionProfile.h"
#include "citylod/preprocess/Triangulate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace citylod {

namespace {

using Key3 = hlod::GridKey;
using Key3Hash = hlod::GridKeyHash;

using Edge = std::pair<std::uint32_t, std::uint32_t>;

// Directed edges without a reverse twin, with multiplicity (an edge used twice one way and once back
// leaves one).
std::vector<Edge> boundaryEdges(const std::map<Edge, int>& directed) {
    std::vector<Edge> out;
    for (const auto& [e, n] : directed) {
        const auto back = directed.find({e.second, e.first});
        const int excess = n - (back == directed.end() ? 0 : back->second);
        for (int k = 0; k < excess; ++k) out.push_back(e);
    }
    return out;
}

struct Feature {
    std::vector<std::size_t> surfaces;
};

} // namespace

CloseReport closeOpenVolumes(CityModel& model, const CloseOptions& o) {
    CloseReport report;
    for (std::size_t bi = 0; bi < model.buildings.size(); ++bi) {
        Building& b = model.buildings[bi];
        std::map<int, Feature> features;
        for (std::size_t si = 0; si < b.surfaces.size(); ++si)
            if (!b.surfaces[si].triangles.empty()) features[sectionFeatureOf(b, b.surfaces[si])].surfaces.push_back(si);
        std::vector<Surface> added;
        for (const auto& [featureIndex, feature] : features) {
            ++report.featuresChecked;
            // Step 1 (paper): index the feature's edges on welded vertices.
            std::unordered_map<Key3, std::uint32_t, Key3Hash> weld;
            std::vector<glm::dvec3> pos;
            std::map<Edge, int> directed;
            for (std::size_t si : feature.surfaces) {
                const Surface& s = b.surfaces[si];
                std::vector<std::uint32_t> id;
                for (const auto& ring : s.rings)
                    for (const auto& p : ring) {
                        const Key3 k{std::llround(p.x / o.weldGrid), std::llround(p.y / o.weldGrid),
                                     std::llround(p.z / o.weldGrid)};
                        auto [it, fresh] = weld.emplace(k, std::uint32_t(pos.size()));
                        if (fresh) pos.push_back(p);
                        id.push_back(it->second);
                    }
                for (const auto& t : s.triangles) {
                    if (t[0] >= id.size() || t[1] >= id.size() || t[2] >= id.size()) continue;
                    for (int e = 0; e < 3; ++e) {
                        const std::uint32_t a = id[t[std::size_t(e)]], c = id[t[std::size_t((e + 1) % 3)]];
                        if (a != c) ++directed[{a, c}];
                    }
                }
            }
            // Steps 2-3: edges cited once (no twin) mean the feature is open.
            std::vector<Edge> boundary = boundaryEdges(directed);
            if (boundary.empty()) continue;
            ++report.featuresOpen;
            // Virtual edges: split boundary edges at boundary vertices lying on them, then cancel twins.
            std::vector<std::uint32_t> boundaryVertices;
            for (const Edge& e : boundary) boundaryVertices.push_back(e.first), boundaryVertices.push_back(e.second);
            std::sort(boundaryVertices.begin(), boundaryVertices.end());
            boundaryVertices.erase(std::unique(boundaryVertices.begin(), boundaryVertices.end()), boundaryVertices.end());
            std::map<Edge, int> split;
            for (const Edge& e : boundary) {
                const glm::dvec3 a = pos[e.first], d = pos[e.second] - a;
                const double len2 = glm::dot(d, d);
                std::vector<std::pair<double, std::uint32_t>> inner;
                for (std::uint32_t v : boundaryVertices) {
                    if (v == e.first || v == e.second || len2 <= 0.0) continue;
                    const double t = glm::dot(pos[v] - a, d) / len2;
                    if (t <= 1e-9 || t >= 1.0 - 1e-9) continue;
                    if (glm::length(a + t * d - pos[v]) <= o.collinearTolerance) inner.push_back({t, v});
                }
                std::sort(inner.begin(), inner.end());
                report.virtualEdges += inner.size();
                std::uint32_t from = e.first;
                for (const auto& [t, v] : inner) ++split[{from, v}], from = v;
                ++split[{from, e.second}];
            }
            boundary = boundaryEdges(split);
            // Step 4: chain into closed contours; each planar one becomes a virtual (closure) surface.
            std::multimap<std::uint32_t, std::size_t> outgoing;
            for (std::size_t i = 0; i < boundary.size(); ++i) outgoing.emplace(boundary[i].first, i);
            std::vector<char> used(boundary.size(), 0);
            bool allClosed = true;
            for (std::size_t start = 0; start < boundary.size(); ++start) {
                if (used[start]) continue;
                std::vector<std::uint32_t> contour{boundary[start].first};
                used[start] = 1;
                std::uint32_t at = boundary[start].second;
                bool closed = false;
                while (true) {
                    if (at == contour.front()) {
                        closed = true;
                        break;
                    }
                    contour.push_back(at);
                    std::size_t next = SIZE_MAX;
                    for (auto [it, end] = outgoing.equal_range(at); it != end; ++it)
                        if (!used[it->second]) {
                            next = it->second;
                            break;
                        }
                    if (next == SIZE_MAX) break;
                    used[next] = 1;
                    at = boundary[next].second;
                }
                if (!closed || contour.size() < 3) {
                    ++report.openContours;
                    allClosed = false;
                    continue;
                }
                // The fill runs against the contour (the contour's edges are the neighbours' edges).
                std::vector<glm::dvec3> ring;
                for (auto it = contour.rbegin(); it != contour.rend(); ++it) ring.push_back(pos[*it]);
                glm::dvec3 n(0.0), c(0.0);
                for (std::size_t i = 0; i < ring.size(); ++i) {
                    const glm::dvec3 &p = ring[i], &q = ring[(i + 1) % ring.size()];
                    n += glm::dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
                    c += p;
                }
                c /= double(ring.size());
                const double nl = glm::length(n);
                bool planar = nl > 0.0;
                if (planar) {
                    n /= nl;
                    for (const auto& p : ring) planar = planar && std::abs(glm::dot(p - c, n)) <= o.planarTolerance;
                }
                Surface fill;
                fill.rings = {ring};
                // The body's openings get ClosureSurface; a volume's get its own class (Room for a room,
                // Installation for furniture), so caps read the volume behind a virtual surface right.
                fill.semantic = SemanticClass::Closure;
                if (featureIndex >= 0) {
                    const VolumeKind k = b.volumes[std::size_t(featureIndex)].kind;
                    if (k == VolumeKind::Room) fill.semantic = SemanticClass::Room;
                    else if (k == VolumeKind::Installation) fill.semantic = SemanticClass::Installation;
                }
                fill.volume = featureIndex >= 0 ? featureIndex : -1;
                if (!planar || !triangulateSurface(fill)) {
                    ++report.openContours;
                    allClosed = false;
                    continue;
                }
                ++report.virtualSurfaces;
                added.push_back(std::move(fill));
            }
            if (allClosed) ++report.featuresClosed;
        }
        for (auto& s : added) b.surfaces.push_back(std::move(s));
    }
    return report;
}

} // namespace citylod
