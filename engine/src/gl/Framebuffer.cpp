#include "Framebuffer.h"

#include <string>

namespace citylod::gl {

namespace {
Result<GLuint> makeFbo(const Texture& color, const Texture* depthStencil) {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    glNamedFramebufferTexture(id, GL_COLOR_ATTACHMENT0, color.id(), 0);
    if (depthStencil) glNamedFramebufferTexture(id, GL_DEPTH_STENCIL_ATTACHMENT, depthStencil->id(), 0);
    const GLenum status = glCheckNamedFramebufferStatus(id, GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        glDeleteFramebuffers(1, &id);
        return makeError(ErrorCode::Gl, "framebuffer incomplete (status 0x" + [&] {
            char buf[16];
            std::snprintf(buf, sizeof buf, "%x", status);
            return std::string(buf);
        }() + ")");
    }
    return id;
}
} // namespace

Result<Framebuffer> Framebuffer::create(int width, int height, int samples) {
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
        return makeError(ErrorCode::InvalidInput,
                         "framebuffer size " + std::to_string(width) + "x" + std::to_string(height) + " is out of range");
    Framebuffer fb;
    fb.width_ = width;
    fb.height_ = height;
    fb.samples_ = samples;
    fb.color_ = Texture::renderTarget(GL_RGBA8, width, height, samples);
    fb.depthStencil_ = Texture::renderTarget(GL_DEPTH24_STENCIL8, width, height, samples);
    auto main = makeFbo(fb.color_, &fb.depthStencil_);
    if (!main) return main.error();
    fb.fbo_ = GlObject<deleteFramebuffer>(*main);
    if (samples > 0) {
        fb.resolvedColor_ = Texture::renderTarget(GL_RGBA8, width, height, 0);
        auto resolve = makeFbo(fb.resolvedColor_, nullptr);
        if (!resolve) return resolve.error();
        fb.resolveFbo_ = GlObject<deleteFramebuffer>(*resolve);
    }
    return fb;
}

Image Framebuffer::readPixels() const {
    GLuint source = fbo_.id();
    if (samples_ > 0) {
        glBlitNamedFramebuffer(fbo_.id(), resolveFbo_.id(), 0, 0, width_, height_, 0, 0, width_, height_,
                               GL_COLOR_BUFFER_BIT, GL_NEAREST);
        source = resolveFbo_.id();
    }
    Image img = makeImage(width_, height_, 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, source);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    flipRows(img);
    return img;
}

} // namespace citylod::gl
