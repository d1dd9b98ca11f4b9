// Document-level CityJSON members: JSON pointers, vertices and transform, appearance (materials,
// textures with path checks), geometry templates, reference system.
#include "io/CityJsonDetail.h"

#include <cmath>
#include <system_error>

namespace citylod::cityjson {

std::string JsonPath::str() const {
    std::string out;
    for (const auto& part : parts_) {
        out += '/';
        if (const auto* key = std::get_if<std::string_view>(&part)) {
            for (char c : *key) {  // RFC 6901 escapes
                if (c == '~')
                    out += "~0";
                else if (c == '/')
                    out += "~1";
                else
                    out += c;
            }
        } else {
            out += std::to_string(std::get<std::size_t>(part));
        }
    }
    return out.empty() ? "/" : out;
}

Error invalidAt(const std::string& file, const JsonPath& path, const std::string& reason) {
    return makeError(ErrorCode::InvalidInput, file + ": " + path.str() + ": " + reason);
}

namespace {

Result<glm::dvec3> finiteTriple(const element& e, const std::string& file, JsonPath& path, const char* what) {
    array a;
    if (e.get_array().get(a) != simdjson::SUCCESS || a.size() != 3)
        return invalidAt(file, path, std::string(what) + " is not an array of 3 numbers");
    glm::dvec3 v(0.0);
    int k = 0;
    for (element c : a) {
        if (c.get_double().get(v[k]) != simdjson::SUCCESS || !std::isfinite(v[k]))
            return invalidAt(file, path, std::string(what) + " has a non-numeric or non-finite value");
        ++k;
    }
    return v;
}

bool isUrl(const std::string& s) {
    const auto colon = s.find(':');
    if (s.rfind("//", 0) == 0) return true;  // protocol-relative URL
    if (colon == std::string::npos || colon < 2) return false;  // "C:" is a drive letter, not a scheme
    for (std::size_t i = 0; i < colon; ++i)
        if (!std::isalnum(static_cast<unsigned char>(s[i])) && s[i] != '+' && s[i] != '-' && s[i] != '.')
            return false;
    return true;
}

} // namespace

Result<void> parseVertices(const element& list, const Transform& transform, const std::string& file,
                           JsonPath& path, std::vector<glm::dvec3>& out) {
    array a;
    if (list.get_array().get(a) != simdjson::SUCCESS) return invalidAt(file, path, "\"vertices\" is not an array");
    if (a.size() > kMaxIndex) return invalidAt(file, path, "too many vertices");
    out.reserve(out.size() + a.size());
    std::size_t i = 0;
    for (element v : a) {
        array xyz;
        if (v.get_array().get(xyz) != simdjson::SUCCESS || xyz.size() != 3) {
            path.push(i);
            auto e = invalidAt(file, path, "vertex is not an array of 3 numbers");
            path.pop();
            return e;
        }
        glm::dvec3 p(0.0);
        int k = 0;
        for (element c : xyz) {
            // Integers (the usual, with a transform) and floats (CityJSON 1.0 without one) both read as
            // doubles; anything that is not a finite number (a string, an integer beyond 64 bits that the
            // parser refused, an overflow after scaling) is an error.
            if (c.get_double().get(p[k]) != simdjson::SUCCESS) {
                path.push(i);
                auto e = invalidAt(file, path, "vertex coordinate is not a number");
                path.pop();
                return e;
            }
            ++k;
        }
        p = p * transform.scale + transform.translate;
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            path.push(i);
            auto e = invalidAt(file, path, "vertex is not finite after the transform");
            path.pop();
            return e;
        }
        out.push_back(p);
        ++i;
    }
    return {};
}

