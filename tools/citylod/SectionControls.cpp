// Viewer section controls: keys and ImGui sliders mapped onto the runtime's SectionState (Section.h).
#include "SectionControls.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace citylod::cli {

void SectionControls::init(const Box3& bounds) {
    center = bounds.center();
    const glm::vec3 half(0.5 * bounds.size());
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

void SectionControls::panel() {
    if (!ImGui::CollapsingHeader("section (X)", ImGuiTreeNodeFlags_DefaultOpen)) return;
    ImGui::Combo("mode", &mode, "off\0planes\0box\0");
    ImGui::Checkbox("caps (C)", &caps);
    ImGui::SameLine();
    ImGui::Checkbox("hatch (H)", &hatching);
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
}

SectionState SectionControls::state() const {
    SectionState s;
    s.caps = caps;
    s.hatching = hatching;
    if (mode == 1) {
        for (const PlaneControl& p : planes) {
            const double az = glm::radians(double(p.azimuthDeg)), tilt = glm::radians(double(p.tiltDeg));
            const glm::dvec3 n(std::cos(tilt) * std::cos(az), std::cos(tilt) * std::sin(az), std::sin(tilt));
            const glm::dvec3 through = center + n * double(p.offset);
            s.planes.push_back(Plane{n, -glm::dot(n, through)});
        }
    } else if (mode == 2) {
        Box3 b;
        b.min = center + glm::dvec3(boxMin);
        b.max = center + glm::dvec3(boxMax);
        s.planes = sectionBoxPlanes(b);
    }
    return s;
}

} // namespace citylod::cli
