#pragma once
// Vertex array object with DSA attribute setup.

#include "Buffer.h"

namespace citylod::gl {

class VertexArray {
public:
    static VertexArray create();

    // Binds `buffer` at binding point `binding` and describes float attribute `location` inside it.
    void attribute(GLuint location, GLuint binding, const Buffer& buffer, GLint components, GLsizei stride,
                   GLuint relativeOffset = 0, GLintptr bufferOffset = 0);
    // Integer attribute (read with glVertexAttribIFormat, e.g. feature ids).
    void integerAttribute(GLuint location, GLuint binding, const Buffer& buffer, GLenum type, GLsizei stride);
    void elements(const Buffer& indexBuffer);
    void bind() const { glBindVertexArray(handle_.id()); }
    GLuint id() const { return handle_.id(); }

private:
    GlObject<deleteVertexArray> handle_;
};

} // namespace citylod::gl