Result<Transform> parseTransform(const object& root, const std::string& file) {
    Transform t;
    element e;
    if (root["transform"].get(e) != simdjson::SUCCESS) return t;
    JsonPath path;
    path.push(std::string_view("transform"));
    object o;
    if (e.get_object().get(o) != simdjson::SUCCESS) return invalidAt(file, path, "is not an object");
    element scale, translate;
    if (o["scale"].get(scale) != simdjson::SUCCESS || o["translate"].get(translate) != simdjson::SUCCESS)
        return invalidAt(file, path, "needs \"scale\" and \"translate\"");
    path.push(std::string_view("scale"));
    auto s = finiteTriple(scale, file, path, "scale");
    if (!s) return s.error();
    // A zero scale collapses every vertex onto the translate: the geometry would be silently wrong.
    if (s->x == 0.0 || s->y == 0.0 || s->z == 0.0) return invalidAt(file, path, "scale has a zero component");
    path.pop();
    path.push(std::string_view("translate"));
    auto tr = finiteTriple(translate, file, path, "translate");
    if (!tr) return tr.error();
    t.scale = *s;
    t.translate = *tr;
    t.present = true;
    return t;
}

Result<void> parseAppearance(const object& root, const std::string& file, const std::filesystem::path& baseDir,
                             CityModel& model, Appearance& out) {
    element e;
    if (root["appearance"].get(e) != simdjson::SUCCESS || e.is_null()) return {};
    JsonPath path;
    path.push(std::string_view("appearance"));
    object appearance;
    if (e.get_object().get(appearance) != simdjson::SUCCESS) return invalidAt(file, path, "is not an object");

    // Identical materials and textures already in the model are reused, so CityJSONSeq features that
    // each repeat the same appearance do not grow the model feature by feature.
    out.materials.clear();
    out.textures.clear();
    array materials;
    if (appearance["materials"].get_array().get(materials) == simdjson::SUCCESS) {
        path.push(std::string_view("materials"));
        std::size_t i = 0;
        for (element m : materials) {
            path.push(i++);
            Material material;
            std::string_view name;
            if (m["name"].get_string().get(name) == simdjson::SUCCESS) material.name = std::string(name);
            element diffuse;
            if (m["diffuseColor"].get(diffuse) == simdjson::SUCCESS) {
                path.push(std::string_view("diffuseColor"));
                auto c = finiteTriple(diffuse, file, path, "diffuseColor");
                if (!c) return c.error();
                path.pop();
                material.diffuse = glm::clamp(glm::vec3(*c), 0.0f, 1.0f);
            }
            double transparency = 0.0;
            if (m["transparency"].get_double().get(transparency) == simdjson::SUCCESS && std::isfinite(transparency))
                material.transparency = float(std::clamp(transparency, 0.0, 1.0));
            int index = -1;
            for (std::size_t k = 0; k < model.materials.size() && index < 0; ++k) {
                const Material& known = model.materials[k];
                if (known.name == material.name && known.diffuse == material.diffuse &&
                    known.transparency == material.transparency)
                    index = int(k);
            }
            if (index < 0) {
                index = int(model.materials.size());
                model.materials.push_back(std::move(material));
            }
            out.materials.push_back(index);
            path.pop();
        }
        path.pop();
    }

    array textures;
    if (appearance["textures"].get_array().get(textures) == simdjson::SUCCESS) {
        path.push(std::string_view("textures"));
        std::size_t i = 0;
        for (element t : textures) {
            path.push(i++);
            std::string_view imageView;
            if (t["image"].get_string().get(imageView) != simdjson::SUCCESS)
                return invalidAt(file, path, "texture has no \"image\" string");
            std::string image(imageView);
            if (const int known = model.textures.findFile(image); known >= 0) {
                out.textures.push_back(known);  // seen before: same file, already warned about
                path.pop();
                continue;
            }
            TextureEntry entry;
            entry.name = image;
            std::string relative = image;
            for (char& c : relative)
                if (c == '\\') c = '/';  // files written on Windows
            const std::filesystem::path rel(relative);
            if (isUrl(image)) {
                model.warnings.push_back(file + ": texture " + image + " is a URL; not fetched, drawn flat");
            } else if (rel.is_absolute() || relative.rfind('/', 0) == 0 ||
                       (relative.size() > 1 && relative[1] == ':')) {
                model.warnings.push_back(file + ": texture " + image + " is an absolute path; refused, drawn flat");
            } else {
                const std::filesystem::path normal = rel.lexically_normal();
                if (normal.empty() || *normal.begin() == "..") {
                    model.warnings.push_back(file + ": texture " + image +
                                             " escapes the input folder; refused, drawn flat");
                } else if (!baseDir.empty()) {
                    entry.path = baseDir / normal;
                    std::error_code ec;
                    entry.exists = std::filesystem::is_regular_file(entry.path, ec);
                    if (!entry.exists)
                        model.warnings.push_back(file + ": texture " + image + " not found (" + entry.path.string() +
                                                 "); drawn flat");
                }
            }
            out.textures.push_back(model.textures.add(std::move(entry)));
            path.pop();
        }
        path.pop();
    }

    element uvs;
    if (appearance["vertices-texture"].get(uvs) == simdjson::SUCCESS) {
        path.push(std::string_view("vertices-texture"));
        array a;
        if (uvs.get_array().get(a) != simdjson::SUCCESS) return invalidAt(file, path, "is not an array");
        out.uvs.reserve(a.size());
        std::size_t i = 0;
        for (element uv : a) {
            array pair;
            glm::dvec2 value(0.0);
            bool good = uv.get_array().get(pair) == simdjson::SUCCESS && pair.size() == 2;
            int k = 0;
            if (good)
                for (element c : pair) good = good && c.get_double().get(value[k++]) == simdjson::SUCCESS;
            if (!good || !std::isfinite(value.x) || !std::isfinite(value.y)) {
                path.push(i);
                return invalidAt(file, path, "texture vertex is not a pair of finite numbers");
            }
            out.uvs.push_back(value);
            ++i;
        }
    }
    return {};
}

