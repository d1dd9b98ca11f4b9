// CityJSON geometry objects -> Surfaces: boundaries of every type, semantics, materials, textures and
// geometry instances, with every index and every value array's shape checked before it is used.
#include "io/CityJsonDetail.h"

#include <cmath>
#include <optional>

namespace citylod::cityjson {
namespace {

// Where a surface sits in a boundaries array: its index (and the array's size) on each level above it.
// levels is 1 for MultiSurface/CompositeSurface ([surface]), 2 for Solid ([shell][surface]), 3 for
// MultiSolid/CompositeSolid ([solid][shell][surface]).
struct SurfaceAddress {
    std::size_t index[3] = {0, 0, 0};
    std::size_t size[3] = {0, 0, 0};
    int levels = 1;
};

struct GeometryParser {
    const DocumentContext& ctx;
    const std::vector<glm::dvec3>& vertices;
    const Appearance& appearance;  // the document's, or the header's for templates (CityJSONSeq)
    JsonPath& path;
    ParsedGeometry& out;

    Error fail(const std::string& reason) const { return invalidAt(ctx.file, path, reason); }

    Result<std::uint32_t> index(const element& e, std::size_t limit, const char* what) const {
        std::int64_t i = 0;
        if (e.get_int64().get(i) != simdjson::SUCCESS)
            return fail(std::string(what) + " is not an integer");
        if (i < 0 || std::uint64_t(i) >= limit)
            return fail(std::string(what) + " " + std::to_string(i) + " out of range (0.." +
                        std::to_string(limit) + ")");
        return std::uint32_t(i);
    }

    Result<array> arrayAt(const element& e, const char* what) const {
        array a;
        if (e.get_array().get(a) != simdjson::SUCCESS) return fail(std::string(what) + " is not an array");
        return a;
    }

    std::size_t geometryDepth = 0;  // path depth of the geometry object (set before walking)

    // Error at <geometry>/<keys...>/<address indices (levels of them)>/<extra...>: value arrays are
    // addressed like the boundaries, so their pointers are built here, only when something is wrong.
    Error failValue(std::initializer_list<std::string_view> keys, const SurfaceAddress& address, int levels,
                    std::initializer_list<std::size_t> extra, const std::string& reason) const {
        JsonPath at = path;
        at.truncate(geometryDepth);
        for (auto k : keys) at.push(k);
        for (int l = 0; l < levels; ++l) at.push(address.index[l]);
        for (auto e : extra) at.push(e);
        return invalidAt(ctx.file, at, reason);
    }

    // Follows `address` into a semantics/material/texture "values" array. Null on any level means "none"
    // for everything below it; any other shape than the boundaries' is an error. Returns null (a
    // default element) when none applies.
    Result<std::optional<element>> valueAt(const element& values, const SurfaceAddress& address,
                                           std::initializer_list<std::string_view> keys) const {
        element v = values;
        for (int level = 0; level < address.levels; ++level) {
            if (v.is_null()) return std::optional<element>();
            array a;
            if (v.get_array().get(a) != simdjson::SUCCESS)
                return failValue(keys, address, level, {},
                                 "values have the wrong depth (an array expected where boundaries have one)");
            if (a.size() != address.size[level])
                return failValue(keys, address, level, {},
                                 "values have " + std::to_string(a.size()) + " entries where boundaries have " +
                                     std::to_string(address.size[level]));
            v = a.at(address.index[level]).value_unsafe();
        }
        if (v.is_null()) return std::optional<element>();
        return std::optional<element>(v);
    }

    // A non-negative integer below limit at a values leaf.
    Result<std::uint32_t> leafIndex(const element& e, std::size_t limit, const char* what,
                                    std::initializer_list<std::string_view> keys, const SurfaceAddress& address,
                                    std::initializer_list<std::size_t> extra) const {
        std::int64_t i = 0;
        if (e.get_int64().get(i) != simdjson::SUCCESS)
            return failValue(keys, address, address.levels, extra, std::string(what) + " is not an integer");
        if (i < 0 || std::uint64_t(i) >= limit)
            return failValue(keys, address, address.levels, extra,
                             std::string(what) + " " + std::to_string(i) + " out of range (0.." +
                                 std::to_string(limit) + ")");
        return std::uint32_t(i);
    }

