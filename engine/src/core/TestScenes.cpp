#include "citylod/core/TestScenes.h"

#include <array>

namespace citylod {
namespace {

// 8x8 checker of two greens: visibly a texture, and its mean colour differs from the flat fallback.
Image checkerTexture() {
    Image img = makeImage(64, 64, 4, 255);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const bool dark = ((x / 8) + (y / 8)) % 2 == 0;
            std::uint8_t* p = img.at(x, y);
            p[0] = dark ? 70 : 150;
            p[1] = dark ? 110 : 190;
            p[2] = dark ? 60 : 110;
        }
    return img;
}

// Brick courses: red-brown rows with light mortar lines, so the textured box is recognisable.
Image brickTexture() {
    Image img = makeImage(64, 64, 4, 255);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const int row = y / 8;
            const int xs = (x + (row % 2) * 8) % 16;
            const bool mortar = (y % 8 == 0) || xs == 0;
            std::uint8_t* p = img.at(x, y);
            p[0] = mortar ? 220 : 170;
            p[1] = mortar ? 215 : 70;
            p[2] = mortar ? 200 : 45;
        }
    return img;
}

// Axis-aligned box [lo, hi] with outward faces, UVs scaled so a texture repeats every `uvScale` metres.
MeshPrimitive makeBox(glm::dvec3 lo, glm::dvec3 hi, int material, float uvScale) {
    MeshPrimitive p;
    p.origin = 0.5 * (lo + hi);
    const glm::vec3 h = glm::vec3(0.5 * (hi - lo));
    struct Face { glm::vec3 n, u, v; };
    const std::array<Face, 6> faces{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                     {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}},
                                     {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}},
                                     {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                     {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},
                                     {{0, 0, -1}, {1, 0, 0}, {0, -1, 0}}}};
    for (const Face& f : faces) {
        const auto base = std::uint32_t(p.positions.size());
        const glm::vec3 c = f.n * h;
        const glm::vec3 du = f.u * h, dv = f.v * h;
        const float su = 2.0f * glm::length(du) / uvScale, sv = 2.0f * glm::length(dv) / uvScale;
        const std::array<glm::vec2, 4> st{{{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
        const std::array<glm::vec3, 4> corners{c - du - dv, c + du - dv, c + du + dv, c - du + dv};
        for (int k = 0; k < 4; ++k) {
            p.positions.push_back(corners[std::size_t(k)]);
            p.normals.push_back(f.n);
            p.uvs.push_back({st[std::size_t(k)].x * su, st[std::size_t(k)].y * sv});
        }
        p.indices.insert(p.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    p.material = material;
    return p;
}

} // namespace

Scene makeBoxesScene() {
    Scene s;
    s.textures.push_back({"builtin checker", checkerTexture()});
    s.textures.push_back({"builtin brick", brickTexture()});
    s.materials.push_back({"ground", glm::vec4(1.0f), 0, false});
    s.materials.push_back({"brick", glm::vec4(1.0f), 1, false});
    s.materials.push_back({"red", glm::vec4(0.85f, 0.2f, 0.15f, 1.0f), -1, false});
    s.materials.push_back({"blue", glm::vec4(0.2f, 0.35f, 0.85f, 1.0f), -1, false});
    s.materials.push_back({"yellow", glm::vec4(0.9f, 0.8f, 0.2f, 1.0f), -1, false});
    s.materials.push_back({"white", glm::vec4(0.9f, 0.9f, 0.9f, 1.0f), -1, false});

    // Ground: a thin slab so it is a closed solid like everything else.
    s.primitives.push_back(makeBox({-20, -20, -0.2}, {20, 20, 0}, 0, 5.0f));
    s.primitives.push_back(makeBox({-12, -10, 0}, {-4, -2, 9}, 1, 2.0f));
    s.primitives.push_back(makeBox({2, -12, 0}, {8, -6, 4}, 2, 1.0f));
    s.primitives.push_back(makeBox({4, 2, 0}, {12, 8, 14}, 3, 1.0f));
    s.primitives.push_back(makeBox({-10, 5, 0}, {-5, 12, 6}, 4, 1.0f));
    s.primitives.push_back(makeBox({-2, -2, 0}, {1, 1, 20}, 5, 1.0f));
    s.recomputeBounds();
    return s;
}

} // namespace citylod