Result<void> parseTemplates(const object& root, const std::string& file, Templates& out) {
    element e;
    if (root["geometry-templates"].get(e) != simdjson::SUCCESS) return {};
    JsonPath path;
    path.push(std::string_view("geometry-templates"));
    array templates;
    if (e["templates"].get_array().get(templates) != simdjson::SUCCESS)
        return invalidAt(file, path, "has no \"templates\" array");
    for (element t : templates) out.geometries.push_back(t);
    element vertices;
    if (e["vertices-templates"].get(vertices) != simdjson::SUCCESS)
        return invalidAt(file, path, "has no \"vertices-templates\"");
    path.push(std::string_view("vertices-templates"));
    return parseVertices(vertices, Transform{}, file, path, out.vertices);
}

void parseReferenceSystem(const object& root, CityModel& model) {
    std::string_view crs;
    if (root["metadata"]["referenceSystem"].get_string().get(crs) != simdjson::SUCCESS) return;
    model.crs = std::string(crs);
    // ".../def/crs/EPSG/0/7415", "urn:ogc:def:crs:EPSG::7415", "EPSG:7415": the code is the digits after
    // the last "EPSG" and the separators that follow it.
    const auto at = model.crs.rfind("EPSG");
    if (at == std::string::npos) return;
    std::string digits, run;
    for (std::size_t i = at + 4; i < model.crs.size(); ++i) {
        const char c = model.crs[i];
        if (std::isdigit(static_cast<unsigned char>(c))) {
            run += c;
        } else if (c == '/' || c == ':') {
            if (!run.empty()) digits = run;  // "EPSG/0/7415": the 0 is a version; the last run wins
            run.clear();
        } else {
            break;
        }
    }
    if (!run.empty()) digits = run;
    if (!digits.empty() && digits.size() < 9) model.epsg = std::stoi(digits);
}

} // namespace citylod::cityjson
