// Attribute transfer for generalized meshes: the nearest source triangle (through a uniform bucket grid,
// TriangleGrid.h) gives each output triangle its semantic class and feature id; colours then come per class.

#include "generalize/Attributes.h"
#include "generalize/TriangleGrid.h"

#include "citylod/preprocess/Generalize.h"

namespace citylod::generalize {

void transferAttributes(const NodeMesh& source, NodeMesh& target) {
    target.semantics.assign(target.positions.size(), SemanticClass::Wall);
    target.features.assign(target.positions.size(), 0);
    if (source.triangleCount() > 0 && !target.empty()) {
        const TriangleGrid grid(source);
        for (std::size_t t = 0; t + 2 < target.indices.size(); t += 3) {
            const glm::dvec3 q = (target.positions[target.indices[t]] + target.positions[target.indices[t + 1]] +
                                  target.positions[target.indices[t + 2]]) / 3.0;
            const std::uint32_t sv = source.indices[3 * std::size_t(grid.nearest(q).triangle)];
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t v = target.indices[t + std::size_t(c)];
                if (sv < source.semantics.size()) target.semantics[v] = source.semantics[sv];
                if (sv < source.features.size()) target.features[v] = source.features[sv];
            }
        }
    }
    applyClassColours(target);
}

} // namespace citylod::generalize
