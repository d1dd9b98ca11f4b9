// CityJSON 2.0 text of generated features (see Writer.h).
//
// Geometry per object: one shell -> "Solid" (boundaries [shell][surface][ring][vertex], semantics and
// material values [shell][surface], texture values [shell][surface][ring] = [texture, uv...] or [null]);
// several -> "MultiSolid" (one more level in front of each). Semantic surface objects are shared: one per
// class used by the geometry.

#include "generate/Writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <unordered_map>

namespace citylod::gen::detail {

namespace {

struct TripleHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& a) const {
        std::uint64_t h = std::uint64_t(a[0]) * 0x9E3779B97F4A7C15ull;
        h ^= std::uint64_t(a[1]) + 0x7F4A7C15ull + (h << 6) + (h >> 2);
        h ^= std::uint64_t(a[2]) + 0x165667B1ull + (h << 6) + (h >> 2);
        return std::size_t(h);
    }
};
struct PairHash {
    std::size_t operator()(const std::array<std::int64_t, 2>& a) const {
        return std::size_t(std::uint64_t(a[0]) * 0x9E3779B97F4A7C15ull ^ (std::uint64_t(a[1]) + 0x632BE59BD9B4E019ull));
    }
};

const char* semanticName(SemanticClass c) {
    switch (c) {
    case SemanticClass::Ground: return "GroundSurface";
    case SemanticClass::Wall: return "WallSurface";
    case SemanticClass::Roof: return "RoofSurface";
    case SemanticClass::Closure: return "ClosureSurface";
    case SemanticClass::Window: return "Window";
    case SemanticClass::Door: return "Door";
    case SemanticClass::InteriorWall: return "InteriorWallSurface";
    case SemanticClass::Floor: return "FloorSurface";
    case SemanticClass::Ceiling: return "CeilingSurface";
    case SemanticClass::OuterFloor: return "OuterFloorSurface";
    case SemanticClass::OuterCeiling: return "OuterCeilingSurface";
    default: return nullptr;
    }
}

std::int64_t q(double v, double scale) { return std::int64_t(std::llround(v * scale)); }

void appendIndex(std::string& out, std::uint64_t v) {
    char buf[24];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void appendMapped(std::string& out, int v, const std::vector<int>* map) {
    appendInt(out, map ? (*map)[std::size_t(v)] : v);
}

} // namespace

void appendInt(std::string& out, std::int64_t v) {
    char buf[24];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void appendFixed(std::string& out, double v, int decimals) {
    char buf[48];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    out.append(buf, r.ptr);
}

std::string jsonEscape(std::string_view s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        if (static_cast<unsigned char>(c) < 0x20) continue;
        o += c;
    }
    return o + "\"";
}

