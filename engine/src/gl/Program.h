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
    // The same with `defines` ("#define NAME 1" lines) placed after each shader's #version line; a #line
    // directive after them keeps compile errors pointing at the file's own line numbers.
    static Result<Program> fromEmbedded(std::initializer_list<std::string_view> shaderNames, std::string_view defines);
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

    // By location (uniform(name), looked up once): for uniforms set on every draw.
    void set(GLint location, int v) const { glProgramUniform1i(id(), location, v); }
    void set(GLint location, const glm::vec2& v) const { glProgramUniform2fv(id(), location, 1, &v.x); }
    void set(GLint location, const glm::vec4& v) const { glProgramUniform4fv(id(), location, 1, &v.x); }
    void set(GLint location, const glm::mat4& m) const { glProgramUniformMatrix4fv(id(), location, 1, GL_FALSE, &m[0][0]); }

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

// `source` with `defines` inserted after its #version line, then "#line 2" so that the driver numbers the
// lines as in the file. An error (naming `path`) when the first line is not #version.
Result<std::string> insertDefines(std::string_view source, std::string_view defines, std::string_view path);

// Rewrites a driver info log so "0:12(5): error" style positions name `path` and the line.
std::string annotateShaderLog(std::string_view log, std::string_view path);

} // namespace citylod::gl
