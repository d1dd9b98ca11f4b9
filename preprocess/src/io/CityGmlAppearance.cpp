// CityGML appearances: app:X3DMaterial and app:ParameterizedTexture (TexCoordList) by target gml:id.
#include "io/CityGmlInternal.h"

#include "citylod/preprocess/FormatReaders.h"
#include "io/Projection.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace citylod::io::gml {

std::string_view localName(std::string_view qualified) {
    const auto colon = qualified.rfind(':');
    return colon == std::string_view::npos ? qualified : qualified.substr(colon + 1);
}

std::string_view gmlId(const pugi::xml_node& node) {
    for (const pugi::xml_attribute a : node.attributes()) {
        const std::string_view n = a.name();
        if (n == "gml:id" || (n.size() > 3 && n.ends_with(":id") && n != "xlink:id")) return a.value();
    }
    return {};
}

std::string_view hrefTarget(const pugi::xml_node& node) {
    for (const pugi::xml_attribute a : node.attributes())
        if (localName(a.name()) == "href") {
            std::string_view v = a.value();
            if (!v.empty() && v.front() == '#') v.remove_prefix(1);
            return v;
        }
    return {};
}

std::string Document::where(const pugi::xml_node& node) const {
    const std::ptrdiff_t offset = node.offset_debug();
    return name + ": line " + std::to_string(lineOfOffset(text, offset < 0 ? 0 : std::size_t(offset)));
}

Result<std::vector<double>> parseNumbers(std::string_view text, const Document& doc, const pugi::xml_node& node) {
    std::vector<double> values;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\t' || text[i] == '\r' ||
                                   text[i] == ','))
            ++i;
        if (i >= text.size()) break;
        std::size_t end = i;
        while (end < text.size() && text[end] != ' ' && text[end] != '\n' && text[end] != '\t' && text[end] != '\r' &&
               text[end] != ',')
            ++end;
        double v = 0.0;
        const char* first = text.data() + i;
        if (*first == '+') ++first;
        const auto [ptr, ec] = std::from_chars(first, text.data() + end, v);
        if (ec != std::errc() || ptr != text.data() + end || !std::isfinite(v))
            return makeError(ErrorCode::InvalidInput, doc.where(node) + ": <" + std::string(node.name()) + ">: \"" +
                                                          std::string(text.substr(i, std::min<std::size_t>(end - i, 40))) +
                                                          "\" is not a finite number");
        values.push_back(v);
        i = end;
    }
    return values;
}