EncodedFeature encodeFeature(std::vector<GenObject> objects) {
    EncodedFeature e;
    std::unordered_map<std::array<std::int64_t, 3>, std::uint32_t, TripleHash> vmap;
    std::unordered_map<std::array<std::int64_t, 2>, std::uint32_t, PairHash> tmap;
    for (auto& o : objects)
        for (auto& solid : o.solids)
            for (auto& s : solid) {
                ++e.surfaces;
                if (s.texture >= 0) e.texturesUsed.push_back(s.texture);
                if (s.material >= 0) e.materialsUsed.push_back(s.material);
                for (std::size_t r = 0; r < s.rings.size(); ++r) {
                    for (std::size_t i = 0; i < s.rings[r].size(); ++i) {
                        const auto& p = s.rings[r][i];
                        const std::array<std::int64_t, 3> key{q(p.x, 1000), q(p.y, 1000), q(p.z, 1000)};
                        auto [it, inserted] = vmap.try_emplace(key, std::uint32_t(e.vertices.size()));
                        if (inserted) e.vertices.push_back(key);
                        e.vertexIndex.push_back(it->second);
                        if (s.texture >= 0) {
                            const auto& t = s.uvs[r][i];
                            const std::array<std::int64_t, 2> tk{q(t.x, 10000), q(t.y, 10000)};
                            auto [jt, ins] = tmap.try_emplace(tk, std::uint32_t(e.uvs.size()));
                            if (ins) e.uvs.push_back(tk);
                            e.uvIndex.push_back(jt->second);
                        }
                    }
                }
            }
    for (auto* v : {&e.texturesUsed, &e.materialsUsed}) {
        std::sort(v->begin(), v->end());
        v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    e.objects = std::move(objects);
    return e;
}

void appendCityObjects(std::string& out, const EncodedFeature& f, std::uint64_t vOff, std::uint64_t tOff,
                       const std::vector<int>* texMap, const std::vector<int>* matMap, bool& first) {
    std::size_t vc = 0, tc = 0;  // cursors into vertexIndex / uvIndex
    for (const auto& o : f.objects) {
        if (!first) out += ',';
        first = false;
        out += jsonEscape(o.id);
        out += ":{\"type\":\"";
        out += o.type;
        out += '"';
        if (!o.attributes.empty()) {
            out += ",\"attributes\":{";
            for (std::size_t i = 0; i < o.attributes.size(); ++i) {
                if (i) out += ',';
                out += jsonEscape(o.attributes[i].first);
                out += ':';
                out += o.attributes[i].second;
            }
            out += '}';
        }
        if (!o.parent.empty()) out += ",\"parents\":[" + jsonEscape(o.parent) + "]";
        if (!o.children.empty()) {
            out += ",\"children\":[";
            for (std::size_t i = 0; i < o.children.size(); ++i) out += (i ? "," : "") + jsonEscape(o.children[i]);
            out += ']';
        }
        if (o.solids.empty()) {
            out += '}';
            continue;
        }
        const bool multi = o.solids.size() > 1;
        out += ",\"geometry\":[{\"type\":\"";
        out += multi ? "MultiSolid" : "Solid";
        out += "\",\"lod\":\"" + o.lod + "\",\"boundaries\":[";
        // Boundaries, and the per-surface lists collected on the way.
        std::vector<SemanticClass> classes;
        bool anyTexture = false;
        for (std::size_t si = 0; si < o.solids.size(); ++si) {
            out += si ? "," : "";
            out += multi ? "[[" : "[";
            for (std::size_t k = 0; k < o.solids[si].size(); ++k) {
                const GenSurface& s = o.solids[si][k];
                out += k ? ",[" : "[";
                for (std::size_t r = 0; r < s.rings.size(); ++r) {
                    out += r ? ",[" : "[";
                    for (std::size_t i = 0; i < s.rings[r].size(); ++i) {
                        if (i) out += ',';
                        appendIndex(out, vOff + f.vertexIndex[vc++]);
                    }
                    out += ']';
                }
                out += ']';
                anyTexture |= s.texture >= 0;
                if (semanticName(s.semantic) && std::find(classes.begin(), classes.end(), s.semantic) == classes.end())
                    classes.push_back(s.semantic);
            }
            out += multi ? "]]" : "]";
        }
        out += ']';
        // Semantics.
        out += ",\"semantics\":{\"surfaces\":[";
        for (std::size_t i = 0; i < classes.size(); ++i) {
            out += i ? ",{\"type\":\"" : "{\"type\":\"";
            out += semanticName(classes[i]);
            out += "\"}";
        }
        out += "],\"values\":[";
        for (std::size_t si = 0; si < o.solids.size(); ++si) {
            out += si ? "," : "";
            out += multi ? "[[" : "[";
            for (std::size_t k = 0; k < o.solids[si].size(); ++k) {
                if (k) out += ',';
                const auto it = std::find(classes.begin(), classes.end(), o.solids[si][k].semantic);
                if (it == classes.end()) out += "null";
                else appendInt(out, it - classes.begin());
            }
            out += multi ? "]]" : "]";
        }
        out += "]}";
        // Material.
        out += ",\"material\":{\"colour\":{\"values\":[";
        for (std::size_t si = 0; si < o.solids.size(); ++si) {
            out += si ? "," : "";
            out += multi ? "[[" : "[";
            for (std::size_t k = 0; k < o.solids[si].size(); ++k) {
                if (k) out += ',';
                const int m = o.solids[si][k].material;
                if (m < 0) out += "null";
                else appendMapped(out, m, matMap);
            }
            out += multi ? "]]" : "]";
        }
        out += "]}}";
        // Texture.
        if (anyTexture) {
            out += ",\"texture\":{\"rgbTexture\":{\"values\":[";
            for (std::size_t si = 0; si < o.solids.size(); ++si) {
                out += si ? "," : "";
                out += multi ? "[[" : "[";
                for (std::size_t k = 0; k < o.solids[si].size(); ++k) {
                    const GenSurface& s = o.solids[si][k];
                    out += k ? ",[" : "[";
                    for (std::size_t r = 0; r < s.rings.size(); ++r) {
                        out += r ? ",[" : "[";
                        if (s.texture < 0) {
                            out += "null";
                        } else {
                            appendMapped(out, s.texture, texMap);
                            for (std::size_t i = 0; i < s.rings[r].size(); ++i) {
                                out += ',';
                                appendIndex(out, tOff + f.uvIndex[tc++]);
                            }
                        }
                        out += ']';
                    }
                    out += ']';
                }
                out += multi ? "]]" : "]";
            }
            out += "]}}";
        }
        out += "}]}";
    }
}

void appendVertices(std::string& out, const EncodedFeature& f, bool& first) {
    for (const auto& v : f.vertices) {
        out += first ? "[" : ",[";
        first = false;
        appendInt(out, v[0]);
        out += ',';
        appendInt(out, v[1]);
        out += ',';
        appendInt(out, v[2]);
        out += ']';
    }
}

void appendUvs(std::string& out, const EncodedFeature& f, bool& first) {
    for (const auto& t : f.uvs) {
        out += first ? "[" : ",[";
        first = false;
        appendFixed(out, double(t[0]) / 10000.0, 4);
        out += ',';
        appendFixed(out, double(t[1]) / 10000.0, 4);
        out += ']';
    }
}

void appendMaterial(std::string& out, const MaterialDef& m) {
    out += "{\"name\":" + jsonEscape(m.name) + ",\"diffuseColor\":[";
    for (int k = 0; k < 3; ++k) {
        if (k) out += ',';
        appendFixed(out, double(m.diffuse[k]), 4);
    }
    out += "],\"transparency\":";
    appendFixed(out, double(m.transparency), 2);
    out += ",\"isSmooth\":false}";
}

void appendTexture(std::string& out, const StyleTexture& t) {
    out += "{\"type\":\"PNG\",\"image\":" + jsonEscape(t.file) + ",\"wrapMode\":\"wrap\",\"textureType\":\"specific\"}";
}

} // namespace citylod::gen::detail
