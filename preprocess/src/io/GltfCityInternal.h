#pragma once
// The glTF city reader in two halves: GltfCityScene.cpp runs core's validated glTF reader (readGltfScene)
// and copies what the city reader needs into these plain structs; GltfCity.cpp turns them into buildings.
// The split keeps the glTF-facing half (core's Scene types) apart from the CityModel-building half.

#include "citylod/core/Result.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace citylod::io {

struct GltfCityPrimitive {
    int node = -1;                       // glTF node index it was instanced by
    int mesh = -1;                       // glTF mesh index
    int material = -1;                   // glTF material index, -1 for none
    std::vector<glm::dvec3> positions;   // world frame, z up (core's conversion), absolute
    std::vector<glm::dvec2> uvs;         // glTF convention: (0,0) top-left; empty when absent
    std::vector<std::uint32_t> indices;  // triangle list
};

struct GltfCityGeometry {
    std::vector<GltfCityPrimitive> primitives;
    std::vector<std::string> warnings;
};

// Reads geometry with core's range-checked reader (images not decoded). Errors as readGltfScene's.
Result<GltfCityGeometry> loadGltfCityGeometry(const std::filesystem::path& path);

} // namespace citylod::io
