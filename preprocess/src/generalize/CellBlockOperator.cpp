// The "cellblock" HLOD operator (seed 001 §21.3.1 in the tree): a node at road-cell level L is the block of
// its cell in partition L - 2 (levels 2.. are the road cells, finest first; Clustering.h), with outliers and
// landmarks appended as their own meshes, taken from the children (extractFeature) and QEM-simplified to
// the level's budget ratio. Nodes without a cell use the default operator.

#include "generalize/CellBlockOperator.h"

#include "citylod/preprocess/Simplify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace citylod::generalize {

Operator cellBlockOperator(const GeneralizeContext& context, const HlodOptions& options) {
    Operator op;
    op.name = "cellblock";
    const Operator fallback = defaultOperator(options);
    const ClusteringResult* clustering = context.clustering;
    op.apply = [clustering, fallback, options](const OperatorInput& in) -> Result<NodeMesh> {
        const int partition = in.level - 2;
        if (!clustering || partition < 0 || partition >= int(clustering->cells.levels.size()) || in.buildings.empty())
            return fallback.apply(in);
        const RoadCellPartition& cells = clustering->cells.levels[std::size_t(partition)];
        // Facts by building index (facts are in building order, but do not rely on it).
        std::map<int, std::size_t> factOf;
        for (std::size_t i = 0; i < clustering->facts.size(); ++i) factOf[clustering->facts[i].building] = i;
        std::map<int, int> votes;
        for (int b : in.buildings) {
            auto it = factOf.find(b);
            if (it != factOf.end() && it->second < cells.cellOfBuilding.size()) ++votes[cells.cellOfBuilding[it->second]];
        }
        int cell = -1, best = 0;
        for (const auto& [c, n] : votes)
            if (n > best) best = n, cell = c;
        if (cell <= 0 || cell >= int(cells.cells.size()) || cells.cells[std::size_t(cell)].unbounded) return fallback.apply(in);

        std::vector<CellBlockBuilding> members;
        glm::dvec2 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
        for (int b : in.buildings) {
            auto it = factOf.find(b);
            if (it == factOf.end()) continue;
            const BuildingFacts& f = clustering->facts[it->second];
            CellBlockBuilding m;
            m.building = b;
            m.footprintArea = f.footprintArea;
            m.groundZ = f.groundZ;
            m.height = f.height;
            m.landmark = std::size_t(b) < clustering->landmark.size() && clustering->landmark[std::size_t(b)];
            members.push_back(m);
            for (const auto& part : f.footprint)
                for (const auto& p : part.outer) {
                    lo = glm::min(lo, p);
                    hi = glm::max(hi, p);
                }
        }
        CellBlockOptions co;
        // A node holding only some of its cell's buildings (k-d split of a large fan-out) covers their box.
        if (in.buildings.size() < cells.cells[std::size_t(cell)].buildings.size()) {
            co.clip = true;
            co.clipMin = lo - glm::dvec2(1.0);
            co.clipMax = hi + glm::dvec2(1.0);
        }
        auto block = cellBlock(cells.cells[std::size_t(cell)].boundary, in.model ? std::span<const Road>(in.model->roads) : std::span<const Road>(), members, co);
        if (!block) return block.error();
        NodeMesh mesh = std::move(block->block);
        if (!mesh.empty() && !members.empty()) std::fill(mesh.features.begin(), mesh.features.end(), std::uint32_t(members.front().building));
        for (int b : block->apart) {
            NodeMesh own;
            for (const NodeMesh* c : in.children)
                if (c) own.append(extractFeature(*c, std::uint32_t(b)));
            if (own.empty()) continue;
            SimplifyOptions so;
            so.targetTriangles = std::size_t(std::ceil(options.budgetRatio * double(own.triangleCount())));
            so.maxRelativeError = options.maxSimplifyError;
            so.lockBorders = options.lockBorders;
            mesh.append(own.triangleCount() > so.targetTriangles ? simplifyMesh(own, so).mesh : own);
        }
        optimizeForRendering(mesh);
        return mesh;
    };
    return op;
}

} // namespace citylod::generalize
