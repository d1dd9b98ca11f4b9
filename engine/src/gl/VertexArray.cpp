#include "VertexArray.h"

namespace citylod::gl {

VertexArray VertexArray::create() {
    VertexArray v;
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    v.handle_ = GlObject<deleteVertexArray>(id);
    return v;
}

void VertexArray::attribute(GLuint location, GLuint binding, const Buffer& buffer, GLint components, GLsizei stride,
                            GLuint relativeOffset, GLintptr bufferOffset) {
    glVertexArrayVertexBuffer(handle_.id(), binding, buffer.id(), bufferOffset, stride);
    glEnableVertexArrayAttrib(handle_.id(), location);
    glVertexArrayAttribFormat(handle_.id(), location, components, GL_FLOAT, GL_FALSE, relativeOffset);
    glVertexArrayAttribBinding(handle_.id(), location, binding);
}

void VertexArray::integerAttribute(GLuint location, GLuint binding, const Buffer& buffer, GLenum type, GLsizei stride) {
    glVertexArrayVertexBuffer(handle_.id(), binding, buffer.id(), 0, stride);
    glEnableVertexArrayAttrib(handle_.id(), location);
    glVertexArrayAttribIFormat(handle_.id(), location, 1, type, 0);
    glVertexArrayAttribBinding(handle_.id(), location, binding);
}

void VertexArray::elements(const Buffer& indexBuffer) { glVertexArrayElementBuffer(handle_.id(), indexBuffer.id()); }

} // namespace citylod::gl
