#pragma once
// MTL reading for the OBJ reader. Internal.

#include "citylod/preprocess/CityModel.h"

#include <filesystem>
#include <map>
#include <string>

namespace citylod::io {

struct ObjMaterial {
    int material = -1;  // index into CityModel::materials
    int texture = -1;   // index into CityModel::textures (map_Kd), -1 for none
};

// Adds the materials of an MTL file (newmtl, Kd, d, Tr, map_Kd) to model and `materials` (by name).
// Textures are resolved relative to the MTL file and shared through textureByPath. Errors name
// displayName and the line.
Result<void> readMtl(const std::filesystem::path& mtlPath, const std::string& displayName, CityModel& model,
                     std::map<std::string, ObjMaterial>& materials, std::map<std::string, int>& textureByPath);

} // namespace citylod::io
