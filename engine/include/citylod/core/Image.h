#pragma once
// CPU-side 8-bit images: decoding (JPEG through libjpeg-turbo, PNG and the rest through stb_image), PNG writing (atomic) and small helpers
// used by readers, the renderer's read-back and the image tests.

#include "citylod/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace citylod {

// Row-major, top row first, `channels` interleaved bytes per pixel (1..4).
struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<std::uint8_t> pixels;

    bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
    std::size_t byteSize() const { return pixels.size(); }
    std::uint8_t* at(int x, int y) { return pixels.data() + (std::size_t(y) * width + x) * channels; }
    const std::uint8_t* at(int x, int y) const { return pixels.data() + (std::size_t(y) * width + x) * channels; }
};

Image makeImage(int width, int height, int channels, std::uint8_t fill = 0);

// Decodes an encoded image held in memory; `what` names it in error messages (a path or "image 3").
// desiredChannels 0 keeps the file's channel count. A JPEG larger than 2^28 pixels is refused
// (Unsupported) before its pixels are allocated.
Result<Image> decodeImage(std::span<const std::uint8_t> encoded, const std::string& what, int desiredChannels = 0);
Result<Image> loadImage(const std::filesystem::path& path, int desiredChannels = 0);

// Writes a PNG through a temporary file and a rename, so a crash never leaves a half-written file.
Result<void> writePng(const std::filesystem::path& path, const Image& image);

// Flips rows in place (GL read-back is bottom row first).
void flipRows(Image& image);

// Mean of each channel in [0,255]; handy for "the textures are there" assertions.
std::vector<double> channelMeans(const Image& image);

} // namespace citylod
