// Semantic relationships and merging (Zhao et al., seed 000 §4.2–4.4), on voxels:
//   §4.2  connectivity graph: an edge between two components of one material when B meets A ⊕ E(t)
//         (masonry: parts laid next to each other with joints narrower than t) or A • E(t) (mortise and
//         tenon: B sits in a groove or hole of A narrower than t); never across materials
//   §4.3  merging: each connected group is united; the masonry joints are bridged by dilation and the
//         growth removed again by erosion, i.e. the group's union is closed by E(t)
//   §4.4  semantic update: the merged part is named by the lowest common ancestor of its members' classes
// Simplifications, stated: one shared main-axes grid of step t/8 instead of Minkowski sums and Booleans
// (the fast morphology backend's accuracy, ±step), and "meets" means sharing at least one voxel.

#include "citylod/preprocess/Generalize.h"

#include "citylod/core/FileIo.h"
#include "generalize/Attributes.h"
#include "generalize/VoxelGrid.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace citylod {

std::string Taxonomy::lowestCommonAncestor(const std::vector<std::string>& names) const {
    if (names.empty()) return {};
    const auto chain = [&](const std::string& n) {
        std::vector<std::string> c{n};
        for (auto it = parent.find(n); it != parent.end() && c.size() < 1000; it = parent.find(it->second)) c.push_back(it->second);
        return c;
    };
    // Walk the first name's chain upwards; the first class every other chain contains is the LCA.
    std::vector<std::set<std::string>> others;
    for (std::size_t i = 1; i < names.size(); ++i) {
        const auto c = chain(names[i]);
        others.emplace_back(c.begin(), c.end());
    }
    for (const auto& candidate : chain(names[0])) {
        bool everywhere = true;
        for (const auto& o : others) everywhere = everywhere && o.count(candidate);
        if (everywhere) return candidate;
    }
    return {};
}

Result<Taxonomy> parseTaxonomy(const std::string& text, const std::string& sourceName) {
    const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_discarded()) return makeError(ErrorCode::InvalidInput, sourceName + ": not valid JSON");
    if (!doc.is_object() || !doc.contains("parents") || !doc["parents"].is_object())
        return makeError(ErrorCode::InvalidInput, sourceName + ": /parents must be an object of class -> parent class");
    Taxonomy t;
    for (const auto& [child, parent] : doc["parents"].items()) {
        if (!parent.is_string() || parent.get<std::string>().empty())
            return makeError(ErrorCode::InvalidInput, sourceName + ": /parents/" + child + " must be a non-empty string");
        t.parent[child] = parent.get<std::string>();
    }
    for (const auto& [child, parentName] : t.parent) {
        std::set<std::string> seen{child};
        for (auto it = t.parent.find(parentName); it != t.parent.end(); it = t.parent.find(it->second))
            if (!seen.insert(it->first).second)
                return makeError(ErrorCode::InvalidInput, sourceName + ": /parents/" + child + ": the parent chain has a cycle");
    }
    return t;
}

Result<Taxonomy> readTaxonomy(const std::filesystem::path& file) {
    auto bytes = readFileBytes(file);
    if (!bytes) return bytes.error();
    return parseTaxonomy(std::string(bytes->begin(), bytes->end()), file.string());
}

Result<std::vector<MergedComponent>> semanticMerge(const std::vector<SemanticComponent>& components, const Taxonomy& taxonomy,
                                                   const SemanticMergeOptions& options) {
    if (!(options.t > 0.0)) return makeError(ErrorCode::InvalidInput, "semantic merge: t must be positive");
    std::vector<MergedComponent> out;
    if (components.empty()) return out;
    NodeMesh all;
    for (const auto& c : components) all.append(c.mesh);
    if (all.empty()) return makeError(ErrorCode::InvalidInput, "semantic merge: every component is empty");
    voxel::GridFrame frame;
    frame.angle = mainAxisAngle(all);
    frame.step = options.gridStep > 0.0 ? options.gridStep : options.t / 8.0;
    // E(t) reaches t/2 on every side: 4 cells at the default step t/8, at least one on a coarser grid.
    const int r = std::max(1, int(std::lround(options.t / (2.0 * frame.step))));
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (const auto& p : all.positions) {
        lo = glm::min(lo, frame.toFrame(p));
        hi = glm::max(hi, frame.toFrame(p));
    }
    const glm::dvec3 n = (hi - lo) / frame.step + double(2 * (2 * r + 1));
    if (n.x * n.y * n.z * double(components.size()) > double(options.maxCells))
        return makeError(ErrorCode::InvalidInput, "semantic merge: the components' grid would exceed the cell budget (t too small for their extent)");
    const voxel::Grid empty = voxel::makeGrid(frame, lo, hi, 2 * r + 1);
    std::vector<voxel::Grid> solid(components.size(), empty);
    for (std::size_t i = 0; i < components.size(); ++i) voxel::rasterize(components[i].mesh, solid[i]);

    // §4.2: the connectivity graph.
    std::vector<std::size_t> parent(components.size());
    for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    const auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    const auto meets = [](const voxel::Grid& a, const voxel::Grid& b) {
        for (std::size_t c = 0; c < a.cells.size(); ++c)
            if (a.cells[c] & b.cells[c]) return true;
        return false;
    };
    for (std::size_t a = 0; a < components.size(); ++a) {
        // Masonry: both parts dilated by E(t) overlap, i.e. B meets A ⊕ E(2t): joints narrower than t.
        voxel::Grid reach = solid[a];
        voxel::dilate(reach, 2 * r);
        // Mortise and tenon: B meets the closing of A (it sits in a groove or hole of A narrower than t).
        voxel::Grid closed = solid[a];
        voxel::dilate(closed, r);
        voxel::erode(closed, r);
        for (std::size_t b = 0; b < components.size(); ++b) {
            if (a == b || components[a].material != components[b].material || find(a) == find(b)) continue;
            if (meets(reach, solid[b]) || meets(closed, solid[b])) parent[find(a)] = find(b);
        }
    }
    // §4.3/4.4: unite each group (closing of the union), name it.
    std::map<std::size_t, std::vector<int>> groups;
    for (std::size_t i = 0; i < components.size(); ++i) groups[find(i)].push_back(int(i));
    for (const auto& [root, members] : groups) {
        voxel::Grid united = empty;
        NodeMesh source;
        std::vector<std::string> names;
        for (int m : members) {
            for (std::size_t c = 0; c < united.cells.size(); ++c) united.cells[c] |= solid[std::size_t(m)].cells[c];
            source.append(components[std::size_t(m)].mesh);
            names.push_back(components[std::size_t(m)].semantic);
        }
        if (members.size() > 1 || options.closeSingles) {
            voxel::dilate(united, r);
            voxel::erode(united, r);
        }
        voxel::makeManifold(united);
        MergedComponent mc;
        mc.mesh = voxel::extractSurface(united);
        generalize::transferAttributes(source, mc.mesh);
        mc.mesh.compact();
        mc.members = members;
        mc.semantic = taxonomy.lowestCommonAncestor(names);
        mc.material = components[std::size_t(members.front())].material;
        out.push_back(std::move(mc));
    }
    return out;
}

} // namespace citylod
