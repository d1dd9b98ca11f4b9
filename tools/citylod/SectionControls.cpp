// Viewer section controls: keys and ImGui sliders mapped onto the runtime's SectionState (Section.h).
#include "SectionControls.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace citylod::cli {

void SectionControls::init(const Box3& b) {
    bounds = b;
    center = b.center();
    const glm::vec3 half(0.5 * b.size());
    extent = std::max({half.x, half.y, half.z, 1.0f});
    boxMin = -half * 0.5f;
    boxMax = half * 0.5f;
    boxMin.z = -half.z - 1.0f;
}

bool SectionControls::key(int k) {
    PlaneControl& p = planes[std::size_t(std::clamp(selected, 0, int(planes.size()) - 1))];
    const float step = extent * 0.02f;
    switch (k) {
    case GLFW_KEY_X: mode = mode == 0 ? 1 : 0; return true;
    case GLFW_KEY_B: mode = mode == 2 ? 1 : 2; return true;
    case GLFW_KEY_C: caps = !caps; return true;
    case GLFW_KEY_H: hatching = !hatching; return true;
    case GLFW_KEY_G: handles = !handles; return true;
    case GLFW_KEY_N:
        if (planes.size() < std::size_t(kMaxSectionPlanes)) {
            planes.push_back(PlaneControl{p.azimuthDeg + 90.0f, 0.0f, 0.0f});
            selected = int(planes.size()) - 1;
            if (mode == 0) mode = 1;
        }
        return true;
    case GLFW_KEY_BACKSPACE:
        if (planes.size() > 1) {
            planes.erase(planes.begin() + selected);
            selected = std::min(selected, int(planes.size()) - 1);
        }
        return true;
    case GLFW_KEY_LEFT_BRACKET: p.offset -= step; return true;
    case GLFW_KEY_RIGHT_BRACKET: p.offset += step; return true;
    case GLFW_KEY_COMMA: p.azimuthDeg -= 5.0f; return true;
    case GLFW_KEY_PERIOD: p.azimuthDeg += 5.0f; return true;
    case GLFW_KEY_SEMICOLON: p.tiltDeg = std::max(p.tiltDeg - 5.0f, -90.0f); return true;
    case GLFW_KEY_APOSTROPHE: p.tiltDeg = std::min(p.tiltDeg + 5.0f, 90.0f); return true;
    default:
        if (k >= GLFW_KEY_1 && k <= GLFW_KEY_6 && k - GLFW_KEY_1 < int(planes.size())) {
            selected = k - GLFW_KEY_1;
            return true;
        }
        return false;
    }
}

bool SectionControls::mouseDown(const Ray& ray, int button, int mods) {
    drag_ = Drag{};
    if (!(mods & GLFW_MOD_CONTROL)) return false;
    if (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_SHIFT)) {
        // A new plane through the clicked point; with the section off (or a box) it starts a plane section
        // with this plane only.
        const Plane p = planeFacingAway(ray, bounds);
        const glm::dvec2 a = anglesOf(p.normal);
        const PlaneControl added{float(a.x), float(a.y), float(offsetThrough(a.x, a.y, -p.d * p.normal, center))};
        if (mode != 1) planes.clear(), mode = 1;
        if (planes.size() >= std::size_t(kMaxSectionPlanes)) return true;
        planes.push_back(added);
        selected = int(planes.size()) - 1;
        return true;
    }
    if (mode == 2 && button == GLFW_MOUSE_BUTTON_LEFT) {
        Box3 box;
        box.min = center + glm::dvec3(boxMin);
        box.max = center + glm::dvec3(boxMax);
        const auto hit = intersectBox(ray, box);
        if (!hit) return false;
        const int axis = hit->face / 2;
        const glm::dvec3 grab = ray.at(hit->t);
        drag_ = Drag{DragKind::BoxFace, hit->face, grab, grab[axis]};
        return true;
    }
    if (mode != 1 || (button != GLFW_MOUSE_BUTTON_LEFT && button != GLFW_MOUSE_BUTTON_RIGHT)) return false;
    const std::vector<Plane> world = state().planes;
    if (world.empty()) return false;
    auto hit = pickSectionPlane(ray, world, bounds, double(extent) * 0.05);
    if (!hit) {  // nothing under the cursor: the selected plane, where the ray meets it
        const int s = std::clamp(selected, 0, int(world.size()) - 1);
        const auto t = intersectPlane(ray, world[std::size_t(s)]);
        if (!t) return false;
        hit = PlaneHit{s, ray.at(*t), *t};
    }
    selected = hit->plane;
    const DragKind kind = button == GLFW_MOUSE_BUTTON_LEFT ? DragKind::Move : DragKind::Turn;
    drag_ = Drag{kind, hit->plane, hit->point, double(planes[std::size_t(hit->plane)].offset)};
    return true;
}

