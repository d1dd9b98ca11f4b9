// Texture levels a surface never samples: the contract is in citylod/engine/TextureLevels.h. The level
// selection it bounds is GL 4.5 core §8.14.1 (scale factor ρ and level of detail λ = log2 ρ).
#include "citylod/engine/TextureLevels.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace citylod {

bool isPointUvTriangle(const MeshPrimitive& p, std::size_t first, int width, int height) {
    if (p.uvs.size() != p.positions.size() || first + 3 > p.indices.size())
        return false;
    const std::uint32_t a = p.indices[first], b = p.indices[first + 1], c = p.indices[first + 2];
    if (a >= p.uvs.size() || b >= p.uvs.size() || c >= p.uvs.size()) return false;
    const glm::dvec2 size(std::max(width, 1), std::max(height, 1));
    const glm::dvec2 ua = glm::dvec2(p.uvs[a]) * size, ub = glm::dvec2(p.uvs[b]) * size, uc = glm::dvec2(p.uvs[c]) * size;
    const auto near = [](glm::dvec2 x, glm::dvec2 y) {
        return std::abs(x.x - y.x) <= kPointUvTexels && std::abs(x.y - y.y) <= kPointUvTexels;
    };
    return near(ua, ub) && near(ua, uc) && near(ub, uc);
}

double sparsestTexelsPerMetre(const Scene& scene, int texture) {
    double sparsest = std::numeric_limits<double>::infinity();
    if (texture < 0 || std::size_t(texture) >= scene.textures.size()) return sparsest;
    const Image& image = scene.textures[std::size_t(texture)].image;
    const glm::dvec2 size(std::max(image.width, 1), std::max(image.height, 1));
    for (const MeshPrimitive& p : scene.primitives) {
        if (p.material < 0 || std::size_t(p.material) >= scene.materials.size() ||
            scene.materials[std::size_t(p.material)].texture != texture || p.uvs.size() != p.positions.size())
            continue;
        for (std::size_t t = 0; t + 3 <= p.indices.size(); t += 3) {
            const std::uint32_t a = p.indices[t], b = p.indices[t + 1], c = p.indices[t + 2];
            if (a >= p.positions.size() || b >= p.positions.size() || c >= p.positions.size()) continue;
            if (isPointUvTriangle(p, t, image.width, image.height)) continue;
            // Edges in metres (E = [e1 e2], 3x2) and in texels (T = [t1 t2], 2x2). The map A from the plane
            // satisfies A E = T, so |A|_F² = trace(T G⁻¹ Tᵀ) with the Gram matrix G = Eᵀ E.
            const glm::dvec3 e1 = glm::dvec3(p.positions[b] - p.positions[a]), e2 = glm::dvec3(p.positions[c] - p.positions[a]);
            const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
            const double det = g11 * g22 - g12 * g12;
            if (!(det > 1e-12 * std::max(g11 * g22, 1e-30))) continue;  // no area (or a sliver at float noise)
            const glm::dvec2 t1 = glm::dvec2(p.uvs[b] - p.uvs[a]) * size, t2 = glm::dvec2(p.uvs[c] - p.uvs[a]) * size;
            // G⁻¹ = [g22 -g12; -g12 g11] / det; trace(T G⁻¹ Tᵀ) = Σ_rows r G⁻¹ rᵀ over T's rows r.
            double frob2 = 0.0;
            for (int row = 0; row < 2; ++row) {
                const double x = t1[row], y = t2[row];
                frob2 += (x * x * g22 - 2.0 * x * y * g12 + y * y * g11) / det;
            }
            sparsest = std::min(sparsest, std::sqrt(std::max(frob2, 0.0) / 2.0));
        }
    }
    return sparsest;
}

int unneededMipLevels(double texelsPerMetre, double maxPixelsPerMetre, int levels) {
    if (!(maxPixelsPerMetre > 0.0) || !std::isfinite(maxPixelsPerMetre) || !(texelsPerMetre > 0.0)) return 0;
    int skip = 0;
    while (skip + 1 < levels && texelsPerMetre / std::ldexp(1.0, skip + 1) >= 2.0 * maxPixelsPerMetre) ++skip;
    return skip;
}

} // namespace citylod
