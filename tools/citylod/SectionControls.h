#pragma once
// Section controls of the viewer: planes given by azimuth, tilt and an offset from the model centre
// (so a slider drags a plane along its normal and two sliders rotate it), or a section box; toggles for
// caps and hatching. Keys: X section on/off, N add a plane (up to six), Backspace remove the selected one,
// 1-6 select, [ ] move it along its normal, , . turn it about z, ; ' tilt it, B box mode, C caps, H hatch.
#include "citylod/core/Bounds.h"
#include "citylod/engine/Section.h"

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
    bool caps = true, hatching = true;
    glm::dvec3 center{0.0};
    float extent = 10.0f;

    void init(const Box3& bounds);
    // Returns true when the key changed something.
    bool key(int glfwKey);
    // Draws the ImGui section block (inside an open window).
    void panel();
    SectionState state() const;
};

} // namespace citylod::cli