void SectionControls::hover(const Ray& ray) {
    hovered_ = -1;
    if (mode == 2) {
        Box3 box;
        box.min = center + glm::dvec3(boxMin);
        box.max = center + glm::dvec3(boxMax);
        if (const auto hit = intersectBox(ray, box)) hovered_ = hit->face;
    } else if (mode == 1) {
        if (const auto hit = pickSectionPlane(ray, state().planes, bounds, double(extent) * 0.05)) hovered_ = hit->plane;
    }
}

void SectionControls::mouseMove(const Ray& ray, double dx, double dy) {
    if (drag_.kind == DragKind::BoxFace) {
        const int axis = drag_.index / 2;
        glm::dvec3 e(0.0);
        e[axis] = 1.0;
        const auto s = dragAlongAxis(ray, drag_.grab, e);
        if (!s) return;
        const float coord = float(drag_.start + *s - center[axis]);  // relative to the centre, as boxMin/Max
        if (drag_.index % 2 == 0) boxMax[axis] = std::max(coord, boxMin[axis] + 0.01f);
        else boxMin[axis] = std::min(coord, boxMax[axis] - 0.01f);
        return;
    }
    if (drag_.index < 0 || drag_.index >= int(planes.size())) return;
    PlaneControl& p = planes[std::size_t(drag_.index)];
    if (drag_.kind == DragKind::Move) {
        const auto s = dragAlongAxis(ray, drag_.grab, normalFromAngles(p.azimuthDeg, p.tiltDeg));
        if (s) p.offset = float(drag_.start + *s);
    } else if (drag_.kind == DragKind::Turn) {
        // 0.3 degrees per pixel; the grabbed point stays on the plane.
        p.azimuthDeg = std::remainder(p.azimuthDeg - float(dx) * 0.3f, 360.0f);
        p.tiltDeg = std::clamp(p.tiltDeg - float(dy) * 0.3f, -90.0f, 90.0f);
        p.offset = float(offsetThrough(p.azimuthDeg, p.tiltDeg, drag_.grab, center));
    }
}

void SectionControls::panel() {
    if (!ImGui::CollapsingHeader("section (X)", ImGuiTreeNodeFlags_DefaultOpen)) return;
    ImGui::Combo("mode", &mode, "off\0planes\0box\0");
    ImGui::Checkbox("caps (C)", &caps);
    ImGui::SameLine();
    ImGui::Checkbox("hatch (H)", &hatching);
    ImGui::SameLine();
    ImGui::Checkbox("handles (G)", &handles);
    if (mode == 1) {
        for (std::size_t i = 0; i < planes.size(); ++i) {
            ImGui::PushID(int(i));
            PlaneControl& p = planes[i];
            if (ImGui::RadioButton(("plane " + std::to_string(i + 1)).c_str(), selected == int(i))) selected = int(i);
            ImGui::SliderFloat("offset (m)", &p.offset, -extent, extent, "%.2f");
            ImGui::SliderFloat("azimuth", &p.azimuthDeg, -180.0f, 180.0f, "%.0f deg");
            ImGui::SliderFloat("tilt", &p.tiltDeg, -90.0f, 90.0f, "%.0f deg");
            ImGui::PopID();
        }
        if (planes.size() < std::size_t(kMaxSectionPlanes) && ImGui::Button("add plane (N)")) key(GLFW_KEY_N);
        if (planes.size() > 1) {
            ImGui::SameLine();
            if (ImGui::Button("remove selected (Backspace)")) key(GLFW_KEY_BACKSPACE);
        }
    } else if (mode == 2) {
        ImGui::DragFloat3("box min (m)", &boxMin.x, extent * 0.005f, -2.0f * extent, 2.0f * extent, "%.1f");
        ImGui::DragFloat3("box max (m)", &boxMax.x, extent * 0.005f, -2.0f * extent, 2.0f * extent, "%.1f");
        boxMax = glm::max(boxMax, boxMin + glm::vec3(0.01f));
    }
    ImGui::TextDisabled("[ ] move, , . turn, ; ' tilt, 1-6 select, B box");
    ImGui::TextDisabled("Ctrl+drag: move plane / box face, Ctrl+right-drag: turn, Ctrl+Shift+click: add");
}

SectionState SectionControls::state() const {
    SectionState s;
    s.caps = caps;
    s.hatching = hatching;
    s.handles = handles;
    // The highlighted handle: the one being dragged, else the one under the cursor, else (planes) the
    // selected plane, so the keys' target is visible too.
    const int active = drag_.kind != DragKind::None ? drag_.index : hovered_;
    if (mode == 1) {
        for (const PlaneControl& p : planes) s.planes.push_back(planeFromAngles(p.azimuthDeg, p.tiltDeg, p.offset, center));
        s.activeHandle = active >= 0 ? active : selected;
    } else if (mode == 2) {
        Box3 b;
        b.min = center + glm::dvec3(boxMin);
        b.max = center + glm::dvec3(boxMax);
        s.planes = sectionBoxPlanes(b);
        s.box = b;
        s.activeHandle = active;
    }
    return s;
}

} // namespace citylod::cli
