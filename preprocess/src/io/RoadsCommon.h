#pragma once
// Helpers shared by the road readers (and by other readers in this folder: readWholeFile). Internal.

#include "citylod/preprocess/RoadNetwork.h"

#include <optional>
#include <string>
#include <vector>

namespace citylod::io {

// A Road with class, hierarchy and width from the highway table and the width / lanes tags; nullopt (and
// counted in model.skippedObjects) when the value is not a road.
std::optional<Road> makeRoad(std::string_view highway, const std::string& name,
                             const std::optional<std::string>& widthTag, const std::optional<std::string>& lanesTag,
                             CityModel& model);

// Sets road.points without consecutive duplicates; fails when fewer than 2 distinct points remain.
Result<void> finishRoadPoints(Road& road, std::vector<glm::dvec2> points, const std::string& where);

// Moves projected road points into the local frame (options.origin, else the roads' centre).
void placeRoads(CityModel& model, const RoadReadOptions& options);

// The whole file as bytes; NotFound / Io errors name the path.
Result<std::string> readWholeFile(const std::filesystem::path& path);

} // namespace citylod::io
