#pragma once
// Shared by test_hlod.cpp (builds, includes CityModel.h) and test_hlod_tiles.cpp (reads the tileset with
// core's Tileset.h).

#include <filesystem>
#include <string>
#include <vector>

namespace citylod::hlodtest {

struct BuiltInfo {
    bool ok = false;
    std::filesystem::path out;            // folder holding tileset.json
    std::vector<std::string> buildingIds; // of the model, in model order
    std::vector<int> leafNodes;           // cluster node index of each leaf (its GLB is tiles/<index>.glb)
    std::size_t clusterNodes = 0;
    std::vector<std::size_t> levelNodes, levelTriangles;  // from the build report
    std::size_t missingTextureWarnings = 0;
    double originX = 0.0;
};

// The generated 100-building district, built once per test run.
const BuiltInfo& builtDistrict();
// Builds a real data file (path relative to the shared data folder); ok false when it failed.
BuiltInfo buildRealFile(const std::string& file, const std::string& name, std::size_t leafTexelBudget);

} // namespace citylod::hlodtest
