#pragma once
// Image fidelity metrics for the benchmark (`citylod bench`): how far a level-of-detail frame is from the
// full-detail frame of the same camera, and small image helpers for the contact sheet. GL-free.
//
// SSIM follows Wang, Bovik, Sheikh, Simoncelli, "Image quality assessment: from error visibility to
// structural similarity", IEEE TIP 13(4), 2004: luma only (Rec. 601 weights), an 11x11 Gaussian window with
// sigma 1.5, C1 = (0.01 L)^2, C2 = (0.03 L)^2 with L = 255, the mean over every window that lies fully
// inside the image (the whole image when it is smaller than a window).

#include "citylod/core/Image.h"
#include "citylod/core/Result.h"

#include <vector>

namespace citylod::bench {

struct ImageDifference {
    double meanAbsoluteError = 0.0;  // mean |a - b| over pixels and RGB channels, in 0..255
    double shareOverTolerance = 0.0; // share (0..1) of pixels whose largest RGB difference exceeds the tolerance
    double ssim = 1.0;               // mean SSIM of the luma, 1 for identical images, <= 1 otherwise
};

// Both images need the same size and at least 3 channels (RGB or RGBA; alpha is ignored). tolerance is in
// 0..255. Errors (InvalidInput) name the sizes that differ.
Result<ImageDifference> compareImages(const Image& a, const Image& b, int tolerance);
// The per-pixel part of compareImages (mean absolute error and share over the tolerance), without SSIM:
// cheap enough for every frame of a sequence (`citylod render --frame-log`'s changed_share). ssim stays 1.
Result<ImageDifference> pixelDifference(const Image& a, const Image& b, int tolerance);

// Mean SSIM of two single-channel luma planes of width x height (row-major). Sizes must agree.
double ssimLuma(const std::vector<float>& a, const std::vector<float>& b, int width, int height);
// Rec. 601 luma (0..255) of an RGB(A) image.
std::vector<float> lumaOf(const Image& image);

// Box-filtered downscale by an integer factor (>= 1), keeping the channel count; edges average what exists.
Image downscale(const Image& image, int factor);
// |a - b| per pixel as a heat image (RGBA): black where equal, through red to yellow for large differences
// (the largest RGB difference, amplified 4x so small errors show). Same size as the inputs (which must agree).
Image differenceHeatmap(const Image& a, const Image& b);
// Tiles laid out row by row (each row's tiles side by side, rows stacked), `gap` pixels of white between,
// RGBA. Tiles may differ in size; each cell is as large as the largest tile of its row / column.
Image contactSheet(const std::vector<std::vector<Image>>& rows, int gap = 4);

} // namespace citylod::bench
