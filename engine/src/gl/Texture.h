#pragma once
// 2D textures with immutable storage. fromImage() uploads RGBA8 (or expands 1-3 channel images) and
// builds the full mip chain, sampled trilinear, with anisotropic filtering up to maxAnisotropy (1 = off)
// where the driver has it.

#include "GlObject.h"
#include "citylod/core/Image.h"

#include <span>

namespace citylod::gl {

// The anisotropy the renderer asks for on the current context: 4 on GPUs, 1 (off) on software rasterizers.
// Why off there: Mesa llvmpipe's anisotropic filter takes many taps per pixel at grazing angles, and one
// street-level frame of the 60,000-building district's root tile (a 1024^2 atlas seen edge-on over
// kilometres) took over 100 s with 4x anisotropy against 5 s without (docs/benchmarks.md). The environment
// variable CITYLOD_ANISOTROPY=N (1..16) overrides it. Needs a current context.
float defaultMaxAnisotropy();
// True when the current context's GL_RENDERER is a CPU rasterizer (llvmpipe, softpipe, swrast, SwiftShader).
bool isSoftwareRenderer();

class Texture {
public:
    static Texture fromImage(const Image& image, bool mipmaps = true, bool repeat = true, float maxAnisotropy = 1.0f);
    // A mip-mapped texture from RGBA8 levels made on the CPU (srgbMipChain: level 0 first, each level
    // max(1, floor(size / 2)) of the one above, down to 1x1); no glGenerateMipmap on the GL thread.
    // Encoding::Srgb stores GL_SRGB8_ALPHA8 (the sampler returns linear light); Encoding::Raw stores
    // GL_RGBA8 and returns the bytes as they are (the renderer's display-encoded atlases, Renderer.h).
    enum class Encoding { Srgb, Raw };
    static Texture fromLevels(std::span<const Image> levels, bool repeat = true, float maxAnisotropy = 1.0f,
                              Encoding encoding = Encoding::Srgb);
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
