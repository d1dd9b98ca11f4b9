#pragma once
// 2D textures with immutable storage. fromImage() uploads RGBA8 (or expands 1-3 channel images) and
// builds the full mip chain, sampled trilinear with anisotropy where available.

#include "GlObject.h"
#include "citylod/core/Image.h"

namespace citylod::gl {

class Texture {
public:
    static Texture fromImage(const Image& image, bool mipmaps = true, bool repeat = true);
    // An empty render target (e.g. GL_RGBA8, GL_DEPTH24_STENCIL8), optionally multisampled.
    static Texture renderTarget(GLenum internalFormat, int width, int height, int samples = 0);

    void bind(GLuint unit) const { glBindTextureUnit(unit, handle_.id()); }
    GLuint id() const { return handle_.id(); }
    int width() const { return width_; }
    int height() const { return height_; }
    int levels() const { return levels_; }
    explicit operator bool() const { return bool(handle_); }

private:
    GlObject<deleteTexture> handle_;
    int width_ = 0, height_ = 0, levels_ = 0;
};

} // namespace citylod::gl
