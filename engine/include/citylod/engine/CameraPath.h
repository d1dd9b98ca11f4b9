#pragma once
// Camera paths: keyframes (time, eye, target, field of view) in the world frame (metres, z up), played back
// with a centripetal Catmull-Rom spline (alpha = 0.5; Yuksel, Schaefer, Keyser 2011: no cusps or
// self-intersections within a segment, unlike the uniform variant) through eye and target separately.
//
// File format (JSON, written atomically):
//   {"format": "citylod-camera-path", "version": 1,
//    "keyframes": [{"t": 0.0, "eye": [x, y, z], "target": [x, y, z], "fov": 45.0}, ...]}
// t in seconds, strictly increasing; fov optional (vertical degrees, default 45).

#include "citylod/core/Result.h"
#include "citylod/engine/Camera.h"

#include <filesystem>
#include <string>
#include <vector>

namespace citylod {

struct CameraKeyframe {
    double time = 0.0;  // seconds
    glm::dvec3 eye{0.0};
    glm::dvec3 target{0.0, 1.0, 0.0};
    double fovyDegrees = 45.0;
};

class CameraPath {
public:
    CameraPath() = default;
    // Fails with InvalidInput unless times strictly increase and eye != target in every keyframe.
    static Result<CameraPath> fromKeyframes(std::vector<CameraKeyframe> keys);

    const std::vector<CameraKeyframe>& keyframes() const { return keys_; }
    bool empty() const { return keys_.empty(); }
    double startTime() const { return keys_.empty() ? 0.0 : keys_.front().time; }
    double endTime() const { return keys_.empty() ? 0.0 : keys_.back().time; }
    double duration() const { return endTime() - startTime(); }

    // The camera at time t (clamped to the path's span); near/far/up come from `base`.
    Camera sample(double t, const Camera& base) const;

private:
    std::vector<CameraKeyframe> keys_;
};

// Centripetal Catmull-Rom through p1..p2 (p0 and p3 shape the tangents), u in [0, 1].
glm::dvec3 centripetalCatmullRom(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                 const glm::dvec3& p3, double u);

Result<CameraPath> parseCameraPath(const std::string& json, const std::string& name);
Result<CameraPath> readCameraPath(const std::filesystem::path& path);
std::string cameraPathToJson(const CameraPath& path);
Result<void> writeCameraPath(const std::filesystem::path& path, const CameraPath& cameraPath);

} // namespace citylod
