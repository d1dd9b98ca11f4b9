#include "citylod/engine/Renderer.h"

#include "../gl/Program.h"
#include "../gl/TimerQuery.h"
#include "GpuModelImpl.h"
#include "SectionCaps.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace citylod {

GpuModel::GpuModel() : impl_(std::make_unique<Impl>()) {}
GpuModel::~GpuModel() = default;
GpuModel::GpuModel(GpuModel&&) noexcept = default;
GpuModel& GpuModel::operator=(GpuModel&&) noexcept = default;
std::size_t GpuModel::triangleCount() const { return impl_->triangles; }
std::size_t GpuModel::gpuBytes() const { return impl_->bytes; }
const Box3& GpuModel::bounds() const { return impl_->bounds; }
const OccludeeTree& GpuModel::occludees() const { return impl_->occludees; }

namespace {
void enableClipDistances(int count) {
    for (int k = 0; k < kMaxSectionPlanes; ++k) {
        if (k < count) glEnable(GLenum(GL_CLIP_DISTANCE0 + k));
        else glDisable(GLenum(GL_CLIP_DISTANCE0 + k));
    }
}

// Mesh program variants, indexed by meshVariant(): bit 0 section planes (clip distances), bit 1 fog,
// bit 2 the screen door of cross-fading draws (DrawOptions::coverage below 1).
constexpr int kMeshVariants = 8;
constexpr int kFogBit = 2;
constexpr int kScreenDoorBit = 4;
constexpr int meshVariant(bool sectionPlanes, bool fog) { return (sectionPlanes ? 1 : 0) | (fog ? 2 : 0); }
std::string meshVariantDefines(int variant) {
    std::string d;
    if (variant & 1) d += "#define CITYLOD_SECTION_PLANES 1\n";
    if (variant & 2) d += "#define CITYLOD_FOG 1\n";
    if (variant & kScreenDoorBit) d += "#define CITYLOD_SCREEN_DOOR 1\n";
    return d;
}
} // namespace

