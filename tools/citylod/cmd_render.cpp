// citylod render: draw a model headless (EGL) from one camera and write a PNG; optional repeated frames
// give frame timings.

#include "Commands.h"
#include "SceneSource.h"

#include "citylod/engine/Platform.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/Stats.h"

#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>

namespace citylod::cli {

namespace {
struct RenderOptions {
    std::string model;
    std::string out = "out/render.png";
    int width = 1280;
    int height = 720;
    std::string camera;
    double fov = 45.0;
    int frames = 1;
    int msaa = 0;
    bool noTextures = false;
    bool wireframe = false;
    double fog = 0.0;
};

Result<void> run(const RenderOptions& o) {
    auto scene = loadSceneArgument(o.model);
    if (!scene) return scene.error();
    if (scene->primitives.empty()) return makeError(ErrorCode::InvalidInput, o.model + ": contains no triangles to draw");

    PlatformOptions po;
    po.width = o.width;
    po.height = o.height;
    po.samples = o.msaa;
    po.debugContext = spdlog::get_level() <= spdlog::level::debug;
    auto platform = createEglHeadlessPlatform(po);
    if (!platform) return platform.error();
    auto& p = **platform;
    spdlog::info("{}: {} ({})", p.name(), p.glInfo().renderer, p.glInfo().version);

    const double aspect = double(o.width) / o.height;
    Camera camera = frameBox(scene->bounds, aspect, o.fov);
    if (!o.camera.empty()) {
        auto c = parseCamera(o.camera, camera);
        if (!c) return c.error();
        camera = *c;
        fitDepthRange(camera, scene->bounds);
    }

    auto renderer = Renderer::create();
    if (!renderer) return renderer.error();
    const auto uploadStart = std::chrono::steady_clock::now();
    GpuModel model = renderer->upload(*scene);
    glFinish();
    const double uploadMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - uploadStart).count();

    RenderSettings settings;
    settings.textures = !o.noTextures;
    settings.wireframe = o.wireframe;
    settings.fogDensity = float(o.fog);
    std::vector<double> wall, gpu;
    FrameStats last;
    for (int f = 0; f < o.frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        renderer->beginFrame(p.drawFramebuffer(), p.framebufferSize(), camera, settings);
        renderer->draw(model);
        last = renderer->endFrame();
        p.present();
        glFinish();  // frame time = until the image is complete, as a viewer would see it
        wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (last.gpuMs) gpu.push_back(*last.gpuMs);
    }
    if (auto t = renderer->finishAndCollectGpuTime()) gpu.push_back(*t);

    auto image = p.readPixels();
    if (!image) return image.error();
    if (auto w = writePng(o.out, *image); !w) return w;

    const TimingSummary ws = summarize(wall);
    const TimingSummary gs = summarize(gpu);
    std::printf("%s: %zu triangles, %zu draws, %dx%d, upload %.1f ms\n", o.model.c_str(), last.triangles, last.draws,
                o.width, o.height, uploadMs);
    std::printf("frame time over %zu frames: mean %.2f ms, median %.2f ms, p95 %.2f ms, min %.2f ms, max %.2f ms"
                " (%.1f FPS median)\n",
                ws.count, ws.mean, ws.median, ws.p95, ws.min, ws.max, ws.median > 0 ? 1000.0 / ws.median : 0.0);
    if (gs.count) std::printf("GPU time (timer queries, %zu frames): mean %.2f ms, median %.2f ms\n", gs.count, gs.mean, gs.median);
    std::printf("wrote %s\n", o.out.c_str());
    return {};
}
} // namespace

Command registerRender(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* sub = app.add_subcommand("render", "Draw a model headless (EGL, no display needed) and write a PNG");
    sub->add_option("model", o->model, kModelArgumentHelp)->required();
    sub->add_option("-o,--out", o->out, "PNG file to write (folders are created)")->capture_default_str();
    sub->add_option("--width", o->width, "Image width in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
    sub->add_option("--height", o->height, "Image height in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
    sub->add_option("--camera", o->camera,
                    "Camera as eye,target[,up] in world metres (z up): ex,ey,ez,tx,ty,tz[,ux,uy,uz]; "
                    "default frames the whole model from the south-west");
    sub->add_option("--fov", o->fov, "Vertical field of view in degrees")->check(CLI::Range(1.0, 170.0))->capture_default_str();
    sub->add_option("--frames", o->frames, "Frames to draw (the last one is written); more give stabler timings")
        ->check(CLI::Range(1, 100000))->capture_default_str();
    sub->add_option("--msaa", o->msaa, "Multisample anti-aliasing samples (0 = off)")->check(CLI::Range(0, 16))->capture_default_str();
    sub->add_option("--fog", o->fog, "Fog density per metre (0 = off)")->check(CLI::NonNegativeNumber)->capture_default_str();
    sub->add_flag("--no-textures", o->noTextures, "Draw every material in its flat colour");
    sub->add_flag("--wireframe", o->wireframe, "Draw triangle edges only");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
