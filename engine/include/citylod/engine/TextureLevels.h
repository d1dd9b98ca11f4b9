#pragma once
// Texture levels a surface never samples (Renderer::prepare leaves them out), and triangles that sample
// a texture at a single point (drawn with a vertex colour instead, so leaving levels out keeps them).
//
// Why: an inner node of the tile tree is drawn only while its projected size stays under the refinement
// threshold (LodSelector rule 4, maxPixelsPerMetre there), so the finest levels of its atlas are never
// sampled. On the 60,000-building district those levels were three quarters of the resident bytes, and
// the render thread's texture uploads (llvmpipe zeroes each new texture) were what real-time playback
// waited for (docs/benchmarks.md, session 7).
//
// GL picks a level from the screen derivatives of the texel coordinates (ρ, texels per pixel, the longer
// of the two screen-axis derivatives; level log2 ρ). The functions here bound ρ from the texture's side
// (texels per metre of surface) given the screen's (pixels per metre of surface).

#include "citylod/core/Scene.h"

#include <cstddef>

namespace citylod {

// A triangle whose three UVs lie within this many level-0 texels of each other samples one point of the
// texture at every distance (its derivatives are ~0, so GL magnifies level 0): the atlas builder colours
// surfaces that way (a flat cell). Such triangles are drawn with a vertex colour (Renderer::prepare).
constexpr double kPointUvTexels = 1.0 / 16.0;

// Whether the triangle at indices[first .. first + 3) of `primitive` has point UVs (kPointUvTexels) in
// a width x height texture. False for a primitive without UVs or an index out of range.
bool isPointUvTriangle(const MeshPrimitive& primitive, std::size_t first, int width, int height);

// The sparsest texel density of scene texture `texture` (level 0), in texels per metre of surface, over
// the triangles whose material samples it: per triangle, the root mean square of the two singular values
// of the linear map from the triangle's plane (metres) to texel coordinates. For any view, GL's ρ for a
// triangle is at least that value over the surface's pixels per metre in its densest screen direction
// (ρ ≥ |A J|_F / √2 ≥ |A|_F σmin(J) / √2), so a triangle seen at no more than P pixels per metre never
// samples a level finer than log2(density / P). Triangles with point UVs (drawn with a vertex colour)
// and triangles without area are skipped; +infinity when no triangle is left.
double sparsestTexelsPerMetre(const Scene& scene, int texture);

// How many leading levels of a mip chain of `levels` levels, level 0 at `texelsPerMetre`, a surface drawn
// at no more than `maxPixelsPerMetre` never samples, keeping one level of margin: level L goes while
// level L + 1 still has at least twice the texels per metre the screen can show, so the new base level is
// sampled only where the screen density exceeds the bound twofold (it covers the 1 / cos θ of off-axis
// surfaces, 1.5 at the corner of a 60° 16:9 view). 0 for an unbounded, non-positive or NaN bound or a
// density of 0; at most levels - 1, so a level always stays.
int unneededMipLevels(double texelsPerMetre, double maxPixelsPerMetre, int levels);

// A trimmed chain keeps its base level's short side at least this long: GL sizes level L of the trimmed
// chain from its base (floor halving), which for a short odd side drifts from the untrimmed level and
// shifts the chosen level by up to a quarter level; at 32 texels the drift stays under 1.5 %.
constexpr int kMinTrimmedTextureSide = 32;

} // namespace citylod
