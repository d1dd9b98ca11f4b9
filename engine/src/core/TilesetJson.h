#pragma once
// Internal helpers shared by the tileset reader and writer (engine/src only): checked access to JSON
// values that turns every defect into an Error naming the file, the JSON pointer and the reason.

#include "citylod/core/Result.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace citylod::tileset_json {

using Json = nlohmann::json;

inline Error invalid(const std::string& file, const std::string& pointer, const std::string& reason) {
    return makeError(ErrorCode::InvalidInput, file + ": " + (pointer.empty() ? "/" : pointer) + ": " + reason);
}
inline Error unsupported(const std::string& file, const std::string& pointer, const std::string& reason) {
    return makeError(ErrorCode::Unsupported, file + ": " + (pointer.empty() ? "/" : pointer) + ": " + reason);
}

inline const char* typeName(const Json& v) { return v.type_name(); }

// Reads a finite number; `what` describes the value for the message.
inline Result<double> finiteNumber(const Json& v, const std::string& file, const std::string& pointer) {
    if (!v.is_number()) return invalid(file, pointer, std::string("expected a number, found ") + typeName(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) return invalid(file, pointer, "number is not finite");
    return d;
}

// Reads an array of exactly n finite numbers into out[0..n).
inline Result<void> numberArray(const Json& v, std::size_t n, double* out, const std::string& file,
                                const std::string& pointer) {
    if (!v.is_array()) return invalid(file, pointer, std::string("expected an array, found ") + typeName(v));
    if (v.size() != n)
        return invalid(file, pointer,
                       "expected " + std::to_string(n) + " numbers, found " + std::to_string(v.size()) + " elements");
    for (std::size_t i = 0; i < n; ++i) {
        auto d = finiteNumber(v[i], file, pointer + "/" + std::to_string(i));
        if (!d) return d.error();
        out[i] = *d;
    }
    return {};
}

} // namespace citylod::tileset_json