struct Renderer::Impl {
    // Without sections or fog the plain variant is drawn: on llvmpipe the six clip distances and the fog's
    // view position cost vertex and setup time on every triangle (docs/benchmarks.md, session 9).
    gl::Program meshVariants[kMeshVariants];
    const gl::Program* mesh = &meshVariants[0];  // this frame's variant
    struct DrawUniforms {  // locations of the uniforms set on every draw, per variant
        GLint modelView = -1, baseColor = -1, hasTexture = -1, tint = -1, screenDoor = -1;
    };
    int variant = 0;                    // this frame's variant without the screen-door bit
    const gl::Program* bound = nullptr; // the variant in use (opaque or screen door)
    DrawUniforms meshDrawUniforms[kMeshVariants];
    gl::Program sky;
    glm::mat4 inverseRotationViewProjection{1.0f};  // of this frame, for the sky drawn in endFrame
    gl::Program lines;
    gl::VertexArray lineVao;
    gl::Buffer lineBuffer;
    std::vector<glm::vec3> lineScratch;
    glm::mat4 rotationViewProjection{1.0f};
    gl::VertexArray emptyVao;  // core profile needs a VAO bound even for attribute-less draws
    gl::GpuTimer timer;
    glm::dmat4 rotationView{1.0};
    glm::mat4 projection{1.0f};
    glm::dvec3 eye{0.0};
    RenderSettings settings;
    FrameStats stats;
    std::chrono::steady_clock::time_point frameStart;
    std::optional<SectionCaps> caps;
    SectionFrame sectionFrame;
    float maxAnisotropy = 1.0f;  // gl::defaultMaxAnisotropy() of the context the renderer was created on
    std::size_t flushTriangles = 0, flushDraws = 0;  // 0: never flush mid-frame (hardware GPUs)
    std::size_t trianglesAtFlush = 0, drawsAtFlush = 0;
    std::vector<GLsizei> runCounts;         // drawRuns scratch
    std::vector<const void*> runOffsets;
    std::vector<IndexRun> facingRuns;       // drawRuns scratch: runs less the classes facing away
    bool cutBackFacing = true;              // CITYLOD_FACING_CULL=0 turns it off (timing both in one build)
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

Result<Renderer> Renderer::create() {
    Renderer r;
    for (int v = 0; v < kMeshVariants; ++v) {
        auto mesh = gl::Program::fromEmbedded({"mesh.vert", "mesh.frag"}, meshVariantDefines(v));
        if (!mesh) return mesh.error();
        r.impl_->meshVariants[v] = std::move(*mesh);
        r.impl_->meshVariants[v].set("uTexture", 0);
        const gl::Program& p = r.impl_->meshVariants[v];
        r.impl_->meshDrawUniforms[v] = {p.uniform("uModelView"), p.uniform("uBaseColor"), p.uniform("uHasTexture"),
                                        p.uniform("uTint"), p.uniform("uScreenDoor")};
    }
    auto sky = gl::Program::fromEmbedded({"sky.vert", "sky.frag"});
    if (!sky) return sky.error();
    auto lines = gl::Program::fromEmbedded({"lines.vert", "lines.frag"});
    if (!lines) return lines.error();
    r.impl_->sky = std::move(*sky);
    r.impl_->lines = std::move(*lines);
    r.impl_->lineVao = gl::VertexArray::create();
    r.impl_->emptyVao = gl::VertexArray::create();
    r.impl_->timer = gl::GpuTimer::create();
    auto caps = SectionCaps::create();
    if (!caps) return caps.error();
    r.impl_->caps = std::move(*caps);
    r.impl_->maxAnisotropy = gl::defaultMaxAnisotropy();
    if (const char* env = std::getenv("CITYLOD_FACING_CULL")) r.impl_->cutBackFacing = std::string_view(env) != "0";
    if (gl::isSoftwareRenderer()) {
        r.impl_->flushTriangles = 10000;
        r.impl_->flushDraws = 128;
    }
    // CITYLOD_FLUSH_TRIANGLES=N overrides the flush interval (0: never flush mid-frame), so the two can be
    // timed side by side in one build.
    if (const char* env = std::getenv("CITYLOD_FLUSH_TRIANGLES")) {
        char* end = nullptr;
        const long n = std::strtol(env, &end, 10);
        if (end != env && *end == '\0' && n >= 0) {
            r.impl_->flushTriangles = static_cast<std::size_t>(n);
            r.impl_->flushDraws = n > 0 ? std::max<std::size_t>(1, static_cast<std::size_t>(n) / 80) : 0;
        }
    }
    return r;
}

float Renderer::maxAnisotropy() const { return impl_->maxAnisotropy; }

GpuModel Renderer::upload(const Scene& scene) const { return upload(prepare(scene)); }

GpuModel Renderer::upload(PreparedModel&& prepared) const {
    GpuModel model;
    auto& m = model.impl();
    PreparedModel::Impl& src = prepared.impl();
    for (const std::vector<Image>& levels : src.textures)
        m.textures.push_back(gl::Texture::fromLevels(levels, true, impl_->maxAnisotropy, gl::Texture::Encoding::Raw));
    m.closedFeatures = src.closedFeatures;
    m.openFeatures = src.openFeatures;
    for (PreparedPrimitive& p : src.primitives) {
        GpuPrimitive g;
        g.vertices = gl::Buffer::fromSpan(std::span<const float>(p.interleaved));
        g.indices = gl::Buffer::fromSpan(std::span<const std::uint32_t>(p.indices));
        g.vao = gl::VertexArray::create();
        const GLsizei stride = GLsizei(kPreparedVertexFloats * sizeof(float));
        g.vao.attribute(0, 0, g.vertices, 3, stride, 0);
        g.vao.attribute(1, 0, g.vertices, 3, stride, 3 * sizeof(float));
        g.vao.attribute(2, 0, g.vertices, 2, stride, 6 * sizeof(float));
        g.vao.attribute(3, 0, g.vertices, 1, stride, 8 * sizeof(float));
        g.vao.attribute(4, 0, g.vertices, 1, stride, 9 * sizeof(float));
        g.vao.attribute(5, 0, g.vertices, 1, stride, 10 * sizeof(float));
        g.anyCapable = p.anyCapable;
        g.anyInward = p.anyInward;
        g.vao.elements(g.indices);
        g.indexCount = GLsizei(p.indices.size());
        g.origin = p.origin;
        g.baseColor = p.baseColor;
        g.doubleSided = p.doubleSided;
        g.texture = p.texture;
        m.triangles += p.triangles;
        m.primitives.push_back(std::move(g));
    }
    m.bytes = src.bytes;
    m.bounds = src.bounds;
    m.occludees = std::move(src.occludees);
    return model;
}

void Renderer::beginFrame(unsigned framebuffer, Extent extent, const Camera& camera, const RenderSettings& settings) {
    Impl& s = *impl_;
    s.frameStart = std::chrono::steady_clock::now();
    s.stats = FrameStats{};
    s.trianglesAtFlush = s.drawsAtFlush = 0;
    s.settings = settings;
    s.eye = camera.eye;
    s.rotationView = camera.rotationView();
    const double aspect = extent.height > 0 ? double(extent.width) / extent.height : 1.0;
    const glm::dmat4 projection = camera.projection(aspect);
    s.projection = glm::mat4(projection);
    s.rotationViewProjection = glm::mat4(projection * s.rotationView);
    s.timer.begin();

    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glViewport(0, 0, extent.width, extent.height);
    glDisable(GL_SCISSOR_TEST);
    glDepthMask(GL_TRUE);
    glClearDepth(1.0);
    glClearStencil(0);
    glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

    s.inverseRotationViewProjection = glm::mat4(glm::inverse(projection * s.rotationView));
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glFrontFace(GL_CCW);
    glPolygonMode(GL_FRONT_AND_BACK, settings.wireframe ? GL_LINE : GL_FILL);
    const int clipCount = int(std::min<std::size_t>(settings.section.planes.size(), kMaxSectionPlanes));
    s.variant = meshVariant(clipCount > 0, settings.fogDensity > 0.0f);
    s.mesh = &s.meshVariants[s.variant];
    s.mesh->use();
    s.bound = s.mesh;
    // The fill light comes from the side opposite the sun, level with the ground (none with the sun overhead).
    const glm::vec3 away(-settings.sunDirection.x, -settings.sunDirection.y, 0.0f);
    s.sectionFrame = SectionFrame{framebuffer, extent, camera.eye, s.rotationView, s.projection};
    // The frame's uniforms go to the variant, its screen-door twin (cross-fading draws switch to it) and the
    // fog twins of both (drawRuns: tinted and double-sided draws; uFogDensity 0 when the frame has no fog).
    for (const gl::Program* program : std::array<const gl::Program*, 4>{s.mesh, &s.meshVariants[s.variant | kScreenDoorBit],
                                                                         &s.meshVariants[s.variant | kFogBit],
                                                                         &s.meshVariants[s.variant | kFogBit | kScreenDoorBit]}) {
        program->set("uProjection", s.projection);
        program->set("uSunDirection", settings.sunDirection);
        program->set("uFillDirection", glm::length(away) > 1e-6f ? glm::normalize(away) : glm::vec3(0.0f));
        program->set("uHorizonColor", settings.horizonColor);
        program->set("uZenithColor", settings.zenithColor);
        program->set("uFogDensity", settings.fogDensity);
        // Section planes: clip distances in every geometry shader (mesh: view frame, lines: eye-relative).
        for (int k = 0; k < clipCount; ++k) {
            const std::string name = "uClipPlanes[" + std::to_string(k) + "]";
            program->set(name.c_str(), SectionCaps::viewPlane(s.sectionFrame, settings.section.planes[std::size_t(k)]));
        }
        program->set("uClipCount", clipCount);
    }
    for (int k = 0; k < clipCount; ++k) {
        const Plane& p = settings.section.planes[std::size_t(k)];
        const std::string name = "uClipPlanes[" + std::to_string(k) + "]";
        s.lines.set(name.c_str(), glm::vec4(glm::vec3(p.normal), float(glm::dot(p.normal, camera.eye) + p.d)));
    }
    s.lines.set("uClipCount", clipCount);
    enableClipDistances(clipCount);
}

Result<void> Renderer::drawSectionCaps(std::span<const GpuModel* const> models) {
    Impl& s = *impl_;
    if (!s.settings.section.active() || !s.settings.section.caps) return {};
    auto st = s.caps->draw(s.sectionFrame, s.settings.section, models);
    // Back to the state draw() expects: mesh program, all planes clipping, fill mode as configured.
    s.mesh->use();
    s.bound = s.mesh;
    enableClipDistances(int(std::min<std::size_t>(s.settings.section.planes.size(), kMaxSectionPlanes)));
    glPolygonMode(GL_FRONT_AND_BACK, s.settings.wireframe ? GL_LINE : GL_FILL);
    if (!st) return st.error();
    s.stats.sectionCaps += st->capsDrawn;
    s.stats.sectionOpenFeatures += st->openFeatures;
    s.stats.draws += st->draws;
    return {};
}

bool Renderer::readDepth(std::vector<float>& out) {
    const Impl& s = *impl_;
    const Extent e = s.sectionFrame.extent;
    if (e.width <= 0 || e.height <= 0) return false;
    GLint sampleBuffers = 0, depthBits = 0;
    glGetIntegerv(GL_SAMPLE_BUFFERS, &sampleBuffers);
    if (sampleBuffers != 0) return false;
    if (s.sectionFrame.framebuffer == 0) {
        glGetNamedFramebufferAttachmentParameteriv(0, GL_DEPTH, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depthBits);
    } else {
        GLint type = GL_NONE;
        glGetNamedFramebufferAttachmentParameteriv(s.sectionFrame.framebuffer, GL_DEPTH_ATTACHMENT,
                                                   GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &type);
        depthBits = type == GL_NONE ? 0 : 24;
    }
    if (depthBits <= 0) return false;
    out.resize(std::size_t(e.width) * std::size_t(e.height));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, s.sectionFrame.framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    while (glGetError() != GL_NO_ERROR) {
    }
    glReadPixels(0, 0, e.width, e.height, GL_DEPTH_COMPONENT, GL_FLOAT, out.data());
    return glGetError() == GL_NO_ERROR;
}

glm::dmat4 Renderer::clipFromWorld() const {
    const Impl& s = *impl_;
    return glm::dmat4(s.projection) * glm::translate(s.rotationView, -s.eye);
}

Extent Renderer::frameExtent() const { return impl_->sectionFrame.extent; }

void Renderer::draw(const GpuModel& model) { draw(model, DrawOptions{}); }

void Renderer::draw(const GpuModel& model, const DrawOptions& options) { drawRuns(model, {}, options); }

void Renderer::drawRuns(const GpuModel& model, std::span<const std::vector<IndexRun>> runsPerPrimitive,
                        const DrawOptions& options) {
    Impl& s = *impl_;
    const auto& m = model.impl();
    const bool whole = runsPerPrimitive.empty();
    // Cross-fading draws use the screen-door twin of the frame's variant; opaque ones the variant itself.
    // The plain variant lights vertices and encodes the light there (mesh.vert), which holds for front faces
    // without a debug tint; tinted draws and double-sided surfaces take the fog twin, which lights each
    // fragment in linear light (and leaves the fog out where the frame has none).
    const bool screenDoor = options.coverage < 1.0f;
    const int frameVariant = (screenDoor ? s.variant | kScreenDoorBit : s.variant) | (options.tint.w > 0.0f ? kFogBit : 0);
    int setVariant = -1;  // the variant this call's tint and screen door were set on
    const auto useVariant = [&](int variant) -> const Impl::DrawUniforms& {
        const gl::Program* program = &s.meshVariants[variant];
        if (s.bound != program) {
            program->use();
            s.bound = program;
        }
        const Impl::DrawUniforms& u = s.meshDrawUniforms[variant];
        if (variant != setVariant) {
            program->set(u.tint, options.tint);
            if (screenDoor) program->set(u.screenDoor, glm::vec2(std::max(options.coverage, 0.0f), options.complement ? 1.0f : 0.0f));
            setVariant = variant;
        }
        return u;
    };
    for (std::size_t pi = 0; pi < m.primitives.size(); ++pi) {
        const GpuPrimitive& p = m.primitives[pi];
        if (!whole && (pi >= runsPerPrimitive.size() || runsPerPrimitive[pi].empty())) continue;
        const bool backFacesShown = p.doubleSided || !s.settings.cullBackFaces;
        const Impl::DrawUniforms& u = useVariant(backFacesShown ? frameVariant | kFogBit : frameVariant);
        const gl::Program* program = s.bound;
        // Camera-relative: the translation origin - eye is formed in double, then rounded once.
        const glm::dmat4 modelView = glm::translate(s.rotationView, p.origin - s.eye);
        program->set(u.modelView, glm::mat4(modelView));
        program->set(u.baseColor, p.baseColor);
        const bool textured = s.settings.textures && p.texture >= 0;
        program->set(u.hasTexture, textured ? 1 : 0);
        if (textured) m.textures[std::size_t(p.texture)].bind(0);
        if (s.settings.cullBackFaces && !p.doubleSided) glEnable(GL_CULL_FACE);
        else glDisable(GL_CULL_FACE);
        p.vao.bind();
        // Whole facing classes that face away from the eye would all be culled: leave them out before the
        // vertex stage (FacingClasses.h; the image is the same).
        const IndexRun wholeRun{0, std::uint32_t(p.indexCount)};
        std::span<const IndexRun> runs = whole ? std::span<const IndexRun>(&wholeRun, 1) : std::span<const IndexRun>(runsPerPrimitive[pi]);
        bool cut = false;
        if (s.cutBackFacing && s.settings.skipBackFacingClasses && s.settings.cullBackFaces && !p.doubleSided && m.occludees.hasRuns()) {
            const std::size_t removed = cutBackFacingClasses(m.occludees, std::uint32_t(pi), s.eye, runs, s.facingRuns);
            if (removed > 0) {
                cut = true;
                runs = s.facingRuns;
                s.stats.backFacingTriangles += removed / 3;
            }
        }
        if (whole && !cut) {
            glDrawElements(GL_TRIANGLES, p.indexCount, GL_UNSIGNED_INT, nullptr);
            s.stats.triangles += std::size_t(p.indexCount) / 3;
            ++s.stats.runs;
        } else {
            s.runCounts.clear();
            s.runOffsets.clear();
            for (const IndexRun& r : runs) {
                if (r.count == 0 || std::size_t(r.first) + r.count > std::size_t(p.indexCount)) continue;
                s.runCounts.push_back(GLsizei(r.count));
                s.runOffsets.push_back(reinterpret_cast<const void*>(std::uintptr_t(r.first) * sizeof(std::uint32_t)));
                s.stats.triangles += r.count / 3;
            }
            if (s.runCounts.empty()) continue;
            s.stats.runs += s.runCounts.size();
            glMultiDrawElements(GL_TRIANGLES, s.runCounts.data(), GL_UNSIGNED_INT, s.runOffsets.data(), GLsizei(s.runCounts.size()));
        }
        ++s.stats.draws;
    }
    // Software rasterizers bin a frame's draws on this thread and rasterize only when the scene is flushed,
    // so without flushes the raster threads wait for the whole frame to be binned and then the render
    // thread waits for them. A flush every few thousand triangles or hundred draws lets them overlap
    // (docs/benchmarks.md, session 5: also removes the 100 ms spikes of a held street camera).
    if (s.flushTriangles > 0 && (s.stats.triangles - s.trianglesAtFlush >= s.flushTriangles ||
                                 s.stats.draws - s.drawsAtFlush >= s.flushDraws)) {
        glFlush();
        s.trianglesAtFlush = s.stats.triangles;
        s.drawsAtFlush = s.stats.draws;
    }
}

void Renderer::drawLines(std::span<const glm::dvec3> segmentEnds, const glm::vec3& color, bool overlay) {
    Impl& s = *impl_;
    const std::size_t count = segmentEnds.size() / 2 * 2;
    if (count == 0) return;
    s.lineScratch.clear();
    for (std::size_t i = 0; i < count; ++i) s.lineScratch.push_back(glm::vec3(segmentEnds[i] - s.eye));
    const std::size_t bytes = s.lineScratch.size() * sizeof(glm::vec3);
    if (!s.lineBuffer || s.lineBuffer.size() < bytes) {
        s.lineBuffer = gl::Buffer::create({}, std::max<std::size_t>(bytes * 2, 4096), true);
        s.lineVao.attribute(0, 0, s.lineBuffer, 3, sizeof(glm::vec3), 0);
    }
    s.lineBuffer.update(0, std::as_bytes(std::span<const glm::vec3>(s.lineScratch)));
    glDisable(GL_CULL_FACE);
    s.lines.use();
    s.lines.set("uViewProjection", s.rotationViewProjection);
    s.lines.set("uColor", color);
    s.lineVao.bind();
    if (overlay) {
        // Over everything, but still writing depth: the sky, drawn last where depth is at the far plane,
        // would otherwise paint over handle pixels outside the model's silhouette.
        enableClipDistances(0);
        glDepthFunc(GL_ALWAYS);
    }
    glDrawArrays(GL_LINES, 0, GLsizei(count));
    if (overlay) {
        glDepthFunc(GL_LESS);
        enableClipDistances(int(std::min<std::size_t>(s.settings.section.planes.size(), kMaxSectionPlanes)));
    }
    ++s.stats.draws;
    s.mesh->use();
    s.bound = s.mesh;
}

FrameStats Renderer::endFrame() {
    Impl& s = *impl_;
    // Sky last, at the far plane with GL_LEQUAL and no depth writes: it shades only the pixels nothing
    // covered. Drawn first it would shade every pixel once more, and llvmpipe is fill-bound.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    enableClipDistances(0);
    s.sky.use();
    s.sky.set("uInverseViewProjection", s.inverseRotationViewProjection);
    s.sky.set("uHorizonColor", s.settings.horizonColor);
    s.sky.set("uZenithColor", s.settings.zenithColor);
    s.emptyVao.bind();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    s.timer.end();
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    enableClipDistances(0);
    glBindVertexArray(0);
    s.stats.gpuMs = s.timer.collect(false);
    // Software rasterizers start on what is queued now, not at the swap or glFinish: the caller may
    // still do CPU work (TilesetView uploads tiles here).
    if (s.flushTriangles > 0) glFlush();
    s.stats.cpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s.frameStart).count();
    return s.stats;
}

std::optional<double> Renderer::finishAndCollectGpuTime() {
    glFinish();
    std::optional<double> last;
    while (auto t = impl_->timer.collect(true)) last = t;
    return last;
}

} // namespace citylod