    // Reads one ring of vertex indices; drops consecutive repeats (and a repeated closing vertex) in
    // the ring and in its uv indices alike.
    // true when the ring was kept.
    Result<bool> ring(const element& e, const std::optional<element>& textureRing, Surface& surface, bool textured,
                      std::string_view textureTheme, const SurfaceAddress& address, std::size_t ringIndex) {
        const std::initializer_list<std::string_view> keys = {"texture", textureTheme, "values"};
        auto a = arrayAt(e, "ring");
        if (!a) return a.error();
        std::vector<std::uint32_t> ids;
        ids.reserve(a->size());
        std::size_t k = 0;
        for (element idx : *a) {
            PathScope scope(path, k++);
            auto i = index(idx, vertices.size(), "vertex index");
            if (!i) return i.error();
            ids.push_back(*i);
        }
        std::vector<glm::dvec2> uvs;
        int texture = -1;
        if (textured && textureRing && !textureRing->is_null()) {
            array t;
            if (textureRing->get_array().get(t) != simdjson::SUCCESS)
                return failValue(keys, address, address.levels, {ringIndex}, "texture ring entry is not an array");
            // [null] and [null, null, ...] (cjval's texture7) both mean "this ring is not textured".
            bool allNull = true;
            for (element tv : t) allNull = allNull && tv.is_null();
            if (!allNull) {
                if (t.size() != ids.size() + 1)
                    return failValue(keys, address, address.levels, {ringIndex}, "texture ring entry has " + std::to_string(t.size()) + " values for a ring of " +
                                std::to_string(ids.size()) + " vertices (expected texture index + one uv each)");
                std::size_t j = 0;
                for (element tv : t) {
                    if (j == 0) {
                        auto ti = leafIndex(tv, appearance.textures.size(), "texture index", keys, address,
                                            {ringIndex, j});
                        if (!ti) return ti.error();
                        texture = appearance.textures[*ti];
                    } else {
                        auto ui = leafIndex(tv, appearance.uvs.size(), "texture vertex index", keys, address,
                                            {ringIndex, j});
                        if (!ui) return ui.error();
                        uvs.push_back(appearance.uvs[*ui]);
                    }
                    ++j;
                }
            }
        }
        std::vector<glm::dvec3> points;
        std::vector<glm::dvec2> keptUvs;
        for (std::size_t i = 0; i < ids.size(); ++i) {
            const glm::dvec3& p = vertices[ids[i]];
            if (!points.empty() && p == points.back()) continue;
            points.push_back(p);
            if (!uvs.empty()) keptUvs.push_back(uvs[i]);
        }
        while (points.size() > 1 && points.back() == points.front()) {
            points.pop_back();
            if (!keptUvs.empty()) keptUvs.pop_back();
        }
        if (points.size() < 3) {
            // Real files (Rotterdam, cjio's dummy) hold such slivers. They cover no area, so dropping them
            // changes no geometry: a degenerate hole is skipped, a degenerate outer ring drops its polygon.
            out.warnings.push_back(ctx.file + ": " + path.str() + ": ring has " + std::to_string(points.size()) +
                                   " distinct vertices; " + (ringIndex == 0 ? "polygon" : "hole") + " dropped");
            return false;
        }
        const bool outer = ringIndex == 0;
        if (outer) surface.texture = texture;
        surface.rings.push_back(std::move(points));
        if (surface.texture >= 0) {
            // A hole without uvs in a textured polygon gets (0,0): it cuts no textured area anyway.
            if (keptUvs.empty()) keptUvs.assign(surface.rings.back().size(), glm::dvec2(0.0));
            surface.uvs.push_back(std::move(keptUvs));
        }
        return true;
    }

    struct Themes {
        std::vector<SemanticClass> semanticClasses;
        std::optional<element> semanticValues;               // absent: no semantics
        std::vector<std::optional<element>> materialValues;  // per theme, first theme first
        std::vector<int> materialConstant;    // per theme: "value" (-1 when "values" is used)
        std::vector<element> textureValues;   // per theme
        std::vector<std::string_view> materialThemes;
        std::vector<std::string_view> textureThemes;
    };

