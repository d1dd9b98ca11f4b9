// The "aggregate" HLOD operator: a node's buildings as footprint aggregates (aggregateFootprints), the
// closing distance set by what a pixel is worth when the node is drawn largest. Why pixels and not metres:
// nodes of one level differ a lot in size (the k-d split nodes of the top of the tree share level 4, from a
// few hundred metres to the whole district), and a gap narrower than a pixel cannot be seen wherever the
// node is drawn, so closing it changes the image least for the triangles it saves.
// Landmarks (and buildings without a footprint) stay apart, taken from the children and QEM-simplified to
// the level's budget ratio like the cell blocks' outliers; then the pixel bound applies (FeatureBudget.h).

#include "generalize/AggregateOperator.h"

#include "citylod/preprocess/FeatureBudget.h"
#include "citylod/preprocess/Simplify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace citylod::generalize {

Operator aggregateOperator(const GeneralizeContext& context, const HlodOptions& options, double pixels) {
    Operator op;
    std::ostringstream label;
    label << "aggregate:" << pixels;
    op.name = label.str();
    const ClusteringResult* clustering = context.clustering;
    // Fact index by building index, built once for all nodes.
    auto factOf = std::make_shared<std::vector<int>>();
    for (std::size_t i = 0; i < clustering->facts.size(); ++i) {
        const int b = clustering->facts[i].building;
        if (b < 0) continue;
        if (std::size_t(b) >= factOf->size()) factOf->resize(std::size_t(b) + 1, -1);
        (*factOf)[std::size_t(b)] = int(i);
    }
    // Proximity edges by building (the graph of seed 002 §3.2: gaps known, never across a road), so a node
    // finds its pairs in the degrees of its buildings rather than by a sweep: a sweep at the root's closing
    // distance (over 100 m) meets hundreds of boxes per building.
    auto edgesOf = std::make_shared<std::vector<std::vector<std::size_t>>>(factOf->size());
    for (std::size_t e = 0; e < clustering->proximity.size(); ++e) {
        const ProximityEdge& edge = clustering->proximity[e];
        if (edge.a >= 0 && std::size_t(edge.a) < edgesOf->size()) (*edgesOf)[std::size_t(edge.a)].push_back(e);
    }
    const double pixelSpan = context.tau * (1.0 + context.hysteresis);
    const bool projectTextures = context.projectTextures;
    op.apply = [clustering, factOf, edgesOf, options, pixels, pixelSpan, projectTextures](const OperatorInput& in) -> Result<NodeMesh> {
        std::vector<AggregateBuilding> members;
        members.reserve(in.buildings.size());
        glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
        std::vector<int> noFacts;
        for (int b : in.buildings) {
            const int f = b >= 0 && std::size_t(b) < factOf->size() ? (*factOf)[std::size_t(b)] : -1;
            if (f < 0) {
                noFacts.push_back(b);
                continue;
            }
            const BuildingFacts& facts = clustering->facts[std::size_t(f)];
            AggregateBuilding m;
            m.building = b;
            m.footprint = facts.footprint;
            m.groundZ = facts.groundZ;
            m.height = facts.height;
            m.landmark = std::size_t(b) < clustering->landmark.size() && clustering->landmark[std::size_t(b)];
            for (const auto& part : facts.footprint)
                for (const auto& p : part.outer) {
                    lo = glm::min(lo, glm::dvec3(p, facts.groundZ));
                    hi = glm::max(hi, glm::dvec3(p, facts.topZ));
                }
            members.push_back(std::move(m));
        }
        AggregateOptions ao;
        const double diagonal = lo.x <= hi.x ? glm::length(hi - lo) : 0.0;
        ao.distance = std::max(0.01, pixels * diagonal / pixelSpan);
        NodeMesh children;
        for (const NodeMesh* c : in.children)
            if (c) children.append(*c);
        std::unordered_map<int, std::size_t> position;
        for (std::size_t k = 0; k < members.size(); ++k) position.emplace(members[k].building, k);
        std::vector<AggregatePair> pairs;
        for (std::size_t k = 0; k < members.size(); ++k) {
            const int b = members[k].building;
            if (std::size_t(b) >= edgesOf->size()) continue;
            for (std::size_t e : (*edgesOf)[std::size_t(b)]) {
                const ProximityEdge& edge = clustering->proximity[e];
                const auto other = position.find(edge.b);
                if (other != position.end() && edge.gap <= ao.distance) pairs.push_back({k, other->second, edge.gap});
            }
        }
        auto aggregated = aggregateFootprints(members, pairs, ao);
        if (!aggregated) return aggregated.error();
        NodeMesh mesh = std::move(aggregated->mesh);
        if (projectTextures) projectAppearance(children, mesh);

        std::vector<int> apart = std::move(aggregated->apart);
        apart.insert(apart.end(), noFacts.begin(), noFacts.end());
        if (!apart.empty()) {
            const std::unordered_set<int> keep(apart.begin(), apart.end());
            for (FeaturePart& part : splitByFeature(children)) {
                if (!keep.count(int(part.feature))) continue;
                SimplifyOptions so;
                so.targetTriangles = std::size_t(std::ceil(options.budgetRatio * double(part.mesh.triangleCount())));
                so.maxRelativeError = options.maxSimplifyError;
                so.lockBorders = options.lockBorders;
                mesh.append(part.mesh.triangleCount() > so.targetTriangles ? simplifyMesh(part.mesh, so).mesh : part.mesh);
            }
        }
        dropSmallestFeatures(mesh, options.maxNodeTriangles);
        optimizeForRendering(mesh);
        return mesh;
    };
    return op;
}

} // namespace citylod::generalize
