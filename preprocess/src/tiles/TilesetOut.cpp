// tileset.json for an HLOD build through core's 3D Tiles 1.1 writer (Tileset.h): REPLACE refinement, axis
// aligned boxes as `box` volumes, root transform = the georeference (Georeference.h): local frame -> ECEF.

#include "TileOutput.h"

#include "citylod/core/Tileset.h"


namespace citylod::tiles {

Result<void> writeTilesetFile(const std::filesystem::path& path, const std::vector<TileOut>& in, const glm::dmat4& rootTransform,
                              double geometricError) {
    TileTree tree;
    tree.baseDir = path.parent_path();
    tree.geometricError = geometricError;
    tree.nodes.resize(in.size());
    for (std::size_t k = 0; k < in.size(); ++k) {
        const TileOut& s = in[k];
        TileNode& t = tree.nodes[k];
        t.parent = s.parent;
        t.children = s.children;
        t.boundingVolume.kind = BoundingVolumeKind::Box;
        Box3 box = s.box;
        if (box.empty()) box.extend(glm::dvec3(0.0));
        t.boundingVolume.box.center = box.center();
        const glm::dvec3 half = glm::max(0.5 * box.size(), glm::dvec3(1e-3));  // flat boxes stay invertible
        t.boundingVolume.box.halfAxes = glm::dmat3(half.x, 0, 0, 0, half.y, 0, 0, 0, half.z);
        t.geometricError = s.geometricError;
        t.refine = Refine::Replace;
        t.contentUri = s.uri;
        CitylodExtras ex;
        ex.level = s.level;
        ex.op = s.op;
        ex.sphere = s.sphere;
        ex.buildingIds = s.buildingIds;
        ex.triangleCount = s.triangles;
        t.citylod = std::move(ex);
    }
    if (!tree.nodes.empty()) tree.nodes[0].transform = rootTransform;
    for (auto& t : tree.nodes)
        t.worldTransform = t.parent < 0 ? t.transform : tree.nodes[std::size_t(t.parent)].worldTransform * t.transform;
    return writeTileset(tree, path);
}

} // namespace citylod::tiles