    Result<void> surface(const element& e, const SurfaceAddress& address, const Themes& themes) {
        Surface s;
        // Semantics.
        if (themes.semanticValues) {
            auto v = valueAt(*themes.semanticValues, address, {"semantics", "values"});
            if (!v) return v.error();
            if (*v) {
                auto i = leafIndex(**v, themes.semanticClasses.size(), "semantic surface index",
                                   {"semantics", "values"}, address, {});
                if (!i) return i.error();
                s.semantic = themes.semanticClasses[*i];
            }
        }
        // Materials: every theme is validated, the first one is used.
        for (std::size_t t = 0; t < themes.materialValues.size(); ++t) {
            int m = themes.materialConstant[t];
            if (m < 0 && themes.materialValues[t]) {
                const std::initializer_list<std::string_view> keys = {"material", themes.materialThemes[t], "values"};
                auto v = valueAt(*themes.materialValues[t], address, keys);
                if (!v) return v.error();
                if (*v) {
                    auto i = leafIndex(**v, appearance.materials.size(), "material index", keys,
                                       address, {});
                    if (!i) return i.error();
                    m = int(*i);
                }
            }
            if (t == 0 && m >= 0) s.material = appearance.materials[std::size_t(m)];
        }
        // Boundaries and textures, ring by ring.
        auto rings = arrayAt(e, "surface");
        if (!rings) return rings.error();
        if (rings->size() == 0) return fail("surface has no rings");
        std::vector<std::optional<element>> textureRings(rings->size());
        for (std::size_t t = 0; t < themes.textureValues.size(); ++t) {
            const std::initializer_list<std::string_view> keys = {"texture", themes.textureThemes[t], "values"};
            auto v = valueAt(themes.textureValues[t], address, keys);
            if (!v) return v.error();
            if (!*v) continue;
            array a;
            if ((*v)->get_array().get(a) != simdjson::SUCCESS)
                return failValue(keys, address, address.levels, {}, "texture values are not an array of rings");
            // [[null]] for a polygon with holes: the whole polygon is untextured (cityjson-corpus and
            // cjval both write it so).
            if (a.size() == 1 && rings->size() > 1) {
                array only;
                const element first = a.at(0).value_unsafe();
                if (first.is_null() || (first.get_array().get(only) == simdjson::SUCCESS && only.size() == 1 &&
                                        only.at(0).value_unsafe().is_null()))
                    continue;
            }
            if (a.size() != rings->size())
                return failValue(keys, address, address.levels, {},
                                 "texture values do not have one entry per ring of the surface");
            if (t != 0) {
                // Validated like the first theme, then discarded.
                Surface scratch;
                std::size_t r = 0;
                for (element ringElement : *rings) {
                    auto done = ring(ringElement, a.at(r).value_unsafe(), scratch, true, themes.textureThemes[t],
                                     address, r);
                    if (!done) return done.error();
                    ++r;
                }
                continue;
            }
            std::size_t r = 0;
            for (element te : a) textureRings[r++] = te;
        }
        const bool textured = !themes.textureValues.empty();
        std::size_t r = 0;
        bool outerKept = true;
        for (element ringElement : *rings) {
            PathScope scope(path, r);
            auto kept = ring(ringElement, textureRings[r], s, textured,
                             textured ? themes.textureThemes[0] : std::string_view(), address, r);
            if (!kept) return kept.error();
            if (r == 0) outerKept = *kept;
            ++r;
        }
        if (outerKept) out.surfaces.push_back(std::move(s));
        return {};
    }

    // Walks `levels` nested arrays down to the surfaces.
    Result<void> walk(const element& e, SurfaceAddress& address, int level, const Themes& themes) {
        if (level < 0 || level >= 3) return fail("internal: boundaries nested too deep");
        auto a = arrayAt(e, level == 0 ? "boundaries" : "boundary list");
        if (!a) return a.error();
        address.size[level] = a->size();
        std::size_t i = 0;
        for (element child : *a) {
            address.index[level] = i;
            PathScope scope(path, i);
            auto done = level + 1 == address.levels ? surface(child, address, themes)
                                                    : walk(child, address, level + 1, themes);
            if (!done) return done.error();
            ++i;
        }
        return {};
    }

