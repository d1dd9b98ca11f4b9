#pragma once
// Shaders are files in shaders/ embedded at build time (cmake/EmbedShaders.cmake); this is their registry.

#include <string_view>

namespace citylod::shaders {

struct EmbeddedShader {
    std::string_view name;    // file name, e.g. "mesh.frag"
    std::string_view path;    // source path at build time, for error messages
    std::string_view source;  // GLSL text
};

// nullptr when no shader of that name was embedded.
const EmbeddedShader* find(std::string_view name);

} // namespace citylod::shaders
