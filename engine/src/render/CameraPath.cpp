// Centripetal Catmull-Rom camera paths (Yuksel, Schaefer, Keyser: "Parameterization and applications of
// Catmull-Rom curves", CAD 2011), evaluated with the Barry-Goldman pyramid.

#include "citylod/engine/CameraPath.h"

#include "citylod/core/FileIo.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace citylod {

namespace {
// Knot spacing |p_i+1 - p_i|^alpha with alpha = 0.5; a tiny floor keeps repeated points well defined.
double knotStep(const glm::dvec3& a, const glm::dvec3& b) { return std::max(std::sqrt(glm::length(b - a)), 1e-6); }

glm::dvec3 lerpKnots(const glm::dvec3& a, const glm::dvec3& b, double ta, double tb, double t) {
    return (tb - t) / (tb - ta) * a + (t - ta) / (tb - ta) * b;
}
} // namespace

glm::dvec3 centripetalCatmullRom(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                 const glm::dvec3& p3, double u) {
    const double t0 = 0.0;
    const double t1 = t0 + knotStep(p0, p1);
    const double t2 = t1 + knotStep(p1, p2);
    const double t3 = t2 + knotStep(p2, p3);
    const double t = t1 + std::clamp(u, 0.0, 1.0) * (t2 - t1);
    const glm::dvec3 a1 = lerpKnots(p0, p1, t0, t1, t);
    const glm::dvec3 a2 = lerpKnots(p1, p2, t1, t2, t);
    const glm::dvec3 a3 = lerpKnots(p2, p3, t2, t3, t);
    const glm::dvec3 b1 = lerpKnots(a1, a2, t0, t2, t);
    const glm::dvec3 b2 = lerpKnots(a2, a3, t1, t3, t);
    return lerpKnots(b1, b2, t1, t2, t);
}

Result<CameraPath> CameraPath::fromKeyframes(std::vector<CameraKeyframe> keys) {
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const auto& k = keys[i];
        auto finite3 = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
        const bool finite = std::isfinite(k.time) && std::isfinite(k.fovyDegrees) && finite3(k.eye) && finite3(k.target);
        if (!finite) return makeError(ErrorCode::InvalidInput, "keyframe " + std::to_string(i) + ": non-finite value");
        if (glm::length(k.target - k.eye) <= 0.0)
            return makeError(ErrorCode::InvalidInput, "keyframe " + std::to_string(i) + ": eye equals target");
        if (k.fovyDegrees <= 0.0 || k.fovyDegrees >= 180.0)
            return makeError(ErrorCode::InvalidInput, "keyframe " + std::to_string(i) + ": fov must be in (0, 180)");
        if (i > 0 && !(k.time > keys[i - 1].time))
            return makeError(ErrorCode::InvalidInput, "keyframe " + std::to_string(i) + ": time " +
                                                          std::to_string(k.time) + " does not increase");
    }
    CameraPath p;
    p.keys_ = std::move(keys);
    return p;
}

Camera CameraPath::sample(double t, const Camera& base) const {
    Camera c = base;
    if (keys_.empty()) return c;
    if (keys_.size() == 1 || t <= keys_.front().time) {
        c.eye = keys_.front().eye;
        c.target = keys_.front().target;
        c.fovyDegrees = keys_.front().fovyDegrees;
        return c;
    }
    if (t >= keys_.back().time) {
        c.eye = keys_.back().eye;
        c.target = keys_.back().target;
        c.fovyDegrees = keys_.back().fovyDegrees;
        return c;
    }
    // Segment i holds t in [t_i, t_i+1); end tangents come from mirrored neighbours.
    const auto it = std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double v, const CameraKeyframe& k) { return v < k.time; });
    const std::size_t i = std::size_t(it - keys_.begin()) - 1;
    const CameraKeyframe& k1 = keys_[i];
    const CameraKeyframe& k2 = keys_[i + 1];
    const double u = (t - k1.time) / (k2.time - k1.time);
    auto point = [&](std::ptrdiff_t j, bool eye) -> glm::dvec3 {
        const auto n = std::ptrdiff_t(keys_.size());
        auto at = [&](std::ptrdiff_t m) { return eye ? keys_[std::size_t(m)].eye : keys_[std::size_t(m)].target; };
        if (j < 0) return 2.0 * at(0) - at(1);
        if (j >= n) return 2.0 * at(n - 1) - at(n - 2);
        return at(j);
    };
    const auto si = std::ptrdiff_t(i);
    c.eye = centripetalCatmullRom(point(si - 1, true), point(si, true), point(si + 1, true), point(si + 2, true), u);
    c.target = centripetalCatmullRom(point(si - 1, false), point(si, false), point(si + 1, false),
                                     point(si + 2, false), u);
    if (glm::length(c.target - c.eye) < 1e-6) c.target = c.eye + (k2.target - k2.eye);
    c.fovyDegrees = k1.fovyDegrees + u * (k2.fovyDegrees - k1.fovyDegrees);
    return c;
}

