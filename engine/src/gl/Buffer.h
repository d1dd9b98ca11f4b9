#pragma once
// Immutable-size GPU buffer (DSA, GL 4.5). Contents may be replaced with update().

#include "GlObject.h"

#include <cstddef>
#include <span>

namespace citylod::gl {

class Buffer {
public:
    Buffer() = default;
    // Creates a buffer holding `bytes` (may be empty to just reserve `reserve` bytes).
    static Buffer create(std::span<const std::byte> bytes, std::size_t reserve = 0, bool dynamic = false);
    template <class T> static Buffer fromSpan(std::span<const T> data, bool dynamic = false) {
        return create(std::as_bytes(data), 0, dynamic);
    }

    void update(std::size_t offset, std::span<const std::byte> bytes);
    GLuint id() const { return handle_.id(); }
    std::size_t size() const { return size_; }
    explicit operator bool() const { return bool(handle_); }

private:
    GlObject<deleteBuffer> handle_;
    std::size_t size_ = 0;
};

} // namespace citylod::gl
