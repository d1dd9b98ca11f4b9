#pragma once
// Renderer: draws uploaded models with lit, textured shading, a sky gradient and distance fog, into the
// platform's framebuffer. GPU-side models are opaque handles; everything here runs on the GL thread.
//
// Per frame: beginFrame() clears and draws the sky, draw() adds models, endFrame() returns the statistics
// (CPU time of the draw calls, GPU time from a timer query a few frames late, triangles, draws).

#include "citylod/core/Result.h"
#include "citylod/core/Scene.h"
#include "citylod/engine/OccludeeTree.h"
#include "citylod/engine/Camera.h"
#include "citylod/engine/Platform.h"
#include "citylod/engine/Section.h"

#include <limits>
#include <memory>
#include <optional>
#include <span>

namespace citylod {


struct RenderSettings {
    glm::vec3 sunDirection = glm::normalize(glm::vec3(0.35f, -0.55f, 0.76f));  // towards the sun, world frame
    glm::vec3 horizonColor{0.78f, 0.85f, 0.93f};  // linear; also the fog colour
    glm::vec3 zenithColor{0.30f, 0.50f, 0.82f};
    float fogDensity = 0.0f;  // per metre; 0 disables fog (exponential-squared falloff)
    bool wireframe = false;
    bool cullBackFaces = true;  // per material: doubleSided materials are never culled
    // With cullBackFaces: leave out whole facing classes that face away before drawing (FacingClasses.h;
    // same image, less vertex work). CITYLOD_FACING_CULL=0 in the environment turns it off everywhere.
    bool skipBackFacingClasses = true;
    bool textures = true;       // false draws every material in its flat colour
    SectionState section;       // section planes clip every draw; caps come from drawSectionCaps
};

struct FrameStats {
    double cpuMs = 0.0;                // CPU time between beginFrame and endFrame
    std::optional<double> gpuMs;       // GPU time of an earlier frame, when its query has finished
    std::size_t triangles = 0;            // handed to GL (back-face culling may still discard some)
    std::size_t backFacingTriangles = 0;  // left out before that: whole facing classes facing away (FacingClasses.h)
    std::size_t draws = 0;
    std::size_t runs = 0;                 // index runs drawn: glMultiDrawElements entries, a whole draw counts one
    std::size_t sectionCaps = 0;          // planes that drew a cap this frame
    std::size_t sectionOpenFeatures = 0;  // open features crossing a plane: cut without a cap
};

// Per-draw overrides (debug views). tint.rgb is a linear colour that replaces tint.a of the albedo
// (texture times base colour) before lighting, so shading stays visible (colour-by-level view).
struct DrawOptions {
    glm::vec4 tint{0.0f};
    // Screen-door cross-fade (CrossFade.h): below 1 the draw keeps only the pixels whose 4x4 Bayer
    // threshold b in (0, 1) is below coverage (or, with complement, at least 1 - coverage), so a node
    // fading in and one fading out with coverages summing to 1 share every pixel between them.
    float coverage = 1.0f;
    bool complement = false;
};

// A scene in GPU memory: one vertex array per primitive, textures with full mip chains.
class GpuModel {
public:
    GpuModel();
    ~GpuModel();
    GpuModel(GpuModel&&) noexcept;
    GpuModel& operator=(GpuModel&&) noexcept;
    GpuModel(const GpuModel&) = delete;
    GpuModel& operator=(const GpuModel&) = delete;

    std::size_t triangleCount() const;
    std::size_t gpuBytes() const;
    const Box3& bounds() const;
    // Boxes that together contain every triangle, with the index runs of each (occludeeTreeSortingIndices in
    // OccludeeTree.h), for occlusion tests and for drawing parts of the model (drawRuns).
    const OccludeeTree& occludees() const;

    struct Impl;
    Impl& impl() { return *impl_; }
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

// A scene made ready for the GPU off the GL thread: vertices interleaved, closed features marked for the
// section caps, images expanded to RGBA with their full mip chain (box filter in linear light, as GL's
// sRGB mipmap generation does). Making one touches no GL, so streaming workers call Renderer::prepare and
// the GL thread's Renderer::upload only copies bytes: the 60,000-building district's root tile (567,420
// triangles, a 1024^2 atlas) cost the render thread 1.1 s when all of this happened there.
class PreparedModel {
public:
    PreparedModel();
    ~PreparedModel();
    PreparedModel(PreparedModel&&) noexcept;
    PreparedModel& operator=(PreparedModel&&) noexcept;
    // GPU bytes the upload will occupy (vertex and index buffers, textures with mip chains).
    std::size_t gpuBytes() const;
    // Leading texture levels left out by prepare()'s maxPixelsPerMetre, summed over the textures.
    std::size_t trimmedTextureLevels() const;

