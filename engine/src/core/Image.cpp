#include "citylod/core/Image.h"

#include "citylod/core/FileIo.h"

#include "JpegDecode.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <optional>

namespace citylod {

Image makeImage(int width, int height, int channels, std::uint8_t fill) {
    Image image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    image.pixels.assign(std::size_t(width) * std::size_t(height) * std::size_t(channels), fill);
    return image;
}

Result<Image> decodeImage(std::span<const std::uint8_t> encoded, const std::string& what, int desiredChannels) {
    if (encoded.empty()) return makeError(ErrorCode::InvalidInput, what + ": empty image data");
    if (encoded.size() > std::size_t(INT_MAX)) return makeError(ErrorCode::Unsupported, what + ": image too large");
    // JPEG (tile atlases) through libjpeg-turbo, 1.37x as fast as stb_image (JpegDecode.cpp); a file
    // it finds damaged or cannot convert (CMYK) gets stb_image's try, as every image had before.
    std::optional<Error> jpegError;
    if (looksLikeJpeg(encoded) && desiredChannels != 2) {
        auto jpeg = decodeJpeg(encoded, what, desiredChannels);
        if (jpeg || jpeg.error().code != ErrorCode::InvalidInput) return jpeg;  // decoded, or refused for its size
        jpegError = jpeg.error();
    }
    int w = 0, h = 0, n = 0;
    stbi_uc* data = stbi_load_from_memory(encoded.data(), int(encoded.size()), &w, &h, &n, desiredChannels);
    if (!data) {
        if (jpegError) return *jpegError;
        return makeError(ErrorCode::InvalidInput,
                         what + ": cannot decode image: " + (stbi_failure_reason() ? stbi_failure_reason() : "?"));
    }
    Image image;
    image.width = w;
    image.height = h;
    image.channels = desiredChannels ? desiredChannels : n;
    image.pixels.assign(data, data + std::size_t(w) * std::size_t(h) * std::size_t(image.channels));
    stbi_image_free(data);
    return image;
}

Result<Image> loadImage(const std::filesystem::path& path, int desiredChannels) {
    auto bytes = readFileBytes(path);
    if (!bytes) return bytes.error();
    return decodeImage(*bytes, path.string(), desiredChannels);
}

namespace {
void appendBytes(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* p = static_cast<const std::uint8_t*>(data);
    out->insert(out->end(), p, p + size);
}
} // namespace

Result<void> writePng(const std::filesystem::path& path, const Image& image) {
    if (image.empty() || image.channels < 1 || image.channels > 4)
        return makeError(ErrorCode::InvalidInput, path.string() + ": refusing to write an empty image");
    std::vector<std::uint8_t> encoded;
    if (!stbi_write_png_to_func(appendBytes, &encoded, image.width, image.height, image.channels,
                                image.pixels.data(), image.width * image.channels))
        return makeError(ErrorCode::Internal, path.string() + ": PNG encoding failed");
    return writeFileAtomic(path, encoded);
}

void flipRows(Image& image) {
    const std::size_t stride = std::size_t(image.width) * image.channels;
    std::vector<std::uint8_t> row(stride);
    for (int y = 0; y < image.height / 2; ++y) {
        std::uint8_t* a = image.pixels.data() + std::size_t(y) * stride;
        std::uint8_t* b = image.pixels.data() + std::size_t(image.height - 1 - y) * stride;
        std::memcpy(row.data(), a, stride);
        std::memcpy(a, b, stride);
        std::memcpy(b, row.data(), stride);
    }
}

std::vector<double> channelMeans(const Image& image) {
    std::vector<double> sums(std::size_t(std::max(image.channels, 0)), 0.0);
    if (image.empty()) return sums;
    for (std::size_t i = 0; i < image.pixels.size(); ++i) sums[i % image.channels] += image.pixels[i];
    const double count = double(image.width) * image.height;
    for (double& s : sums) s /= count;
    return sums;
}

} // namespace citylod
