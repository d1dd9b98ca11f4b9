#pragma once
// Linked GLSL program built from embedded shader files. A compile error is reported as
// "<shader path>:<line>: <message>" so it points at the file in shaders/, not at a string in C++.

#include "GlObject.h"
#include "citylod/core/Result.h"

#include <glm/glm.hpp>

#include <initializer_list>
#include <string>
#include <string_view>
#include <unordered_map>

namespace citylod::gl {

class Program {
public:
    // Each name is an embedded shader ("mesh.vert"); the stage comes from the extension
    // (.vert .frag .geom .comp .tesc .tese).
    static Result<Program> fromEmbedded(std::initializer_list<std::string_view> shaderNames);
    // From source text directly; `path` labels the source in error messages (used by tests).
    struct Source {
        GLenum stage;
        std::string path;
        std::string text;
    };
    static Result<Program> fromSources(std::initializer_list<Source> sources);

    void use() const { glUseProgram(handle_.id()); }
    GLuint id() const { return handle_.id(); }
    GLint uniform(const char* name) const;

    void set(const char* name, int v) const { glProgramUniform1i(id(), uniform(name), v); }
    void set(const char* name, float v) const { glProgramUniform1f(id(), uniform(name), v); }
    void set(const char* name, const glm::vec2& v) const { glProgramUniform2fv(id(), uniform(name), 1, &v.x); }
    void set(const char* name, const glm::vec3& v) const { glProgramUniform3fv(id(), uniform(name), 1, &v.x); }
    void set(const char* name, const glm::vec4& v) const { glProgramUniform4fv(id(), uniform(name), 1, &v.x); }
    void set(const char* name, const glm::mat4& m) const {
        glProgramUniformMatrix4fv(id(), uniform(name), 1, GL_FALSE, &m[0][0]);
    }

private:
    GlObject<deleteProgram> handle_;
    mutable std::unordered_map<std::string, GLint> uniforms_;
};

// Rewrites a driver info log so "0:12(5): error" style positions name `path` and the line.
std::string annotateShaderLog(std::string_view log, std::string_view path);

} // namespace citylod::gl