    struct Impl;
    Impl& impl() { return *impl_; }
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

class Renderer {
public:
    static Result<Renderer> create();
    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;
    ~Renderer();

    // Uploads a scene. Materials whose texture is empty draw flat (the reader already warned).
    GpuModel upload(const Scene& scene) const;
    // The CPU half of upload(scene): any thread, no GL context needed. Triangles that sample their texture
    // at one point (isPointUvTriangle) are drawn with that colour as a vertex colour. maxPixelsPerMetre:
    // the most screen pixels per metre of surface the model will be drawn at (LodSelector's
    // maxPixelsPerMetre; infinity when unbounded); each texture then leaves out the leading levels so
    // small a model never samples (unneededMipLevels, TextureLevels.h), so streaming copies and keeps
    // only what can be seen.
    static PreparedModel prepare(const Scene& scene, double maxPixelsPerMetre = std::numeric_limits<double>::infinity());
    // The GL half: creates buffers and textures from a prepared scene (GL thread).
    GpuModel upload(PreparedModel&& prepared) const;

    void beginFrame(unsigned framebuffer, Extent extent, const Camera& camera, const RenderSettings& settings);
    void draw(const GpuModel& model);
    void draw(const GpuModel& model, const DrawOptions& options);
    // Draws parts of a model: runsPerPrimitive[p] are index runs of its primitive p (from the model's
    // occludee tree, OccludeeTree.h), one glMultiDrawElements per primitive that has runs. Counts the
    // triangles drawn and one draw per primitive drawn. Both draw and drawRuns leave out the facing
    // classes of a back-face-culled primitive that face away from the eye (cutBackFacingClasses,
    // FacingClasses.h: GL would cull them all); CITYLOD_FACING_CULL=0 keeps them.
    void drawRuns(const GpuModel& model, std::span<const std::vector<IndexRun>> runsPerPrimitive,
                  const DrawOptions& options);
    // Line segments between consecutive pairs of world points (double; made eye-relative before they
    // become float), depth-tested, one colour (linear). For bounding-volume debug views. Call between
    // beginFrame and endFrame; the vertex buffer is reused across frames (it only grows).
    // overlay = true (section handles, SectionGizmo.h): not clipped by the section planes (an outline lies
    // on its own plane) and drawn over everything (depth test always passes; depth is written so the sky,
    // drawn last, leaves them), so a handle behind a building can still be seen and grabbed.
    void drawLines(std::span<const glm::dvec3> segmentEnds, const glm::vec3& color, bool overlay = false);
    // Section caps (SectionCaps.h) for the planes of this frame's RenderSettings::section, over the given
    // models (those drawn this frame; each is tested against each plane). Call after the models, before
    // endFrame. Errors (an id target that cannot be created) are returned; the frame stays valid.
    Result<void> drawSectionCaps(std::span<const GpuModel* const> models);
    // Depth of what was drawn so far this frame, for occlusion culling (OcclusionBuffer.h): width*height
    // window-space depths in [0, 1], bottom row first, into `out` (resized). It waits for the GPU to finish
    // the draws so far. False, with `out` untouched, when the framebuffer is multisampled (its depth
    // cannot be read directly) or has no depth. clipFromWorld() is the matrix the depth was drawn with.
    bool readDepth(std::vector<float>& out);
    glm::dmat4 clipFromWorld() const;
    Extent frameExtent() const;  // of the current frame (beginFrame's extent)
    // Anisotropic filtering of uploaded textures (1: none). It samples finer levels than isotropic
    // filtering, by up to this factor in texels per pixel, so texture trimming widens its bound by it.
    float maxAnisotropy() const;
    FrameStats endFrame();
    // Waits for the GPU to finish and returns the GPU time of every frame still in flight, newest last.
    std::optional<double> finishAndCollectGpuTime();

private:
    Renderer();
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace citylod
