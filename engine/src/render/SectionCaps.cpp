// GPU section caps: id pass, stencil count pass and cap quad per plane (order and why: SectionCaps.h).
// The capping idea is the classic stencil method for closed solids; the semantics of the cut (seed 004
// §3.5: a profile inherits the class of the volumetric feature it cuts) come from the id pass.
#include "SectionCaps.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace citylod {

Result<SectionCaps> SectionCaps::create() {
    SectionCaps c;
    auto id = gl::Program::fromEmbedded({"section_id.vert", "section_id.frag"});
    if (!id) return id.error();
    auto cap = gl::Program::fromEmbedded({"cap.vert", "cap.frag"});
    if (!cap) return cap.error();
    c.id_ = std::move(*id);
    c.cap_ = std::move(*cap);
    for (int s = 0; s < kSemanticClassCount; ++s) {
        const std::string i = "[" + std::to_string(s) + "]";
        c.id_.set(("uCapClassBack" + i).c_str(), int(capClass(SemanticClass(s), true)));
        c.id_.set(("uCapClassFront" + i).c_str(), int(capClass(SemanticClass(s), false)));
        c.cap_.set(("uCapColors" + i).c_str(), capColor(SemanticClass(s)));
    }
    c.cap_.set("uIdTexture", 0);
    c.quadVao_ = gl::VertexArray::create();
    c.quadBuffer_ = gl::Buffer::create({}, 4 * 5 * sizeof(float), true);
    c.quadVao_.attribute(0, 0, c.quadBuffer_, 3, 5 * sizeof(float), 0);
    c.quadVao_.attribute(1, 0, c.quadBuffer_, 2, 5 * sizeof(float), 3 * sizeof(float));
    return c;
}

glm::vec4 SectionCaps::viewPlane(const SectionFrame& frame, const Plane& plane) {
    // view = R (world - eye)  =>  n·world + d = (R n)·view + (n·eye + d).
    const glm::dvec3 n = glm::dmat3(frame.rotationView) * plane.normal;
    return glm::vec4(glm::vec3(n), float(glm::dot(plane.normal, frame.eye) + plane.d));
}

Result<void> SectionCaps::ensureIdTarget(Extent extent) {
    if (idTarget_ && idTarget_->width() == extent.width && idTarget_->height() == extent.height) return {};
    auto fb = gl::Framebuffer::create(extent.width, extent.height);
    if (!fb) return makeError(fb.error().code, "section id target: " + fb.error().message);
    idTarget_ = std::move(*fb);
    return {};
}

void SectionCaps::drawModel(const gl::Program& program, const SectionFrame& frame, const GpuModel& model) const {
    for (const GpuPrimitive& p : model.impl().primitives) {
        if (!p.anyCapable) continue;
        program.set("uModelView", glm::mat4(glm::translate(frame.rotationView, p.origin - frame.eye)));
        p.vao.bind();
        glDrawElements(GL_TRIANGLES, p.indexCount, GL_UNSIGNED_INT, nullptr);
    }
}