    Result<Themes> themes(const object& g) {
        Themes t;
        element semantics;
        if (g["semantics"].get(semantics) == simdjson::SUCCESS && !semantics.is_null()) {
            PathScope scope(path, "semantics");
            array surfaces;
            if (semantics["surfaces"].get_array().get(surfaces) != simdjson::SUCCESS)
                return fail("semantics has no \"surfaces\" array");
            std::size_t i = 0;
            for (element s : surfaces) {
                PathScope inner(path, i++);
                std::string_view type;
                if (s["type"].get_string().get(type) != simdjson::SUCCESS)
                    return fail("semantic surface has no \"type\" string");
                t.semanticClasses.push_back(semanticClassFromName(type).value_or(SemanticClass::Other));
            }
            element values;
            if (semantics["values"].get(values) != simdjson::SUCCESS)
                return fail("semantics has no \"values\"");
            t.semanticValues = values;
        }
        object material;
        if (g["material"].get_object().get(material) == simdjson::SUCCESS) {
            PathScope scope(path, "material");
            for (auto [theme, body] : material) {
                PathScope inner(path, theme);
                element value;
                int constant = -1;
                const bool hasValue = body["value"].get(value) == simdjson::SUCCESS && !value.is_null();
                if (hasValue) {
                    PathScope at(path, "value");
                    auto i = index(value, appearance.materials.size(), "material index");
                    if (!i) return i.error();
                    constant = int(*i);
                }
                element values;
                std::optional<element> valuesOrNone;
                if (body["values"].get(values) == simdjson::SUCCESS) valuesOrNone = values;
                if (!hasValue && !valuesOrNone)
                    return fail("material theme has neither \"value\" nor \"values\"");
                t.materialValues.push_back(valuesOrNone);
                t.materialConstant.push_back(constant);
                t.materialThemes.push_back(theme);
            }
        }
        object texture;
        if (g["texture"].get_object().get(texture) == simdjson::SUCCESS) {
            PathScope scope(path, "texture");
            for (auto [theme, body] : texture) {
                PathScope inner(path, theme);
                element values;
                if (body["values"].get(values) != simdjson::SUCCESS)
                    return fail("texture theme has no \"values\"");
                t.textureValues.push_back(values);
                t.textureThemes.push_back(theme);
            }
        }
        return t;
    }
};

Result<std::string> lodOf(const object& g, const DocumentContext& ctx, JsonPath& path) {
    element lod;
    if (g["lod"].get(lod) != simdjson::SUCCESS) return std::string();  // lod is optional in templates
    std::string_view text;
    if (lod.get_string().get(text) == simdjson::SUCCESS) return std::string(text);
    double number = 0.0;
    if (ctx.lodIsNumberAllowed && lod.get_double().get(number) == simdjson::SUCCESS && std::isfinite(number)) {
        std::string s = std::to_string(number);
        s.erase(s.find_last_not_of('0') + 1);
        if (!s.empty() && s.back() == '.') s.pop_back();
        return s;
    }
    PathScope scope(path, "lod");
    return invalidAt(ctx.file, path, "lod is not a string");
}

Result<void> parseGeometryAt(const element& geometry, const DocumentContext& ctx,
                             const std::vector<glm::dvec3>& vertices, const Appearance& appearance, JsonPath& path,
                             ParsedGeometry& out);

Result<void> parseInstance(const object& g, const DocumentContext& ctx, JsonPath& path, ParsedGeometry& out) {
    auto fail = [&](const std::string& reason) { return invalidAt(ctx.file, path, reason); };
    std::int64_t templateIndex = 0;
    if (!ctx.templates) return fail("GeometryInstance without geometry-templates in the file");
    if (g["template"].get_int64().get(templateIndex) != simdjson::SUCCESS || templateIndex < 0 ||
        std::uint64_t(templateIndex) >= ctx.templates->geometries.size())
        return fail("GeometryInstance \"template\" is not an index into geometry-templates (" +
                    std::to_string(ctx.templates->geometries.size()) + " templates)");
    array boundaries;
    std::int64_t reference = -1;
    if (g["boundaries"].get_array().get(boundaries) != simdjson::SUCCESS || boundaries.size() != 1 ||
        boundaries.at(0).get_int64().get(reference) != simdjson::SUCCESS || reference < 0 ||
        std::uint64_t(reference) >= ctx.vertices.size())
        return fail("GeometryInstance \"boundaries\" must hold one vertex index in range");
    array matrix;
    if (g["transformationMatrix"].get_array().get(matrix) != simdjson::SUCCESS || matrix.size() != 16)
        return fail("GeometryInstance \"transformationMatrix\" must hold 16 numbers");
    double m[16];
    std::size_t k = 0;
    for (element v : matrix) {
        if (v.get_double().get(m[k]) != simdjson::SUCCESS || !std::isfinite(m[k]))
            return fail("transformationMatrix value " + std::to_string(k) + " is not a finite number");
        ++k;
    }
    // Row-major 4x4 applied to template vertices, then moved to the reference point.
    const glm::dvec3 ref = ctx.vertices[std::size_t(reference)];
    std::vector<glm::dvec3> placed;
    placed.reserve(ctx.templates->vertices.size());
    for (const glm::dvec3& v : ctx.templates->vertices) {
        const glm::dvec3 p(m[0] * v.x + m[1] * v.y + m[2] * v.z + m[3], m[4] * v.x + m[5] * v.y + m[6] * v.z + m[7],
                           m[8] * v.x + m[9] * v.y + m[10] * v.z + m[11]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return fail("instance vertex is not finite after the transformation");
        placed.push_back(p + ref);
    }
    const element& templ = ctx.templates->geometries[std::size_t(templateIndex)];
    std::string type;
    {
        std::string_view t;
        if (templ["type"].get_string().get(t) == simdjson::SUCCESS) type = std::string(t);
    }
    if (type == "GeometryInstance") return fail("a geometry template may not be a GeometryInstance");
    JsonPath templatePath;
    templatePath.push(std::string_view("geometry-templates"));
    templatePath.push(std::string_view("templates"));
    templatePath.push(std::size_t(templateIndex));
    ParsedGeometry instance;
    const Appearance& templateAppearance = ctx.templateAppearance ? *ctx.templateAppearance : ctx.appearance;
    auto done = parseGeometryAt(templ, ctx, placed, templateAppearance, templatePath, instance);
    if (!done)
        return makeError(done.error().code, done.error().message + " (instanced at " + path.str() + ")");
    out.lod = instance.lod;
    for (auto& s : instance.surfaces) out.surfaces.push_back(std::move(s));
    return {};
}

Result<void> parseGeometryAt(const element& geometry, const DocumentContext& ctx,
                             const std::vector<glm::dvec3>& vertices, const Appearance& appearance, JsonPath& path,
                             ParsedGeometry& out) {
    object g;
    if (geometry.get_object().get(g) != simdjson::SUCCESS)
        return invalidAt(ctx.file, path, "geometry is not an object");
    std::string_view type;
    if (g["type"].get_string().get(type) != simdjson::SUCCESS)
        return invalidAt(ctx.file, path, "geometry has no \"type\" string");
    auto lod = lodOf(g, ctx, path);
    if (!lod) return lod.error();
    out.lod = *lod;
    if (type == "GeometryInstance") {
        auto done = parseInstance(g, ctx, path, out);
        if (done && lod->size()) out.lod = *lod;
        return done;
    }
    element boundaries;
    if (g["boundaries"].get(boundaries) != simdjson::SUCCESS)
        return invalidAt(ctx.file, path, "geometry has no boundaries");
    GeometryParser parser{ctx, vertices, appearance, path, out};
    SurfaceAddress address;
    if (type == "MultiSurface" || type == "CompositeSurface")
        address.levels = 1;
    else if (type == "Solid")
        address.levels = 2;
    else if (type == "MultiSolid" || type == "CompositeSolid")
        address.levels = 3;
    else if (type == "MultiPoint" || type == "MultiLineString") {
        // No surfaces; still check that every index is in range.
        path.push(std::string_view("boundaries"));
        auto check = [&](auto&& self, const element& e) -> Result<void> {
            array a;
            if (e.get_array().get(a) != simdjson::SUCCESS) {
                auto i = parser.index(e, vertices.size(), "vertex index");
                if (!i) return i.error();
                return {};
            }
            std::size_t i = 0;
            for (element child : a) {
                PathScope inner(path, i++);
                auto done = self(self, child);
                if (!done) return done.error();
            }
            return {};
        };
        return check(check, boundaries);
    } else {
        path.push(std::string_view("type"));
        return invalidAt(ctx.file, path, "unknown geometry type \"" + std::string(type) + "\"");
    }
    parser.geometryDepth = path.depth();
    auto themes = parser.themes(g);
    if (!themes) return themes.error();
    path.push(std::string_view("boundaries"));
    return parser.walk(boundaries, address, 0, *themes);
}

} // namespace

Result<void> parseGeometry(const element& geometry, const DocumentContext& ctx, JsonPath& path,
                           ParsedGeometry& out) {
    const std::size_t depth = path.depth();
    auto done = parseGeometryAt(geometry, ctx, ctx.vertices, ctx.appearance, path, out);
    path.truncate(depth);
    return done;
}

} // namespace citylod::cityjson
