#pragma once
// Section controls of the viewer: planes given by azimuth, tilt and an offset from the model centre
// (so a slider drags a plane along its normal and two sliders rotate it), or a section box; toggles for
// caps and hatching. Keys: X section on/off, N add a plane (up to six), Backspace remove the selected one,
// 1-6 select, [ ] move it along its normal, , . turn it about z, ; ' tilt it, B box mode, C caps, H hatch,
// G handles (drawn: plane outlines with normal arrows, or the box's edges and face marks, SectionGizmo.h;
// the plane or face under the cursor, or being dragged, else the selected plane, is drawn highlighted).
// Mouse (the math is GL-free in SectionPick.h): Ctrl + left drag moves the plane under the cursor along
// its normal (in box mode: the box face under the cursor along its axis), Ctrl + right drag turns the
// plane under the cursor about the grabbed point (left-right: azimuth, up-down: tilt), Ctrl + Shift +
// left click adds a plane through the clicked point facing away from the camera.
#include "citylod/core/Bounds.h"
#include "citylod/engine/Section.h"
#include "citylod/engine/SectionPick.h"

#include <vector>

namespace citylod::cli {

struct SectionControls {
    struct PlaneControl {
        float azimuthDeg = 0.0f;  // normal direction in the xy plane, from +x towards +y
        float tiltDeg = 0.0f;     // normal above the horizon (90: the plane is horizontal, keeps above)
        float offset = 0.0f;      // metres from the model centre along the normal
    };
    int mode = 0;  // 0 off, 1 planes, 2 box
    std::vector<PlaneControl> planes{PlaneControl{}};
    int selected = 0;
    glm::vec3 boxMin{0.0f}, boxMax{0.0f};  // metres relative to the model centre
    bool caps = true, hatching = true, handles = true;
    glm::dvec3 center{0.0};
    float extent = 10.0f;
    Box3 bounds;  // the model's: planes are grabbed where they cross it

    void init(const Box3& bounds);
    // Mouse handles. `ray`: cursorRay of the current camera; button, mods: GLFW's. mouseDown returns true
    // when it took the press (a plane, face or new plane; the camera must not move then).
    bool mouseDown(const Ray& ray, int button, int mods);
    void mouseMove(const Ray& ray, double dxPixels, double dyPixels);
    void mouseUp() { drag_ = Drag{}; }
    // The cursor moved with no drag: remembers the plane or box face under it (highlighted handle).
    void hover(const Ray& ray);
    bool dragging() const { return drag_.kind != DragKind::None; }
    // Returns true when the key changed something.
    bool key(int glfwKey);
    // Draws the ImGui section block (inside an open window).
    void panel();
    SectionState state() const;

private:
    enum class DragKind { None, Move, Turn, BoxFace };
    struct Drag {
        DragKind kind = DragKind::None;
        int index = -1;         // plane index or box face (sectionBoxPlanes order)
        glm::dvec3 grab{0.0};   // the grabbed point (world)
        double start = 0.0;     // plane offset or face coordinate (world) when grabbed
    };
    Drag drag_;
    int hovered_ = -1;  // plane index or box face under the cursor; -1 none
};

} // namespace citylod::cli
