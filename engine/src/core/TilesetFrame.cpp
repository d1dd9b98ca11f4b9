// placeInLocalFrame: a geocentric (ECEF) tileset re-expressed in an east-north-up frame on the globe, so
// the runtime's world stays metric and z-up near the origin (what cesium-native does with its
// "ellipsoid-fixed" frame for rendering, done once here in double precision).
#include "citylod/core/Geodesy.h"
#include "citylod/core/Tileset.h"

namespace citylod {

bool placeInLocalFrame(TileTree& tree) {
    if (tree.nodes.empty() || tree.root >= tree.nodes.size()) return false;
    const TileNode& root = tree.nodes[tree.root];
    glm::dvec3 anchor(root.worldTransform[3]);
    if (!nearEllipsoidSurface(anchor)) {
        anchor = worldBoundingSphere(root).center;  // regions and S2 cells are ECEF already
        if (!nearEllipsoidSurface(anchor)) return false;
    }
    // The inverse of a rigid frame, formed exactly: rotation transposed, translation -R^T t.
    const glm::dmat4 enu = eastNorthUpToEcef(ecefToGeodetic(anchor));
    const glm::dmat3 rt = glm::transpose(glm::dmat3(enu));
    glm::dmat4 frame(rt);
    frame[3] = glm::dvec4(-(rt * glm::dvec3(enu[3])), 1.0);
    for (TileNode& n : tree.nodes) n.worldTransform = frame * n.worldTransform;
    tree.worldFromTileset = frame;
    return true;
}

} // namespace citylod
