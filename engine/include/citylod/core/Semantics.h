#pragma once
// Semantic classes of surfaces and volumes. They travel from the readers through generalization into the
// tiles (as a per-vertex attribute) so the runtime can colour section caps and debug views by class.

#include <cstdint>
#include <optional>
#include <string_view>

namespace citylod {

enum class SemanticClass : std::uint8_t {
    Other = 0,
    Ground,        // GroundSurface
    Wall,          // WallSurface (outer)
    Roof,          // RoofSurface
    Closure,       // ClosureSurface (virtual, closes an open volume)
    Window,
    Door,
    Room,          // a room volume or a surface that bounds one without a finer class
    InteriorWall,  // InteriorWallSurface
    Floor,         // FloorSurface
    Ceiling,       // CeilingSurface
    Installation,  // BuildingInstallation / furniture
    Terrain,
    Road,
    OuterFloor,    // OuterFloorSurface (balconies, terraces)
    OuterCeiling,  // OuterCeilingSurface (arcades, overhangs)
};

constexpr int kSemanticClassCount = 16;

// Lower-case name ("wall", "interior wall") for messages, JSON and tables.
std::string_view toString(SemanticClass c);

// Maps a CityJSON semantic "type" or a CityGML boundary element name (with or without namespace prefix,
// e.g. "RoofSurface", "bldg:InteriorWallSurface", "Window") to a class; nullopt for unknown names.
std::optional<SemanticClass> semanticClassFromName(std::string_view name);

} // namespace citylod
