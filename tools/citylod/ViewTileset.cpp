// citylod view <tileset>: the streamed tileset in a GLFW window with an ImGui panel (tau, metric, debug
// views, statistics, screenshot, path recording), orbit and fly cameras. Uploads are time-boxed and
// decoding runs on workers (TilesetView), so the window stays responsive while tiles stream.

#include "ViewTileset.h"
#include "OpenPlatform.h"
#include "SectionControls.h"

#include "citylod/engine/CameraPath.h"
#include "citylod/engine/Platform.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/TilesetView.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace citylod::cli {

namespace {
using Clock = std::chrono::steady_clock;

// Orbit around a target or fly from an eye: yaw/pitch in radians (yaw 0 looks along +x).
struct CameraRig {
    bool fly = false;
    glm::dvec3 target{0.0};  // orbit centre
    glm::dvec3 eye{0.0};     // fly position
    double yaw = glm::radians(45.0), pitch = glm::radians(-30.0), distance = 10.0;

    glm::dvec3 forward() const {
        return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
    }
    Camera camera(const Camera& base) const {
        Camera c = base;
        if (fly) {
            c.eye = eye;
            c.target = eye + forward();
        } else {
            c.target = target;
            c.eye = target - forward() * distance;
        }
        return c;
    }
    void toFly() {
        if (fly) return;
        eye = target - forward() * distance;
        fly = true;
    }
    void toOrbit(double orbitDistance) {
        if (!fly) return;
        distance = orbitDistance;
        target = eye + forward() * distance;
        fly = false;
    }
};

// RAII for the ImGui context and its GLFW / OpenGL 3 backends.
struct ImGuiSession {
    bool ok = false;
    explicit ImGuiSession(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
        ImGui::StyleColorsDark();
        // install_callbacks: ImGui chains to the platform's callbacks, so both see every event.
        ok = ImGui_ImplGlfw_InitForOpenGL(window, true) && ImGui_ImplOpenGL3_Init("#version 450");
    }
    ~ImGuiSession() {
        if (ok) {
            ImGui_ImplOpenGL3_Shutdown();
            ImGui_ImplGlfw_Shutdown();
        }
        ImGui::DestroyContext();
    }
    ImGuiSession(const ImGuiSession&) = delete;
    ImGuiSession& operator=(const ImGuiSession&) = delete;
};
} // namespace

