#include "Buffer.h"

#include <algorithm>

namespace citylod::gl {

Buffer Buffer::create(std::span<const std::byte> bytes, std::size_t reserve, bool dynamic) {
    Buffer b;
    GLuint id = 0;
    glCreateBuffers(1, &id);
    b.handle_ = GlObject<deleteBuffer>(id);
    b.size_ = std::max(bytes.size(), reserve);
    const GLbitfield flags = dynamic ? GL_DYNAMIC_STORAGE_BIT : 0;
    // Storage is allocated at full size; bytes (if any) fill its beginning.
    glNamedBufferStorage(id, GLsizeiptr(std::max<std::size_t>(b.size_, 1)), nullptr, flags | GL_DYNAMIC_STORAGE_BIT);
    if (!bytes.empty()) glNamedBufferSubData(id, 0, GLsizeiptr(bytes.size()), bytes.data());
    return b;
}

void Buffer::update(std::size_t offset, std::span<const std::byte> bytes) {
    if (bytes.empty() || offset + bytes.size() > size_) return;
    glNamedBufferSubData(handle_.id(), GLintptr(offset), GLsizeiptr(bytes.size()), bytes.data());
}

} // namespace citylod::gl
