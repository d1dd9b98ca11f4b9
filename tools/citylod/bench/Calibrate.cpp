// Raw triangle throughput and fill rate of this platform, drawn by the same Renderer as the fly-through
// (contract in BenchRunner.h). Triangles: a 1000 x 500 quad grid (1,000,000 triangles of about one pixel)
// filling the viewport, so the cost is per triangle, not per pixel. Fill: full-viewport quads far to near
// (drawn in primitive order), so every fragment of every layer passes the depth test and is shaded.

#include "BenchRunner.h"

#include <epoxy/gl.h>

#include <chrono>
#include <cmath>

namespace citylod::cli::bench {

namespace {
using Clock = std::chrono::steady_clock;

// A vertical quad grid in the plane y = depth, spanning x in [-hx, hx] and z in [-hz, hz], facing -y.
MeshPrimitive grid(int nx, int nz, double hx, double hz, double depth) {
    MeshPrimitive m;
    m.origin = {0.0, depth, 0.0};
    for (int j = 0; j <= nz; ++j)
        for (int i = 0; i <= nx; ++i) {
            m.positions.emplace_back(float(-hx + 2.0 * hx * i / nx), 0.0f, float(-hz + 2.0 * hz * j / nz));
            m.normals.emplace_back(0.0f, -1.0f, 0.0f);
        }
    for (int j = 0; j < nz; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::uint32_t a = std::uint32_t(j * (nx + 1) + i), b = a + 1, c = a + std::uint32_t(nx + 1), d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    m.material = 0;
    m.bounds.extend(glm::dvec3(-hx, depth, -hz));
    m.bounds.extend(glm::dvec3(hx, depth, hz));
    return m;
}

Scene sceneOf(std::vector<MeshPrimitive> prims) {
    Scene s;
    s.materials.push_back({"calibration", glm::vec4(0.6f, 0.6f, 0.65f, 1.0f), -1, true});
    s.primitives = std::move(prims);
    s.recomputeBounds();
    return s;
}

double medianFrameMs(Platform& p, Renderer& r, const GpuModel& model, const Camera& camera, int frames) {
    RenderSettings settings;
    settings.textures = false;
    std::vector<double> ms;
    for (int f = 0; f < frames + 2; ++f) {  // two warm-up frames
        const auto t0 = Clock::now();
        r.beginFrame(p.drawFramebuffer(), p.framebufferSize(), camera, settings);
        r.draw(model);
        r.endFrame();
        p.present();
        glFinish();
        if (f >= 2) ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    r.finishAndCollectGpuTime();
    return summarize(ms).median;
}
} // namespace

Result<Calibration> calibrate(Platform& p, Renderer& r, int fillLayers, int frames) {
    const Extent e = p.framebufferSize();
    if (e.width <= 0 || e.height <= 0) return makeError(ErrorCode::Platform, "calibration: empty framebuffer");
    Camera camera;
    camera.eye = {0.0, -10.0, 0.0};
    camera.target = {0.0, 0.0, 0.0};
    camera.up = {0.0, 0.0, 1.0};
    camera.fovyDegrees = 45.0;
    camera.nearPlane = 0.5;
    camera.farPlane = 1000.0;
    const double hz = 10.0 * std::tan(glm::radians(camera.fovyDegrees) / 2.0);
    const double hx = hz * double(e.width) / e.height;

    Calibration c;
    {
        std::vector<MeshPrimitive> prims;
        prims.push_back(grid(1000, 500, hx, hz, 0.0));
        const Scene scene = sceneOf(std::move(prims));
        const GpuModel model = r.upload(scene);
        c.triangles = model.triangleCount();
        c.triangleFrameMs = medianFrameMs(p, r, model, camera, frames);
    }
    {
        std::vector<MeshPrimitive> prims;
        for (int l = 0; l < fillLayers; ++l) {
            const double depth = double(fillLayers - l);  // far first
            const double scale = (10.0 + depth) / 10.0 * 1.1;  // a little larger than the view at that depth
            prims.push_back(grid(1, 1, hx * scale, hz * scale, depth));
        }
        const Scene scene = sceneOf(std::move(prims));
        const GpuModel model = r.upload(scene);
        c.fillLayers = fillLayers;
        c.fillFrameMs = medianFrameMs(p, r, model, camera, frames);
    }
    c.trianglesPerSecond = c.triangleFrameMs > 0 ? double(c.triangles) / (c.triangleFrameMs / 1000.0) : 0.0;
    c.pixelsPerSecond = c.fillFrameMs > 0 ? double(c.fillLayers) * e.width * e.height / (c.fillFrameMs / 1000.0) : 0.0;
    c.measured = true;
    return c;
}

} // namespace citylod::cli::bench