Result<CameraPath> parseCameraPath(const std::string& text, const std::string& name) {
    const auto doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_discarded()) return makeError(ErrorCode::InvalidInput, name + ": not valid JSON");
    if (!doc.is_object() || !doc.contains("keyframes") || !doc["keyframes"].is_array())
        return makeError(ErrorCode::InvalidInput, name + ": /keyframes: missing or not an array");
    std::vector<CameraKeyframe> keys;
    const auto& arr = doc["keyframes"];
    for (std::size_t i = 0; i < arr.size(); ++i) {
        const std::string where = name + ": /keyframes/" + std::to_string(i);
        const auto& k = arr[i];
        auto vec3 = [&](const char* key, glm::dvec3& out) -> Result<void> {
            if (!k.contains(key) || !k[key].is_array() || k[key].size() != 3)
                return makeError(ErrorCode::InvalidInput, where + "/" + key + ": expected [x, y, z]");
            for (int c = 0; c < 3; ++c) {
                if (!k[key][std::size_t(c)].is_number())
                    return makeError(ErrorCode::InvalidInput, where + "/" + key + ": not a number");
                out[c] = k[key][std::size_t(c)].get<double>();
            }
            return {};
        };
        if (!k.is_object()) return makeError(ErrorCode::InvalidInput, where + ": not an object");
        CameraKeyframe kf;
        if (!k.contains("t") || !k["t"].is_number())
            return makeError(ErrorCode::InvalidInput, where + "/t: missing or not a number");
        kf.time = k["t"].get<double>();
        if (auto r = vec3("eye", kf.eye); !r) return r.error();
        if (auto r = vec3("target", kf.target); !r) return r.error();
        if (k.contains("fov")) {
            if (!k["fov"].is_number()) return makeError(ErrorCode::InvalidInput, where + "/fov: not a number");
            kf.fovyDegrees = k["fov"].get<double>();
        }
        keys.push_back(kf);
    }
    if (keys.empty()) return makeError(ErrorCode::InvalidInput, name + ": /keyframes is empty");
    auto path = CameraPath::fromKeyframes(std::move(keys));
    if (!path) return makeError(ErrorCode::InvalidInput, name + ": " + path.error().message);
    return path;
}

Result<CameraPath> readCameraPath(const std::filesystem::path& file) {
    auto bytes = readFileBytes(file);
    if (!bytes) return bytes.error();
    return parseCameraPath(std::string(bytes->begin(), bytes->end()), file.string());
}

std::string cameraPathToJson(const CameraPath& path) {
    nlohmann::json doc;
    doc["format"] = "citylod-camera-path";
    doc["version"] = 1;
    doc["keyframes"] = nlohmann::json::array();
    for (const auto& k : path.keyframes())
        doc["keyframes"].push_back({{"t", k.time},
                                    {"eye", {k.eye.x, k.eye.y, k.eye.z}},
                                    {"target", {k.target.x, k.target.y, k.target.z}},
                                    {"fov", k.fovyDegrees}});
    return doc.dump(1) + "\n";
}

Result<void> writeCameraPath(const std::filesystem::path& file, const CameraPath& cameraPath) {
    return writeFileAtomic(file, cameraPathToJson(cameraPath));
}

} // namespace citylod
