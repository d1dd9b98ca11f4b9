#pragma once
// GPU section caps (internal to the renderer). Per section plane, over the drawn models that cross it:
//   1. id pass     (own framebuffer): the crossing meshes clipped by this plane only, both faces, depth
//                  tested; each fragment writes the cap class its facing and surface class give
//                  (capClass in Section.h), so the nearest surface behind the plane names the volume cut.
//   2. stencil pass (the frame's framebuffer): the same meshes, no depth test, no colour; front faces
//                  increment, back faces decrement (wrapping). Behind the plane, every closed volume that
//                  contains the pixel's plane point is left once more than it is entered, so the count is
//                  the number of volumes containing the point: non-zero = inside (nested rooms inside a
//                  building give 2, which parity would call "outside"). Closed features that face
//                  inward (negative signed volume) are counted in a second draw with swapped operations.
//   3. cap          a quad on the plane where the stencil is non-zero, clipped by the other planes, depth
//                  tested and written (the plane's depth), coloured by the id under the pixel and hatched
//                  in plane space. The stencil is cleared for the next plane.
// Vertices of open features (closedFeatureVertices) are discarded in 1 and 2: their cut shows without a cap.

#include "../gl/Buffer.h"
#include "../gl/Framebuffer.h"
#include "../gl/Program.h"
#include "../gl/VertexArray.h"
#include "GpuModelImpl.h"
#include "citylod/engine/Section.h"

#include <optional>
#include <span>

namespace citylod {

struct SectionFrame {
    unsigned framebuffer = 0;
    Extent extent;
    glm::dvec3 eye{0.0};
    glm::dmat4 rotationView{1.0};
    glm::mat4 projection{1.0f};
};

struct SectionCapStats {
    std::size_t capsDrawn = 0;      // planes that drew a cap
    std::size_t modelsCounted = 0;  // model draws in stencil passes
    std::size_t openFeatures = 0;   // open features among the crossing models (drawn without caps)
    std::size_t draws = 0;
};

class SectionCaps {
public:
    static Result<SectionCaps> create();
    // Draws the caps of every plane of `section` for the models that cross it. GL state on return: depth
    // test on (LESS), depth writes on, stencil test off, colour writes on, the frame's framebuffer bound.
    Result<SectionCapStats> draw(const SectionFrame& frame, const SectionState& section,
                                 std::span<const GpuModel* const> models);

    // Plane n·x + d in the view frame of `frame` (what the shaders' uClipPlanes hold).
    static glm::vec4 viewPlane(const SectionFrame& frame, const Plane& plane);

private:
    Result<void> ensureIdTarget(Extent extent);
    void drawModel(const gl::Program& program, const SectionFrame& frame, const GpuModel& model) const;

    gl::Program id_, cap_;
    std::optional<gl::Framebuffer> idTarget_;
    gl::VertexArray quadVao_;
    gl::Buffer quadBuffer_;
};

} // namespace citylod
