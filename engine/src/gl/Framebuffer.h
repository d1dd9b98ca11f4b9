#pragma once
// Offscreen framebuffer: RGBA8 colour + DEPTH24_STENCIL8 (the stencil is for section caps).
// With samples > 0 it renders multisampled and resolve() blits into a single-sampled twin for read-back.

#include "Texture.h"
#include "citylod/core/Result.h"

namespace citylod::gl {

class Framebuffer {
public:
    static Result<Framebuffer> create(int width, int height, int samples = 0);

    GLuint id() const { return fbo_.id(); }
    int width() const { return width_; }
    int height() const { return height_; }
    const Texture& colorTexture() const { return resolvedColor_ ? resolvedColor_ : color_; }

    // Makes the single-sampled colour current (no-op without MSAA) and reads it, top row first.
    Image readPixels() const;

private:
    GlObject<deleteFramebuffer> fbo_, resolveFbo_;
    Texture color_, depthStencil_, resolvedColor_;
    int width_ = 0, height_ = 0, samples_ = 0;
};

} // namespace citylod::gl