namespace {

Result<void> readMaterial(const pugi::xml_node& node, const Document& doc, CityModel& model, AppearanceIndex& index) {
    Material material;
    material.name = std::string(gmlId(node));
    if (const pugi::xml_node diffuse = node.find_child([](const pugi::xml_node& c) {
            return localName(c) == "diffuseColor";
        })) {
        auto rgb = parseNumbers(diffuse.child_value(), doc, diffuse);
        if (!rgb) return rgb.error();
        if (rgb->size() != 3)
            return makeError(ErrorCode::InvalidInput, doc.where(diffuse) + ": diffuseColor needs 3 numbers, got " +
                                                          std::to_string(rgb->size()));
        material.diffuse = glm::clamp(glm::vec3(float((*rgb)[0]), float((*rgb)[1]), float((*rgb)[2])), 0.0f, 1.0f);
    }
    if (const pugi::xml_node transparency = node.find_child([](const pugi::xml_node& c) {
            return localName(c) == "transparency";
        })) {
        auto t = parseNumbers(transparency.child_value(), doc, transparency);
        if (!t) return t.error();
        if (t->size() == 1) material.transparency = std::clamp(float((*t)[0]), 0.0f, 1.0f);
    }
    const int materialIndex = int(model.materials.size());
    model.materials.push_back(material);
    for (const pugi::xml_node c : node.children()) {
        if (localName(c) != "target") continue;
        std::string_view target = c.child_value();
        while (!target.empty() && (target.front() == ' ' || target.front() == '\n' || target.front() == '#'))
            target.remove_prefix(1);
        while (!target.empty() && (target.back() == ' ' || target.back() == '\n')) target.remove_suffix(1);
        // The first appearance that reaches a geometry wins (first theme in document order).
        if (!target.empty()) index.materialByTarget.emplace(std::string(target), materialIndex);
    }
    return {};
}

Result<void> readTexture(const pugi::xml_node& node, const Document& doc, CityModel& model, AppearanceIndex& index,
                         std::unordered_map<std::string, int>& textureByUri) {
    const pugi::xml_node uriNode = node.find_child([](const pugi::xml_node& c) { return localName(c) == "imageURI"; });
    std::string uri = uriNode ? uriNode.child_value() : "";
    while (!uri.empty() && std::isspace(static_cast<unsigned char>(uri.back()))) uri.pop_back();
    while (!uri.empty() && std::isspace(static_cast<unsigned char>(uri.front()))) uri.erase(uri.begin());
    if (uri.empty())
        return makeError(ErrorCode::InvalidInput, doc.where(node) + ": ParameterizedTexture without imageURI");
    int texture = -1;
    if (auto it = textureByUri.find(uri); it != textureByUri.end()) {
        texture = it->second;
    } else {
        std::string warning;
        TextureEntry entry = resolveTexturePath(doc.inputFile, uri, warning);
        if (!warning.empty()) model.warnings.push_back(doc.where(uriNode) + ": " + warning);
        texture = model.textures.add(std::move(entry));
        textureByUri.emplace(uri, texture);
    }
    for (const pugi::xml_node target : node.children()) {
        if (localName(target) != "target") continue;
        std::string polygon = target.attribute("uri").value();
        if (polygon.empty()) polygon = std::string(hrefTarget(target));
        if (!polygon.empty() && polygon.front() == '#') polygon.erase(polygon.begin());
        PolygonTexture entry;
        entry.texture = texture;
        for (const pugi::xml_node list : target.children()) {
            if (localName(list) == "TexCoordGen") {
                model.warnings.push_back(doc.where(list) + ": TexCoordGen is not supported; polygon " + polygon +
                                         " stays untextured");
                continue;
            }
            if (localName(list) != "TexCoordList") continue;
            for (const pugi::xml_node coords : list.children()) {
                if (localName(coords) != "textureCoordinates") continue;
                std::string ring = coords.attribute("ring").value();
                if (!ring.empty() && ring.front() == '#') ring.erase(ring.begin());
                auto numbers = parseNumbers(coords.child_value(), doc, coords);
                if (!numbers) return numbers.error();
                if (numbers->size() % 2 != 0)
                    return makeError(ErrorCode::InvalidInput, doc.where(coords) + ": textureCoordinates of ring " + ring +
                                                                  " has an odd count of numbers");
                std::vector<glm::dvec2> uvs;
                for (std::size_t i = 0; i + 1 < numbers->size(); i += 2) uvs.emplace_back((*numbers)[i], (*numbers)[i + 1]);
                entry.ringUvs[ring] = std::move(uvs);
            }
        }
        if (!polygon.empty() && !entry.ringUvs.empty()) index.textureByPolygon.emplace(polygon, std::move(entry));
    }
    return {};
}

} // namespace

Result<void> collectAppearances(const pugi::xml_document& xml, const Document& doc, CityModel& model,
                                AppearanceIndex& index) {
    std::unordered_map<std::string, int> textureByUri;
    bool warnedGeoreferenced = false;
    for (const pugi::xpath_node& found : xml.select_nodes("//*[local-name()='X3DMaterial' or "
                                                          "local-name()='ParameterizedTexture' or "
                                                          "local-name()='GeoreferencedTexture']")) {
        const pugi::xml_node node = found.node();
        const std::string_view ln = localName(node);
        Result<void> status;
        if (ln == "X3DMaterial") status = readMaterial(node, doc, model, index);
        else if (ln == "ParameterizedTexture") status = readTexture(node, doc, model, index, textureByUri);
        else if (!warnedGeoreferenced) {
            model.warnings.push_back(doc.where(node) + ": GeoreferencedTexture is not supported; ignored");
            warnedGeoreferenced = true;
        }
        if (!status) return status;
    }
    return {};
}

} // namespace citylod::io::gml
