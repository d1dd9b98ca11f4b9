// Shell building blocks: boxes, textured walls, window openings and ledges (see Shapes.h).

#include "generate/Shapes.h"

#include <algorithm>
#include <array>

namespace citylod::gen::detail {

void addBox(std::vector<GenSurface>& shell, const glm::dvec3& o, const glm::dvec3& a1, const glm::dvec3& a2,
            const glm::dvec3& a3, SemanticClass side, SemanticClass top, SemanticClass bottom, int material) {
    auto p = [&](int i, int j, int k) { return o + double(i) * a1 + double(j) * a2 + double(k) * a3; };
    shell.push_back(makeFace({p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0)}, bottom, material));
    shell.push_back(makeFace({p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1)}, top, material));
    shell.push_back(makeFace({p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1)}, side, material));
    shell.push_back(makeFace({p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), p(1, 1, 0)}, side, material));
    shell.push_back(makeFace({p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0)}, side, material));
    shell.push_back(makeFace({p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1)}, side, material));
}

void addWall(std::vector<GenSurface>& shell, const WallFrame& f, const std::vector<std::vector<glm::dvec2>>& sz,
             int texture, int material) {
    GenSurface s;
    s.semantic = SemanticClass::Wall;
    s.material = material;
    s.texture = texture;
    const glm::dvec2 m = texture >= 0 ? textureMetres(texture) : glm::dvec2(1.0);
    for (const auto& ring : sz) {
        Ring3 r;
        std::vector<glm::dvec2> uv;
        for (const auto& p : ring) {
            r.push_back(f.at(p.x, p.y));
            uv.push_back({(f.s0 + p.x) / m.x, p.y / m.y});
        }
        s.rings.push_back(std::move(r));
        if (texture >= 0) s.uvs.push_back(std::move(uv));
    }
    shell.push_back(std::move(s));
}

bool addWallWithWindows(std::vector<GenSurface>& shell, const WallFrame& f, double len, double h, double storeyHeight,
                        int texture, int material) {
    const int bays = int(len / 3.0);
    const int storeys = int(h / storeyHeight + 1e-6);
    if (bays < 1 || storeys < 1 || len < 2.5) return false;
    const double bay = len / bays;
    const double ww = std::min(1.3, 0.45 * bay), wh = std::min(1.6, 0.5 * storeyHeight), depth = 0.15;
    std::vector<std::vector<glm::dvec2>> rings = {{{0, 0}, {len, 0}, {len, h}, {0, h}}};
    const glm::dvec3 in = -f.normal() * depth;  // recess into the building
    const int glass = glassMaterial();
    for (int k = 0; k < storeys; ++k) {
        const double z0 = k * storeyHeight + 0.3 * storeyHeight, z1 = z0 + wh;
        if (z1 > h - 0.2) break;
        for (int j = 0; j < bays; ++j) {
            const double s0 = (j + 0.5) * bay - ww / 2, s1 = s0 + ww;
            rings.push_back({{s0, z0}, {s0, z1}, {s1, z1}, {s1, z0}});  // hole: clockwise in (s, z)
            const std::array<glm::dvec2, 4> ccw = {glm::dvec2{s0, z0}, glm::dvec2{s1, z0}, glm::dvec2{s1, z1},
                                                   glm::dvec2{s0, z1}};
            Ring3 pane;
            for (const auto& c : ccw) pane.push_back(f.at(c.x, c.y) + in);
            shell.push_back(makeFace(std::move(pane), SemanticClass::Window, glass));
            for (int e = 0; e < 4; ++e) {
                const glm::dvec2 p = ccw[std::size_t(e)], q = ccw[std::size_t((e + 1) % 4)];
                shell.push_back(makeFace({f.at(p.x, p.y), f.at(q.x, q.y), f.at(q.x, q.y) + in, f.at(p.x, p.y) + in},
                                         SemanticClass::Wall, material));
            }
        }
    }
    addWall(shell, f, rings, texture, material);
    return true;
}

void addLedges(std::vector<std::vector<GenSurface>>& solids, const WallFrame& f, double len, double h,
               double storeyHeight, int material) {
    if (len < 2.0) return;
    const double out = 0.25, thick = 0.18;
    const glm::dvec3 n = f.normal(), t{f.t.x, f.t.y, 0.0}, up{0, 0, 1};
    std::vector<double> levels;
    for (double z = storeyHeight; z < h - 0.5; z += storeyHeight) levels.push_back(z - thick / 2);
    levels.push_back(h - thick - 0.05);  // cornice under the eaves
    for (double z : levels) {
        std::vector<GenSurface> box;
        // (t, -n, up) is right-handed; start out in front of the wall and come back to it.
        addBox(box, f.at(0, z) + n * out, t * len, -n * out, up * thick, SemanticClass::Wall,
               SemanticClass::OuterFloor, SemanticClass::OuterCeiling, material);
        solids.push_back(std::move(box));
    }
}

void setRoofUvs(GenSurface& s, int texture, double offset) {
    if (s.rings.empty() || s.rings[0].size() < 3) return;
    const Ring3& r = s.rings[0];
    glm::dvec3 n{0.0};
    for (std::size_t i = 0; i < r.size(); ++i) {
        const glm::dvec3 &p = r[i], &q = r[(i + 1) % r.size()];
        n += glm::dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
    }
    n = glm::normalize(n);
    const glm::dvec3 ex = glm::normalize(r[1] - r[0]), ey = glm::cross(n, ex);
    const glm::dvec2 m = textureMetres(texture);
    s.texture = texture;
    s.uvs.clear();
    for (const auto& ring : s.rings) {
        std::vector<glm::dvec2> uv;
        for (const auto& p : ring) uv.push_back({glm::dot(p - r[0], ex) / m.x + offset, glm::dot(p - r[0], ey) / m.y + offset});
        s.uvs.push_back(std::move(uv));
    }
}

} // namespace citylod::gen::detail
