#pragma once
// JPEG decoding through libjpeg-turbo, for decodeImage (Image.h): it decodes every JPEG with this and
// gives stb_image a try where this fails with InvalidInput.

#include "citylod/core/Image.h"

#include <cstdint>
#include <span>
#include <string>

namespace citylod {

// True when `encoded` starts with a JPEG's SOI marker and the start of a next marker (FF D8 FF).
bool looksLikeJpeg(std::span<const std::uint8_t> encoded);

// Decodes a baseline or progressive JPEG held in memory into 8-bit pixels, top row first. desiredChannels:
// 0 keeps the file's (1 for greyscale, else 3), 1 grey, 3 RGB, 4 RGBA with alpha 255; 2 is refused.
// Errors, with the message "<what>: cannot decode JPEG: <reason>": Unsupported for images over 2^28
// pixels, refused before their pixels are allocated; InvalidInput for everything else: a damaged file,
// including data libjpeg would only warn about (a truncated scan would decode grey), and CMYK or YCCK
// files, which libjpeg does not convert to RGB.
Result<Image> decodeJpeg(std::span<const std::uint8_t> encoded, const std::string& what, int desiredChannels);

} // namespace citylod
