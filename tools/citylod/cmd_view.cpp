// citylod view: the model in a GLFW window with an orbit camera (drag to orbit, right-drag or WASD to pan,
// scroll to zoom, F to reframe, P to save a screenshot, Esc to quit), and the section keys and mouse
// handles of SectionControls.h (X on/off, Ctrl + drag moves a plane, ...), as in the tileset viewer.

#include "Commands.h"
#include "OpenPlatform.h"
#include "SceneSource.h"
#include "SectionControls.h"
#include "ViewTileset.h"

#include "citylod/engine/Platform.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/SectionGizmo.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace citylod::cli {

namespace {
struct ViewOptions {
    std::string model;
    int width = 1280;
    int height = 720;
    bool noVsync = false;
    std::string screenshot;
    int frames = 0;
    std::string record;
    TilesetCliOptions tiles;
};

// Orbit around a target: yaw/pitch in radians, distance in metres.
struct Orbit {
    glm::dvec3 target{0.0};
    double yaw = glm::radians(-135.0), pitch = glm::radians(30.0), distance = 10.0;

    Camera camera(const Camera& base) const {
        Camera c = base;
        const glm::dvec3 dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
        c.target = target;
        c.eye = target + dir * distance;
        return c;
    }
};

Result<void> run(const ViewOptions& o) {
    if (isTilesetArgument(o.model))
        return viewTileset({o.model, o.width, o.height, o.noVsync, o.screenshot, o.frames, o.record, o.tiles});
    auto scene = loadSceneArgument(o.model);
    if (!scene) return scene.error();
    auto platform = openWindow(o.width, o.height, !o.noVsync, "citylod - " + o.model);
    if (!platform) return platform.error();
    auto& p = **platform;
    auto renderer = Renderer::create();
    if (!renderer) return renderer.error();
    GpuModel model = renderer->upload(*scene);

    Orbit orbit;
    const Camera framed = frameBox(scene->bounds, double(o.width) / o.height);
    auto reframe = [&] {
        orbit = Orbit{};
        orbit.target = framed.target;
        orbit.distance = glm::length(framed.eye - framed.target);
    };
    reframe();
    bool dragging = false, panning = false, screenshotRequested = false, escape = false;
    double lastX = 0, lastY = 0;
    const double radius = std::max(scene->bounds.radius(), 1.0);
    SectionControls section;
    section.init(scene->bounds);
    // Cursor ray of the current camera (the window is not scaled here: cursor units are framebuffer pixels).
    const auto rayAt = [&](double x, double y) {
        const Extent size = p.framebufferSize();
        return cursorRay(orbit.camera(framed), x, y, size.width, size.height);
    };
    p.setEventHandler([&](const InputEvent& e) {
        switch (e.type) {
        case InputEventType::MouseButton:
            if (e.action == GLFW_RELEASE && section.dragging()) section.mouseUp();
            if (e.action == GLFW_PRESS && section.mouseDown(rayAt(e.x, e.y), e.key, e.mods)) {
                lastX = e.x;
                lastY = e.y;
                break;
            }
            if (e.key == GLFW_MOUSE_BUTTON_LEFT) dragging = e.action == GLFW_PRESS;
            if (e.key == GLFW_MOUSE_BUTTON_RIGHT) panning = e.action == GLFW_PRESS;
            lastX = e.x;
            lastY = e.y;
            break;
        case InputEventType::MouseMove: {
            const double dx = e.x - lastX, dy = e.y - lastY;
            lastX = e.x;
            lastY = e.y;
            if (section.dragging()) {
                section.mouseMove(rayAt(e.x, e.y), dx, dy);
            } else if (dragging) {
                orbit.yaw -= dx * 0.005;
                orbit.pitch = std::clamp(orbit.pitch + dy * 0.005, glm::radians(-5.0), glm::radians(89.0));
            } else if (panning) {
                // Grab-and-drag: the ground under the cursor follows it.
                const glm::dvec3 right(-std::sin(orbit.yaw), std::cos(orbit.yaw), 0.0);
                const glm::dvec3 forward(-std::cos(orbit.yaw), -std::sin(orbit.yaw), 0.0);
                orbit.target += (-right * dx + forward * dy) * orbit.distance * 0.0015;
            } else {
                section.hover(rayAt(e.x, e.y));  // highlights the handle a Ctrl + drag would grab
            }
            break;
        }
        case InputEventType::Scroll:
            orbit.distance = std::clamp(orbit.distance * std::pow(0.9, e.y), radius * 0.01, radius * 20.0);
            break;
        case InputEventType::Key:
            if (e.action == GLFW_RELEASE) break;
            if (e.key == GLFW_KEY_ESCAPE) escape = true;
            if (e.key == GLFW_KEY_F) reframe();
            if (e.key == GLFW_KEY_P) screenshotRequested = true;
            section.key(e.key);
            {
                const glm::dvec3 right(-std::sin(orbit.yaw), std::cos(orbit.yaw), 0.0);
                const glm::dvec3 forward(-std::cos(orbit.yaw), -std::sin(orbit.yaw), 0.0);
                const double step = orbit.distance * 0.03;
                if (e.key == GLFW_KEY_W) orbit.target += forward * step;
                if (e.key == GLFW_KEY_S) orbit.target -= forward * step;
                if (e.key == GLFW_KEY_D) orbit.target += right * step;
                if (e.key == GLFW_KEY_A) orbit.target -= right * step;
            }
            break;
        default: break;
        }
    });

    RenderSettings settings;
    for (int frame = 1; p.pollEvents() && !escape; ++frame) {
        Camera cam = orbit.camera(framed);
        fitDepthRange(cam, scene->bounds);
        const Extent extent = p.framebufferSize();
        if (extent.width == 0 || extent.height == 0) continue;
        settings.section = section.state();
        renderer->beginFrame(p.drawFramebuffer(), extent, cam, settings);
        renderer->draw(model);
        const GpuModel* const drawn[] = {&model};
        if (auto caps = renderer->drawSectionCaps(drawn); !caps) return caps;
        if (settings.section.handles)
            for (const HandleLines& h : sectionHandleLines(settings.section, scene->bounds))
                renderer->drawLines(h.segments, h.color, true);
        renderer->endFrame();
        const bool lastFrame = o.frames > 0 && frame >= o.frames;
        if ((lastFrame && !o.screenshot.empty()) || screenshotRequested) {
            auto img = p.readPixels();
            const std::string path = o.screenshot.empty() ? "out/view-screenshot.png" : o.screenshot;
            if (!img) return img.error();
            if (auto w = writePng(path, *img); !w) return w;
            spdlog::info("wrote {}", path);
            screenshotRequested = false;
        }
        p.present();
        if (lastFrame) break;
    }
    return {};
}
} // namespace

