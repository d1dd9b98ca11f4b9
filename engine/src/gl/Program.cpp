#include "Program.h"

#include "citylod/engine/EmbeddedShaders.h"

#include <cctype>
#include <vector>

namespace citylod::gl {

namespace {

Result<GLenum> stageFromName(std::string_view name) {
    auto ends = [&](std::string_view ext) {
        return name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext;
    };
    if (ends(".vert")) return GLenum(GL_VERTEX_SHADER);
    if (ends(".frag")) return GLenum(GL_FRAGMENT_SHADER);
    if (ends(".geom")) return GLenum(GL_GEOMETRY_SHADER);
    if (ends(".comp")) return GLenum(GL_COMPUTE_SHADER);
    if (ends(".tesc")) return GLenum(GL_TESS_CONTROL_SHADER);
    if (ends(".tese")) return GLenum(GL_TESS_EVALUATION_SHADER);
    return makeError(ErrorCode::Internal, std::string(name) + ": unknown shader stage (extension)");
}

std::string infoLog(GLuint object, bool isProgram) {
    GLint length = 0;
    if (isProgram) glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    else glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    if (isProgram) glGetProgramInfoLog(object, length, nullptr, log.data());
    else glGetShaderInfoLog(object, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

} // namespace

namespace {
// Parses the leading "<digits>" at text[pos]; returns the number of digits read.
std::size_t readDigits(std::string_view text, std::size_t pos, std::string& digits) {
    std::size_t n = 0;
    while (pos + n < text.size() && std::isdigit(static_cast<unsigned char>(text[pos + n]))) ++n;
    digits = std::string(text.substr(pos, n));
    return n;
}

// Finds the line number in one driver log line; returns false when the line has no position.
//   Mesa:   "0:12(5): error: ..."      AMD: "ERROR: 0:12: ..."      NVIDIA: "0(12) : error ..."
bool splitPosition(std::string_view line, std::string& lineNumber, std::string_view& message) {
    std::size_t pos = 0;
    while (pos < line.size() && line[pos] == ' ') ++pos;
    if (line.substr(pos, 6) == "ERROR:") {
        pos += 6;
        while (pos < line.size() && line[pos] == ' ') ++pos;
    }
    std::string source;
    const std::size_t n = readDigits(line, pos, source);
    if (n == 0) return false;
    pos += n;
    if (pos < line.size() && line[pos] == ':') {  // Mesa / AMD
        const std::size_t m = readDigits(line, pos + 1, lineNumber);
        if (m == 0) return false;
        pos += 1 + m;
        if (pos < line.size() && line[pos] == '(') {
            const std::size_t close = line.find(')', pos);
            if (close == std::string_view::npos) return false;
            pos = close + 1;
        }
        if (pos >= line.size() || line[pos] != ':') return false;
        ++pos;
    } else if (pos < line.size() && line[pos] == '(') {  // NVIDIA
        const std::size_t m = readDigits(line, pos + 1, lineNumber);
        if (m == 0 || pos + 1 + m >= line.size() || line[pos + 1 + m] != ')') return false;
        pos += 2 + m;
        while (pos < line.size() && line[pos] == ' ') ++pos;
        if (pos >= line.size() || line[pos] != ':') return false;
        ++pos;
    } else {
        return false;
    }
    while (pos < line.size() && line[pos] == ' ') ++pos;
    message = line.substr(pos);
    return true;
}
} // namespace

std::string annotateShaderLog(std::string_view log, std::string_view path) {
    std::string out;
    std::size_t start = 0;
    while (start < log.size()) {
        std::size_t end = log.find('\n', start);
        if (end == std::string_view::npos) end = log.size();
        const std::string_view line = log.substr(start, end - start);
        start = end + 1;
        if (line.empty()) continue;
        if (!out.empty()) out += '\n';
        std::string lineNumber;
        std::string_view message;
        out += path;
        if (splitPosition(line, lineNumber, message)) {
            out += ':';
            out += lineNumber;
            out += ": ";
            out += message;
        } else {
            out += ": ";
            out += line;
        }
    }
    return out;
}

Result<Program> Program::fromSources(std::initializer_list<Source> sources) {
    std::vector<GlObject<deleteShader>> shaders;
    for (const Source& s : sources) {
        GlObject<deleteShader> shader(glCreateShader(s.stage));
        const char* text = s.text.c_str();
        const GLint length = GLint(s.text.size());
        glShaderSource(shader.id(), 1, &text, &length);
        glCompileShader(shader.id());
        GLint ok = GL_FALSE;
        glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
        if (!ok) return makeError(ErrorCode::Gl, annotateShaderLog(infoLog(shader.id(), false), s.path));
        shaders.push_back(std::move(shader));
    }
    Program p;
    p.handle_ = GlObject<deleteProgram>(glCreateProgram());
    for (const auto& s : shaders) glAttachShader(p.id(), s.id());
    glLinkProgram(p.id());
    GLint linked = GL_FALSE;
    glGetProgramiv(p.id(), GL_LINK_STATUS, &linked);
    for (const auto& s : shaders) glDetachShader(p.id(), s.id());
    if (!linked) {
        std::string names;
        for (const Source& s : sources) names += (names.empty() ? "" : " + ") + s.path;
        return makeError(ErrorCode::Gl, names + ": link failed: " + infoLog(p.id(), true));
    }
    return p;
}

Result<std::string> insertDefines(std::string_view source, std::string_view defines, std::string_view path) {
    std::string text(source);
    if (defines.empty()) return text;
    const std::size_t eol = text.find('\n');
    if (text.rfind("#version", 0) != 0 || eol == std::string::npos)
        return makeError(ErrorCode::Internal, std::string(path) + ": defines need a #version first line");
    text.insert(eol + 1, std::string(defines) + (defines.back() == '\n' ? "" : "\n") + "#line 2\n");
    return text;
}

Result<Program> Program::fromEmbedded(std::initializer_list<std::string_view> shaderNames) {
    return fromEmbedded(shaderNames, {});
}

Result<Program> Program::fromEmbedded(std::initializer_list<std::string_view> shaderNames, std::string_view defines) {
    std::vector<Source> sources;
    for (std::string_view name : shaderNames) {
        const shaders::EmbeddedShader* s = shaders::find(name);
        if (!s) return makeError(ErrorCode::Internal, "shader '" + std::string(name) + "' is not embedded");
        auto stage = stageFromName(name);
        if (!stage) return stage.error();
        auto text = insertDefines(s->source, defines, s->path);
        if (!text) return text.error();
        sources.push_back({*stage, std::string(s->path), std::move(*text)});
    }
    // initializer_list cannot be built at run time; link through a small adapter.
    switch (sources.size()) {
    case 1: return fromSources({sources[0]});
    case 2: return fromSources({sources[0], sources[1]});
    case 3: return fromSources({sources[0], sources[1], sources[2]});
    default: return makeError(ErrorCode::Internal, "programs of 1 to 3 shader stages are supported");
    }
}

GLint Program::uniform(const char* name) const {
    auto it = uniforms_.find(name);
    if (it != uniforms_.end()) return it->second;
    const GLint loc = glGetUniformLocation(id(), name);
    uniforms_.emplace(name, loc);
    return loc;
}

} // namespace citylod::gl