Result<void> viewTileset(const TilesetViewArgs& o) {
    auto viewOptions = o.tiles.toViewOptions();
    if (!viewOptions) return viewOptions.error();
    auto tree = readTilesetArgument(o.tileset);  // bad input is reported before a window opens
    if (!tree) return tree.error();
    auto platform = openWindow(o.width, o.height, !o.noVsync, "citylod - " + o.tileset);
    if (!platform) return platform.error();
    auto& p = **platform;
    auto renderer = Renderer::create();
    if (!renderer) return renderer.error();
    auto opened = TilesetView::open(std::move(*tree), *renderer, *viewOptions);
    if (!opened) return opened.error();
    TilesetView& view = **opened;
    TilesetViewOptions options = *viewOptions;
    GLFWwindow* window = glfwGetCurrentContext();
    if (!window) return makeError(ErrorCode::Platform, "view: no current GLFW window for the ImGui panel");
    ImGuiSession imgui(window);
    if (!imgui.ok) return makeError(ErrorCode::Platform, "view: ImGui backends failed to initialise (GLFW / OpenGL 3)");

    const Box3 bounds = view.bounds();
    const double radius = std::max(bounds.radius(), 1.0);
    const Camera framed = frameBox(bounds, double(o.width) / o.height, 45.0);
    CameraRig rig;
    auto reframe = [&] {
        rig = CameraRig{};
        rig.target = framed.target;
        const glm::dvec3 d = framed.target - framed.eye;
        rig.distance = glm::length(d);
        rig.yaw = std::atan2(d.y, d.x);
        rig.pitch = std::asin(d.z / rig.distance);
    };
    reframe();

    SectionControls section;
    section.init(bounds);
    bool dragging = false, panning = false, screenshotRequested = false, escape = false;
    bool recording = !o.record.empty();
    double lastX = 0, lastY = 0;
    std::set<int> held;  // keys held down (fly movement is integrated per frame)
    p.setEventHandler([&](const InputEvent& e) {
        const ImGuiIO& io = ImGui::GetIO();
        switch (e.type) {
        case InputEventType::MouseButton:
            if (io.WantCaptureMouse && e.action == GLFW_PRESS) break;
            // Section handles first (Ctrl + drag, SectionControls.h); a press they take does not move the camera.
            if (e.action == GLFW_RELEASE && section.dragging()) section.mouseUp();
            if (e.action == GLFW_PRESS &&
                section.mouseDown(cursorRay(rig.camera(framed), e.x, e.y, io.DisplaySize.x, io.DisplaySize.y), e.key,
                                  e.mods)) {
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
                section.mouseMove(cursorRay(rig.camera(framed), e.x, e.y, io.DisplaySize.x, io.DisplaySize.y), dx, dy);
            } else if (dragging) {
                rig.yaw -= dx * 0.005;
                rig.pitch = std::clamp(rig.pitch - dy * 0.005, glm::radians(-89.0), glm::radians(89.0));
            } else if (panning && !rig.fly) {
                const glm::dvec3 right(std::sin(rig.yaw), -std::cos(rig.yaw), 0.0);
                const glm::dvec3 ahead(std::cos(rig.yaw), std::sin(rig.yaw), 0.0);
                rig.target += (-right * dx + ahead * dy) * rig.distance * 0.0015;
            } else if (!dragging && !panning && !io.WantCaptureMouse) {
                // Highlights the handle a Ctrl + drag would grab.
                section.hover(cursorRay(rig.camera(framed), e.x, e.y, io.DisplaySize.x, io.DisplaySize.y));
            }
            break;
        }
        case InputEventType::Scroll:
            if (io.WantCaptureMouse) break;
            if (rig.fly) rig.eye += rig.forward() * (e.y * radius * 0.02);
            else rig.distance = std::clamp(rig.distance * std::pow(0.9, e.y), radius * 0.005, radius * 20.0);
            break;
        case InputEventType::Key:
            if (e.action == GLFW_RELEASE) {
                held.erase(e.key);
                break;
            }
            if (io.WantCaptureKeyboard) break;
            held.insert(e.key);
            if (e.action != GLFW_PRESS) break;
            if (e.key == GLFW_KEY_ESCAPE) escape = true;
            if (e.key == GLFW_KEY_F) reframe();
            if (e.key == GLFW_KEY_P) screenshotRequested = true;
            if (e.key == GLFW_KEY_TAB) {
                if (rig.fly) rig.toOrbit(std::max(radius * 0.3, 10.0));
                else rig.toFly();
            }
            if (e.key == GLFW_KEY_R) recording = !recording;
            section.key(e.key);
            break;
        default: break;
        }
    });

    std::vector<CameraKeyframe> recorded;
    const auto start = Clock::now();
    auto last = start;
    double lastRecord = -1.0;
    std::vector<float> frameTimes(120, 0.0f);
    std::size_t frameTimeAt = 0;
    float tau = float(options.lod.pixelThreshold), sse = float(options.lod.sseThreshold);
    int metric = options.lod.metric == LodMetric::ScreenPixels ? 0 : 1;
    int debug = static_cast<int>(options.debug);
    bool wireframeOverlay = false;
    RenderSettings settings;

    for (int frame = 1; p.pollEvents() && !escape; ++frame) {
        const auto now = Clock::now();
        const double dt = std::min(0.1, std::chrono::duration<double>(now - last).count());
        last = now;
        const double elapsed = std::chrono::duration<double>(now - start).count();
        // Fly: WASD along the view, Q/E down/up, Shift faster; orbit: WASD pans the target.
        {
            const double speed = radius * 0.25 * (held.count(GLFW_KEY_LEFT_SHIFT) ? 4.0 : 1.0) * dt;
            const glm::dvec3 f = rig.fly ? rig.forward() : glm::dvec3(std::cos(rig.yaw), std::sin(rig.yaw), 0.0);
            const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(0, 0, 1)));
            glm::dvec3 move(0.0);
            if (held.count(GLFW_KEY_W)) move += f;
            if (held.count(GLFW_KEY_S)) move -= f;
            if (held.count(GLFW_KEY_D)) move += r;
            if (held.count(GLFW_KEY_A)) move -= r;
            if (held.count(GLFW_KEY_E)) move.z += 1.0;
            if (held.count(GLFW_KEY_Q)) move.z -= 1.0;
            if (rig.fly) rig.eye += move * speed;
            else rig.target += move * speed * std::max(rig.distance / radius, 0.05);
        }
        Camera cam = rig.camera(framed);
        fitDepthRange(cam, bounds);
        if (recording && elapsed - lastRecord >= 0.25) {
            recorded.push_back({elapsed, cam.eye, cam.target, cam.fovyDegrees});
            lastRecord = elapsed;
        }
        const Extent extent = p.framebufferSize();
        if (extent.width == 0 || extent.height == 0) continue;

        settings.wireframe = wireframeOverlay;
        settings.section = section.state();
        const TilesetFrameStats& st = view.frame(p.drawFramebuffer(), extent, cam, settings);
        frameTimes[frameTimeAt++ % frameTimes.size()] = float(dt * 1000.0);

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(340, 0), ImGuiCond_FirstUseEver);
        ImGui::Begin("citylod");
        bool changed = false;
        changed |= ImGui::Combo("metric", &metric, "pixels (projected diameter)\0screen-space error\0");
        if (metric == 0) changed |= ImGui::SliderFloat("tau (px)", &tau, 5.0f, 2000.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
        else changed |= ImGui::SliderFloat("max SSE (px)", &sse, 0.5f, 256.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
        changed |= ImGui::Combo("debug", &debug, "none\0colour by level\0bounding volumes\0wireframe\0");
        ImGui::Checkbox("wireframe overlay (all views)", &wireframeOverlay);
        changed |= ImGui::Checkbox("occlusion culling", &options.occlusionCulling);
        // Frame budget (FrameBudget.h): 0 is off; the slider's top is a 5 FPS floor. Under vsync a budget
        // below the refresh period can never be met, so it would hold the threshold at its cap.
        float budget = float(options.frameBudget.budgetMs);
        if (ImGui::SliderFloat("frame budget (ms, 0 off)", &budget, 0.0f, 200.0f, "%.0f")) {
            options.frameBudget.budgetMs = std::max(0.0f, budget);
            changed = true;
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("raise tau while frames average over this; with vsync keep it above the refresh period");
        if (options.frameBudget.budgetMs > 0.0)
            ImGui::Text("  threshold now %.2fx: %s %.0f", st.thresholdScale, metric == 0 ? "tau" : "SSE",
                        (metric == 0 ? tau : sse) * st.thresholdScale);
        // Decode pacing (StreamerOptions::decodeCoreShare): on a machine with few cores, decoding bursts
        // take the cores from drawing; a share spreads them over more frames.
        float decodeShare = float(options.stream.decodeCoreShare);
        if (ImGui::SliderFloat("decode share (cores, 0 off)", &decodeShare, 0.0f, 2.0f, "%.2f")) {
            options.stream.decodeCoreShare = std::max(0.0f, decodeShare);
            changed = true;
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("hold the decoding threads to this share of one core on average; tiles arrive later");
        int fadeFrames = int(options.crossFadeFrames);
        if (ImGui::SliderInt("cross-fade (frames)", &fadeFrames, 0, 30)) {
            options.crossFadeFrames = std::uint32_t(std::max(fadeFrames, 0));
            changed = true;
        }
        if (changed) {
            options.lod.metric = metric == 0 ? LodMetric::ScreenPixels : LodMetric::ScreenSpaceError;
            options.lod.pixelThreshold = tau;
            options.lod.sseThreshold = sse;
            options.debug = static_cast<DebugView>(debug);
            view.setOptions(options);
        }
        bool fly = rig.fly;
        if (ImGui::Checkbox("fly camera (Tab)", &fly)) {
            if (fly) rig.toFly();
            else rig.toOrbit(std::max(radius * 0.3, 10.0));
        }
        ImGui::Separator();
        ImGui::PlotLines("##ft", frameTimes.data(), int(frameTimes.size()), int(frameTimeAt % frameTimes.size()),
                         "frame ms", 0.0f, 66.0f, ImVec2(0, 40));
        ImGui::Text("frame %.1f ms (%.0f FPS), CPU %.2f ms, select %.2f ms, upload %.2f ms", dt * 1000.0,
                    dt > 0 ? 1.0 / dt : 0.0, st.frameCpuMs, st.selectMs, st.uploadMs);
        if (st.render.gpuMs) ImGui::Text("GPU %.2f ms (timer query)", *st.render.gpuMs);
        ImGui::Text("%zu triangles, %zu draws, %u nodes", st.render.triangles + st.render.backFacingTriangles,
                    st.render.draws, st.drawnNodes);
        if (st.render.backFacingTriangles > 0)
            ImGui::Text("facing away: %zu of them left out before drawing", st.render.backFacingTriangles);
        if (options.crossFadeFrames > 0)
            ImGui::Text("cross-fading: %u nodes in, %u out", st.fadingIn, st.fadingOut);
        if (options.occlusionCulling)
            ImGui::Text("occluded: %u nodes, %llu triangles (read-back %.2f ms, tests %.2f ms)", st.occludedNodes,
                        static_cast<unsigned long long>(st.occludedTriangles), st.occlusionMs, st.occlusionTestMs);
        for (int l = 0; l < kStatLevels; ++l)
            if (st.nodesPerLevel[std::size_t(l)]) {
                const glm::vec3 c = levelColor(l);
                ImGui::TextColored(ImVec4(c.x, c.y, c.z, 1.0f), "  level %d: %u nodes", l, st.nodesPerLevel[std::size_t(l)]);
            }
        section.panel();
        if (settings.section.active())
            ImGui::Text("section: %zu planes, %zu caps, %zu open features uncapped", settings.section.planes.size(),
                        st.render.sectionCaps, st.render.sectionOpenFeatures);
        ImGui::Text("resident %.1f MiB in %u tiles", double(st.residentBytes) / 1048576.0, st.residentTiles);
        ImGui::Text("loads in flight %u, queued %u, wanted %u, failed %llu", st.loadsInFlight, st.queued,
                    st.loadCandidates, static_cast<unsigned long long>(st.failedTiles));
        if (st.refreshing > 0)  // tiles trimmed for a smaller tau getting their finer texture levels
            ImGui::Text("refreshing %u tiles for the larger tau", st.refreshing);
        ImGui::Separator();
        if (ImGui::Button("screenshot (P)")) screenshotRequested = true;
        ImGui::SameLine();
        if (ImGui::Button(recording ? "stop recording (R)" : "record path (R)")) recording = !recording;
        if (recording) ImGui::Text("recording: %zu keyframes", recorded.size());
        ImGui::TextDisabled("drag: look/orbit, right-drag: pan, WASD/QE: move, F: reframe");
        ImGui::TextDisabled("sections: Ctrl+drag move, Ctrl+right-drag turn, Ctrl+Shift+click add, G handles");
        ImGui::End();
        ImGui::Render();
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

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

    if (!o.record.empty()) {
        // The camera at exit ends the recording.
        const double end = std::chrono::duration<double>(Clock::now() - start).count();
        const Camera cam = rig.camera(framed);
        if (recorded.empty() || end > recorded.back().time) recorded.push_back({end, cam.eye, cam.target, cam.fovyDegrees});
        if (recorded.size() < 2) {
            spdlog::warn("--record {}: fewer than two keyframes recorded, nothing written", o.record);
        } else {
            auto path = CameraPath::fromKeyframes(std::move(recorded));
            if (!path) return path.error();
            if (auto w = writeCameraPath(o.record, *path); !w) return w;
            spdlog::info("wrote {} ({} keyframes)", o.record, path->keyframes().size());
        }
    }
    return {};
}

} // namespace citylod::cli
