#pragma once
// Pieces of the CityGML reader shared between CityGml.cpp (buildings, geometry) and
// CityGmlAppearance.cpp (materials, textures). Internal to citylod::preprocess.

#include "citylod/preprocess/CityModel.h"

#include <pugixml.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace citylod::io::gml {

// Element or attribute name without its namespace prefix ("bldg:RoofSurface" -> "RoofSurface").
std::string_view localName(std::string_view qualified);
inline std::string_view localName(const pugi::xml_node& node) { return localName(node.name()); }

// The gml:id of an element (any prefix bound to "id"), empty when it has none.
std::string_view gmlId(const pugi::xml_node& node);

// The xlink:href of an element without its leading '#', empty when it has none.
std::string_view hrefTarget(const pugi::xml_node& node);

// Document-wide state: the text (for line numbers), names for messages, and the gml:id index.
struct Document {
    std::string_view text;
    std::string name;                   // file name for messages
    std::filesystem::path inputFile;    // resolves texture paths
    std::unordered_map<std::string, pugi::xml_node> ids;

    // "<name>: line N" for a node.
    std::string where(const pugi::xml_node& node) const;
};

// Texture coordinates of one polygon, by ring gml:id, and the texture they index.
struct PolygonTexture {
    int texture = -1;
    std::unordered_map<std::string, std::vector<glm::dvec2>> ringUvs;
};

struct AppearanceIndex {
    std::unordered_map<std::string, int> materialByTarget;  // gml:id of a geometry -> CityModel::materials
    std::unordered_map<std::string, PolygonTexture> textureByPolygon;
};

// Reads every app:X3DMaterial and app:ParameterizedTexture of the document into `index`, adding materials
// and textures to `model` (missing images warned once each). Fails on malformed colours or coordinates.
Result<void> collectAppearances(const pugi::xml_document& xml, const Document& doc, CityModel& model,
                                AppearanceIndex& index);

// Parses whitespace-separated numbers (GML posList, pos, texture coordinates); fails naming the token.
Result<std::vector<double>> parseNumbers(std::string_view text, const Document& doc, const pugi::xml_node& node);

} // namespace citylod::io::gml
