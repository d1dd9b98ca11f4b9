#include "Texture.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <string_view>

namespace citylod::gl {

Texture Texture::fromImage(const Image& image, bool mipmaps, bool repeat, float maxAnisotropy) {
    Texture t;
    if (image.empty()) return t;
    // Expand to RGBA so every upload uses one format.
    Image rgba;
    const Image* src = &image;
    if (image.channels != 4) {
        rgba = makeImage(image.width, image.height, 4, 255);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const std::uint8_t* s = image.at(x, y);
                std::uint8_t* d = rgba.at(x, y);
                if (image.channels >= 3) {
                    d[0] = s[0]; d[1] = s[1]; d[2] = s[2];
                } else {
                    d[0] = d[1] = d[2] = s[0];
                    if (image.channels == 2) d[3] = s[1];
                }
            }
        src = &rgba;
    }
    GLuint id = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &id);
    t.handle_ = GlObject<deleteTexture>(id);
    t.width_ = image.width;
    t.height_ = image.height;
    t.levels_ = mipmaps ? int(std::bit_width(unsigned(std::max(image.width, image.height)))) : 1;
    glTextureStorage2D(id, t.levels_, GL_SRGB8_ALPHA8, image.width, image.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(id, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, src->pixels.data());
    if (mipmaps) glGenerateTextureMipmap(id);
    glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    const GLint wrap = repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTextureParameteri(id, GL_TEXTURE_WRAP_S, wrap);
    glTextureParameteri(id, GL_TEXTURE_WRAP_T, wrap);
    if (mipmaps && maxAnisotropy > 1.0f &&
        (epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic") ||
         epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic")))
        glTextureParameterf(id, GL_TEXTURE_MAX_ANISOTROPY_EXT, maxAnisotropy);
    return t;
}

Texture Texture::fromLevels(std::span<const Image> levels, bool repeat, float maxAnisotropy, Encoding encoding) {
    Texture t;
    if (levels.empty() || levels.front().empty()) return t;
    GLuint id = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &id);
    t.handle_ = GlObject<deleteTexture>(id);
    t.width_ = levels.front().width;
    t.height_ = levels.front().height;
    t.levels_ = int(levels.size());
    glTextureStorage2D(id, t.levels_, encoding == Encoding::Srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, t.width_, t.height_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int l = 0; l < t.levels_; ++l) {
        const Image& level = levels[std::size_t(l)];
        glTextureSubImage2D(id, l, 0, 0, level.width, level.height, GL_RGBA, GL_UNSIGNED_BYTE, level.pixels.data());
    }
    glTextureParameteri(id, GL_TEXTURE_MAX_LEVEL, t.levels_ - 1);
    glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, t.levels_ > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    const GLint wrap = repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTextureParameteri(id, GL_TEXTURE_WRAP_S, wrap);
    glTextureParameteri(id, GL_TEXTURE_WRAP_T, wrap);
    if (t.levels_ > 1 && maxAnisotropy > 1.0f &&
        (epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic") ||
         epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic")))
        glTextureParameterf(id, GL_TEXTURE_MAX_ANISOTROPY_EXT, maxAnisotropy);
    return t;
}

float defaultMaxAnisotropy() {
    if (const char* env = std::getenv("CITYLOD_ANISOTROPY")) {
        char* end = nullptr;
        const float v = std::strtof(env, &end);
        if (end != env && v >= 1.0f) return std::min(v, 16.0f);
    }
    return isSoftwareRenderer() ? 1.0f : 4.0f;
}

bool isSoftwareRenderer() {
    const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string_view renderer = r ? r : "";
    for (std::string_view software : {"llvmpipe", "softpipe", "swrast", "SwiftShader"})
        if (renderer.find(software) != std::string_view::npos) return true;
    return false;
}

Texture Texture::renderTarget(GLenum internalFormat, int width, int height, int samples) {
    Texture t;
    GLuint id = 0;
    glCreateTextures(samples > 0 ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D, 1, &id);
    t.handle_ = GlObject<deleteTexture>(id);
    t.width_ = width;
    t.height_ = height;
    t.levels_ = 1;
    if (samples > 0) {
        glTextureStorage2DMultisample(id, samples, internalFormat, width, height, GL_TRUE);
    } else {
        glTextureStorage2D(id, 1, internalFormat, width, height);
        glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    }
    return t;
}

} // namespace citylod::gl
