// JPEG decoding with libjpeg-turbo (SIMD IDCT, upsampling and colour conversion). Tile atlases are JPEG
// (preprocess/src/tiles/JpegEncode.cpp), and decoding them was about 30 % of a streaming worker's time;
// libjpeg-turbo takes 0.73 of stb_image's time on a leaf atlas (tests/bench/bench_jpeg_decode.cpp,
// docs/benchmarks.md "Decode pacing and libjpeg-turbo"). The contract is decodeJpeg's, in JpegDecode.h.
//
// libjpeg reports errors through a callback that must not return; it longjmps back to decompress(), whose
// state lives in a plain struct, and the only object with a destructor it touches (the pixel vector)
// belongs to the caller, so nothing is skipped by the jump.

#include "JpegDecode.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <jpeglib.h>

namespace citylod {

namespace {

struct JpegDecodeJob {
    jpeg_decompress_struct cinfo{};
    bool tooLarge = false;
    jpeg_error_mgr errorManager{};
    std::jmp_buf jump{};
    char message[JMSG_LENGTH_MAX] = {};
    int width = 0;
    int height = 0;
    int channels = 0;
};

[[noreturn]] void onJpegError(j_common_ptr cinfo) {
    auto* job = static_cast<JpegDecodeJob*>(cinfo->client_data);
    (*cinfo->err->format_message)(cinfo, job->message);
    std::longjmp(job->jump, 1);
}

// Corrupt-data warnings (a truncated scan, a bad Huffman code) are errors here: a tile whose texture is
// damaged draws flat, as a missing one does, rather than with a half-grey atlas.
void onJpegWarning(j_common_ptr cinfo, int level) {
    if (level < 0) onJpegError(cinfo);
}

// Images larger than this are refused before their pixels are allocated (a 60,000-building district's
// largest atlas is 2048 x 2048; this allows 16384 x 16384).
constexpr unsigned long long kMaxPixels = 1ull << 28;

bool decompress(JpegDecodeJob& job, std::span<const std::uint8_t> encoded, int desiredChannels,
                std::vector<std::uint8_t>& pixels) {
    job.cinfo.err = jpeg_std_error(&job.errorManager);
    job.errorManager.error_exit = onJpegError;
    job.errorManager.emit_message = onJpegWarning;
    job.cinfo.client_data = &job;
    if (setjmp(job.jump)) {
        jpeg_destroy_decompress(&job.cinfo);
        return false;
    }
    jpeg_create_decompress(&job.cinfo);
    jpeg_mem_src(&job.cinfo, encoded.data(), static_cast<unsigned long>(encoded.size()));
    jpeg_read_header(&job.cinfo, TRUE);
    const bool gray = job.cinfo.jpeg_color_space == JCS_GRAYSCALE;
    const int channels = desiredChannels != 0 ? desiredChannels : (gray ? 1 : 3);
    switch (channels) {
    case 1: job.cinfo.out_color_space = JCS_GRAYSCALE; break;
    case 3: job.cinfo.out_color_space = JCS_RGB; break;
    case 4: job.cinfo.out_color_space = JCS_EXT_RGBA; break;
    default:  // decodeJpeg refuses these before
        std::snprintf(job.message, sizeof job.message, "cannot decode to %d channels", channels);
        jpeg_destroy_decompress(&job.cinfo);
        return false;
    }
    if (job.cinfo.jpeg_color_space == JCS_CMYK || job.cinfo.jpeg_color_space == JCS_YCCK) {
        // libjpeg does not convert these to RGB; the caller falls back to stb_image.
        std::snprintf(job.message, sizeof job.message, "CMYK or YCCK colours are not converted to RGB");
        jpeg_destroy_decompress(&job.cinfo);
        return false;
    }
    // Checked on the header, before jpeg_start_decompress: for a progressive file that already reads
    // every scan into coefficient buffers as large as the image.
    if (static_cast<unsigned long long>(job.cinfo.image_width) * job.cinfo.image_height > kMaxPixels) {
        std::snprintf(job.message, sizeof job.message, "%ux%u pixels is too large", job.cinfo.image_width,
                      job.cinfo.image_height);
        job.tooLarge = true;
        jpeg_destroy_decompress(&job.cinfo);
        return false;
    }
    jpeg_start_decompress(&job.cinfo);
    const unsigned long long w = job.cinfo.output_width, h = job.cinfo.output_height;
    const std::size_t stride = std::size_t(w) * std::size_t(channels);
    pixels.resize(stride * std::size_t(h));
    while (job.cinfo.output_scanline < job.cinfo.output_height) {
        JSAMPROW row = pixels.data() + std::size_t(job.cinfo.output_scanline) * stride;
        jpeg_read_scanlines(&job.cinfo, &row, 1);
    }
    jpeg_finish_decompress(&job.cinfo);
    jpeg_destroy_decompress(&job.cinfo);
    job.width = int(w);
    job.height = int(h);
    job.channels = channels;
    return true;
}

} // namespace

bool looksLikeJpeg(std::span<const std::uint8_t> encoded) {
    return encoded.size() >= 3 && encoded[0] == 0xFF && encoded[1] == 0xD8 && encoded[2] == 0xFF;
}

Result<Image> decodeJpeg(std::span<const std::uint8_t> encoded, const std::string& what, int desiredChannels) {
    if (desiredChannels < 0 || desiredChannels == 2 || desiredChannels > 4)
        return makeError(ErrorCode::InvalidInput, what + ": cannot decode to " + std::to_string(desiredChannels) + " channels");
    JpegDecodeJob job;
    Image image;
    if (!decompress(job, encoded, desiredChannels, image.pixels))
        return makeError(job.tooLarge ? ErrorCode::Unsupported : ErrorCode::InvalidInput,
                         what + ": cannot decode JPEG: " + job.message);
    image.width = job.width;
    image.height = job.height;
    image.channels = job.channels;
    return image;
}

} // namespace citylod
