// JPEG encoding of atlases with libjpeg-turbo (SIMD DCT and Huffman coding; about 5x faster than
// stb_image_write's encoder, which was half of a build's atlas time). See encodeJpeg in Atlas.h.
//
// libjpeg reports errors through a callback that must not return; it longjmps back to compress(), whose
// state lives in a plain struct so nothing with a destructor is skipped by the jump.

#include "citylod/preprocess/Atlas.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>

#include <jpeglib.h>

namespace citylod {

namespace {
struct JpegJob {
    jpeg_compress_struct cinfo{};
    jpeg_error_mgr errorManager{};
    std::jmp_buf jump{};
    char message[JMSG_LENGTH_MAX] = {};
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
};

[[noreturn]] void onJpegError(j_common_ptr cinfo) {
    auto* job = static_cast<JpegJob*>(cinfo->client_data);
    (*cinfo->err->format_message)(cinfo, job->message);
    std::longjmp(job->jump, 1);
}

bool compress(JpegJob& job, const Image& image, int quality) {
    job.cinfo.err = jpeg_std_error(&job.errorManager);
    job.errorManager.error_exit = onJpegError;
    job.cinfo.client_data = &job;
    if (setjmp(job.jump)) {
        jpeg_destroy_compress(&job.cinfo);
        return false;
    }
    jpeg_create_compress(&job.cinfo);
    jpeg_mem_dest(&job.cinfo, &job.buffer, &job.size);
    job.cinfo.image_width = JDIMENSION(image.width);
    job.cinfo.image_height = JDIMENSION(image.height);
    job.cinfo.input_components = image.channels;
    job.cinfo.in_color_space = image.channels == 1 ? JCS_GRAYSCALE : image.channels == 4 ? JCS_EXT_RGBA : JCS_RGB;
    jpeg_set_defaults(&job.cinfo);
    jpeg_set_quality(&job.cinfo, quality, TRUE);
    jpeg_start_compress(&job.cinfo, TRUE);
    const std::size_t stride = std::size_t(image.width) * std::size_t(image.channels);
    while (job.cinfo.next_scanline < job.cinfo.image_height) {
        JSAMPROW row = const_cast<JSAMPLE*>(image.pixels.data() + std::size_t(job.cinfo.next_scanline) * stride);
        jpeg_write_scanlines(&job.cinfo, &row, 1);
    }
    jpeg_finish_compress(&job.cinfo);
    jpeg_destroy_compress(&job.cinfo);
    return true;
}
} // namespace

Result<std::vector<std::uint8_t>> encodeJpeg(const Image& image, int quality) {
    if (image.empty() || (image.channels != 1 && image.channels != 3 && image.channels != 4))
        return makeError(ErrorCode::Internal, "encodeJpeg: empty image or unsupported channel count " +
                                                  std::to_string(image.channels) + " (1, 3 or 4)");
    if (image.pixels.size() < std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels))
        return makeError(ErrorCode::Internal, "encodeJpeg: pixel buffer smaller than width x height x channels");
    JpegJob job;
    const bool ok = compress(job, image, std::clamp(quality, 1, 100));
    std::vector<std::uint8_t> out;
    if (ok) out.assign(job.buffer, job.buffer + job.size);
    std::free(job.buffer);  // jpeg_mem_dest's buffer is malloc'd and left to the caller
    if (!ok)
        return makeError(ErrorCode::Io, "encodeJpeg: libjpeg failed on a " + std::to_string(image.width) + "x" +
                                            std::to_string(image.height) + " image: " + job.message);
    return out;
}

} // namespace citylod