Command registerView(CLI::App& app) {
    auto o = std::make_shared<ViewOptions>();
    CLI::App* sub = app.add_subcommand(
        "view", "Show a model in a window (GLFW): drag to orbit, right-drag/WASD to pan, scroll to zoom, F reframe, "
                "P screenshot, Esc quit. Sections: X on/off, N add a plane, [ ] move, , . turn, ; ' tilt, B box, C caps, "
                "H hatch, G handles; Ctrl+drag moves the plane (or box face) under the cursor, Ctrl+right-drag turns it, "
                "Ctrl+Shift+click adds one");
    sub->add_option("model", o->model, std::string(kModelArgumentHelp) +
                                           ", or a 3D Tiles tileset (tileset.json or its folder: ImGui panel with tau, "
                                           "metric, debug views and statistics; Tab switches orbit/fly (WASD, QE, mouse))")
        ->required();
    sub->add_option("--width", o->width, "Window width")->check(CLI::Range(64, 16384))->capture_default_str();
    sub->add_option("--height", o->height, "Window height")->check(CLI::Range(64, 16384))->capture_default_str();
    sub->add_flag("--no-vsync", o->noVsync, "Do not wait for the display's refresh");
    sub->add_option("--frames", o->frames, "Quit after this many frames (0 = run until closed)")->check(kNonNegative);
    sub->add_option("--screenshot", o->screenshot, "Write the last frame to this PNG (with --frames)");
    sub->add_option("--record", o->record, "Tilesets: record the camera as a path JSON (written at exit; R toggles)");
    addTilesetOptions(*sub, o->tiles);
    return [o] { return run(*o); };
}

} // namespace citylod::cli
