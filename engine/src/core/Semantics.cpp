#include "citylod/core/Semantics.h"

#include <array>
#include <utility>

namespace citylod {

std::string_view toString(SemanticClass c) {
    switch (c) {
    case SemanticClass::Other: return "other";
    case SemanticClass::Ground: return "ground";
    case SemanticClass::Wall: return "wall";
    case SemanticClass::Roof: return "roof";
    case SemanticClass::Closure: return "closure";
    case SemanticClass::Window: return "window";
    case SemanticClass::Door: return "door";
    case SemanticClass::Room: return "room";
    case SemanticClass::InteriorWall: return "interior wall";
    case SemanticClass::Floor: return "floor";
    case SemanticClass::Ceiling: return "ceiling";
    case SemanticClass::Installation: return "installation";
    case SemanticClass::Terrain: return "terrain";
    case SemanticClass::Road: return "road";
    case SemanticClass::OuterFloor: return "outer floor";
    case SemanticClass::OuterCeiling: return "outer ceiling";
    }
    return "other";
}

std::optional<SemanticClass> semanticClassFromName(std::string_view name) {
    if (const auto colon = name.rfind(':'); colon != std::string_view::npos) name = name.substr(colon + 1);
    static constexpr std::array<std::pair<std::string_view, SemanticClass>, 19> kNames{{
        {"GroundSurface", SemanticClass::Ground},
        {"WallSurface", SemanticClass::Wall},
        {"RoofSurface", SemanticClass::Roof},
        {"ClosureSurface", SemanticClass::Closure},
        {"Window", SemanticClass::Window},
        {"Door", SemanticClass::Door},
        {"InteriorWallSurface", SemanticClass::InteriorWall},
        {"FloorSurface", SemanticClass::Floor},
        {"CeilingSurface", SemanticClass::Ceiling},
        {"OuterFloorSurface", SemanticClass::OuterFloor},
        {"OuterCeilingSurface", SemanticClass::OuterCeiling},
        {"Room", SemanticClass::Room},
        {"BuildingInstallation", SemanticClass::Installation},
        {"IntBuildingInstallation", SemanticClass::Installation},
        {"BuildingFurniture", SemanticClass::Installation},
        {"TrafficArea", SemanticClass::Road},
        {"AuxiliaryTrafficArea", SemanticClass::Road},
        {"TINRelief", SemanticClass::Terrain},
        {"WaterSurface", SemanticClass::Other},
    }};
    for (const auto& [n, c] : kNames)
        if (n == name) return c;
    return std::nullopt;
}

} // namespace citylod