Result<SectionCapStats> SectionCaps::draw(const SectionFrame& frame, const SectionState& section,
                                          std::span<const GpuModel* const> models) {
    SectionCapStats st;
    if (!section.caps || section.planes.empty() || frame.extent.width <= 0 || frame.extent.height <= 0) return st;
    if (auto ok = ensureIdTarget(frame.extent); !ok) return ok.error();
    std::vector<const GpuModel*> crossing;
    id_.set("uProjection", frame.projection);
    id_.set("uClipCount", 1);
    cap_.set("uProjection", frame.projection);
    cap_.set("uRotationView", glm::mat4(frame.rotationView));
    cap_.set("uHatching", section.hatching ? 1 : 0);
    cap_.set("uHatchSpacing", std::max(section.hatchSpacing, 1e-3f));
    const int planeCount = int(std::min<std::size_t>(section.planes.size(), kMaxSectionPlanes));

    for (int pi = 0; pi < planeCount; ++pi) {
        const Plane& plane = section.planes[std::size_t(pi)];
        crossing.clear();
        Box3 extent;
        for (const GpuModel* m : models) {
            if (!m || classify(plane, m->bounds()) != PlaneSide::Crossing) continue;
            if (entirelyCut(section.planes, Sphere{m->bounds().center(), m->bounds().radius()})) continue;
            crossing.push_back(m);
            extent.extend(m->bounds());
            st.openFeatures += m->impl().openFeatures;
        }
        if (crossing.empty()) continue;
        const glm::vec4 vp = viewPlane(frame, plane);

        // 1. Id pass into the own target: nearest surface behind the plane, per pixel.
        glBindFramebuffer(GL_FRAMEBUFFER, idTarget_->id());
        glViewport(0, 0, frame.extent.width, frame.extent.height);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthMask(GL_TRUE);
        glClearColor(0, 0, 0, 0);
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDisable(GL_STENCIL_TEST);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        for (int k = 0; k < kMaxSectionPlanes; ++k) glDisable(GLenum(GL_CLIP_DISTANCE0 + k));
        glEnable(GL_CLIP_DISTANCE0);
        id_.use();
        id_.set("uClipPlanes[0]", vp);
        id_.set("uOrientationPass", 0);
        for (const GpuModel* m : crossing) drawModel(id_, frame, *m);
        st.draws += crossing.size();

        // 2. Stencil count in the frame's buffer: +1 front, -1 back, every fragment (no depth test).
        glBindFramebuffer(GL_FRAMEBUFFER, frame.framebuffer);
        glViewport(0, 0, frame.extent.width, frame.extent.height);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        glDepthMask(GL_FALSE);
        glDisable(GL_DEPTH_TEST);
        glEnable(GL_STENCIL_TEST);
        glStencilMask(0xFF);
        glClearStencil(0);
        glClear(GL_STENCIL_BUFFER_BIT);
        glStencilFunc(GL_ALWAYS, 0, 0xFF);
        glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_INCR_WRAP, GL_INCR_WRAP);
        glStencilOpSeparate(GL_BACK, GL_KEEP, GL_DECR_WRAP, GL_DECR_WRAP);
        id_.set("uOrientationPass", 1);
        for (const GpuModel* m : crossing) drawModel(id_, frame, *m);
        st.modelsCounted += crossing.size();
        st.draws += crossing.size();
        // Inward-facing closed features count with swapped operations, so each still adds +1 inside it.
        bool anyInward = false;
        for (const GpuModel* m : crossing)
            for (const GpuPrimitive& p : m->impl().primitives) anyInward = anyInward || p.anyInward;
        if (anyInward) {
            glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_DECR_WRAP, GL_DECR_WRAP);
            glStencilOpSeparate(GL_BACK, GL_KEEP, GL_INCR_WRAP, GL_INCR_WRAP);
            id_.set("uOrientationPass", 2);
            for (const GpuModel* m : crossing) drawModel(id_, frame, *m);
            st.draws += crossing.size();
        }

        // 3. The cap: a quad on the plane covering the crossing models, clipped by the other planes.
        glm::dvec3 u, v;
        planeBasis(plane, u, v);
        const glm::dvec3 c = extent.center();
        const glm::dvec3 onPlane = c - plane.normal * plane.signedDistance(c);
        const double r = extent.radius() + 1.0;
        // Hatch coordinates: metres along u, v from a point fixed on the plane (the projection of the
        // world origin), reduced modulo the hatch period in double so floats keep their precision.
        const double period = double(std::max(section.hatchSpacing, 1e-3f));
        const double s0 = std::fmod(glm::dot(onPlane, u), period), t0 = std::fmod(glm::dot(onPlane, v), period);
        std::array<float, 20> quad{};
        const int corners[4][2] = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
        for (int k = 0; k < 4; ++k) {
            const double a = corners[k][0] * r, b = corners[k][1] * r;
            const glm::vec3 p(onPlane + a * u + b * v - frame.eye);
            quad[std::size_t(k * 5 + 0)] = p.x;
            quad[std::size_t(k * 5 + 1)] = p.y;
            quad[std::size_t(k * 5 + 2)] = p.z;
            quad[std::size_t(k * 5 + 3)] = float(s0 + a);
            quad[std::size_t(k * 5 + 4)] = float(t0 + b);
        }
        quadBuffer_.update(0, std::as_bytes(std::span<const float>(quad)));
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthMask(GL_TRUE);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glStencilFunc(GL_NOTEQUAL, 0, 0xFF);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        int others = 0;
        cap_.use();
        for (int k = 0; k < planeCount; ++k) {
            if (k == pi) continue;
            cap_.set(("uClipPlanes[" + std::to_string(others) + "]").c_str(), viewPlane(frame, section.planes[std::size_t(k)]));
            ++others;
        }
        cap_.set("uClipCount", others);
        for (int k = 0; k < kMaxSectionPlanes; ++k) {
            if (k < others) glEnable(GLenum(GL_CLIP_DISTANCE0 + k));
            else glDisable(GLenum(GL_CLIP_DISTANCE0 + k));
        }
        glBindTextureUnit(0, idTarget_->colorTexture().id());
        quadVao_.bind();
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        ++st.capsDrawn;
        ++st.draws;
    }
    glDisable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glBindFramebuffer(GL_FRAMEBUFFER, frame.framebuffer);
    return st;
}

} // namespace citylod
