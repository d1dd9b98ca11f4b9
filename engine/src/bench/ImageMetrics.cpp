// Image fidelity metrics (contract in citylod/engine/bench/ImageMetrics.h).
// SSIM: Wang, Bovik, Sheikh, Simoncelli, IEEE TIP 13(4) 600-612, 2004, eq. 13 with the paper's constants
// (K1 = 0.01, K2 = 0.03, 11x11 circular-symmetric Gaussian, sigma 1.5), averaged over the image (eq. 17).

#include "citylod/engine/bench/ImageMetrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

namespace citylod::bench {

namespace {
constexpr int kWindow = 11;
constexpr double kSigma = 1.5;

std::array<float, kWindow> gaussianKernel() {
    std::array<float, kWindow> k{};
    double sum = 0.0;
    for (int i = 0; i < kWindow; ++i) {
        const double x = i - kWindow / 2;
        k[std::size_t(i)] = float(std::exp(-x * x / (2.0 * kSigma * kSigma)));
        sum += k[std::size_t(i)];
    }
    for (float& v : k) v = float(v / sum);
    return k;
}

// "Valid" separable filtering: output (w - 10) x (h - 10), each value the Gaussian-weighted mean of the
// window whose top-left corner it is.
std::vector<float> filterValid(const std::vector<float>& in, int w, int h, const std::array<float, kWindow>& k) {
    const int ow = w - kWindow + 1, oh = h - kWindow + 1;
    std::vector<float> rows(std::size_t(ow) * std::size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < ow; ++x) {
            float s = 0.0f;
            for (int i = 0; i < kWindow; ++i) s += k[std::size_t(i)] * in[std::size_t(y) * std::size_t(w) + std::size_t(x + i)];
            rows[std::size_t(y) * std::size_t(ow) + std::size_t(x)] = s;
        }
    std::vector<float> out(std::size_t(ow) * std::size_t(oh));
    for (int y = 0; y < oh; ++y)
        for (int x = 0; x < ow; ++x) {
            float s = 0.0f;
            for (int i = 0; i < kWindow; ++i) s += k[std::size_t(i)] * rows[std::size_t(y + i) * std::size_t(ow) + std::size_t(x)];
            out[std::size_t(y) * std::size_t(ow) + std::size_t(x)] = s;
        }
    return out;
}

double ssimOf(double mx, double my, double vx, double vy, double cxy) {
    constexpr double c1 = (0.01 * 255.0) * (0.01 * 255.0), c2 = (0.03 * 255.0) * (0.03 * 255.0);
    return ((2.0 * mx * my + c1) * (2.0 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
}
} // namespace

std::vector<float> lumaOf(const Image& image) {
    std::vector<float> y(std::size_t(image.width) * std::size_t(image.height));
    for (int r = 0; r < image.height; ++r)
        for (int c = 0; c < image.width; ++c) {
            const std::uint8_t* p = image.at(c, r);
            y[std::size_t(r) * std::size_t(image.width) + std::size_t(c)] = 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2];
        }
    return y;
}

double ssimLuma(const std::vector<float>& a, const std::vector<float>& b, int w, int h) {
    if (w <= 0 || h <= 0) return 1.0;
    if (w < kWindow || h < kWindow) {
        // One window over the whole image, uniform weights.
        const double n = double(w) * h;
        double mx = 0, my = 0;
        for (std::size_t i = 0; i < a.size(); ++i) mx += a[i], my += b[i];
        mx /= n, my /= n;
        double vx = 0, vy = 0, cxy = 0;
        for (std::size_t i = 0; i < a.size(); ++i) {
            vx += (a[i] - mx) * (a[i] - mx);
            vy += (b[i] - my) * (b[i] - my);
            cxy += (a[i] - mx) * (b[i] - my);
        }
        return ssimOf(mx, my, vx / n, vy / n, cxy / n);
    }
    const auto k = gaussianKernel();
    std::vector<float> aa(a.size()), bb(a.size()), ab(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        aa[i] = a[i] * a[i];
        bb[i] = b[i] * b[i];
        ab[i] = a[i] * b[i];
    }
    const auto mx = filterValid(a, w, h, k), my = filterValid(b, w, h, k);
    const auto sxx = filterValid(aa, w, h, k), syy = filterValid(bb, w, h, k), sxy = filterValid(ab, w, h, k);
    double sum = 0.0;
    for (std::size_t i = 0; i < mx.size(); ++i) {
        const double x = mx[i], y = my[i];
        // Variances from E[x^2] - E[x]^2 can round slightly below zero on flat areas.
        sum += ssimOf(x, y, std::max(0.0, sxx[i] - x * x), std::max(0.0, syy[i] - y * y), sxy[i] - x * y);
    }
    return sum / double(mx.size());
}

Result<ImageDifference> compareImages(const Image& a, const Image& b, int tolerance) {
    auto d = pixelDifference(a, b, tolerance);
    if (d && !a.empty()) d->ssim = ssimLuma(lumaOf(a), lumaOf(b), a.width, a.height);
    return d;
}

Result<ImageDifference> pixelDifference(const Image& a, const Image& b, int tolerance) {
    if (a.width != b.width || a.height != b.height)
        return makeError(ErrorCode::InvalidInput, "image difference: sizes differ (" + std::to_string(a.width) + "x" +
                                                      std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                                                      std::to_string(b.height) + ")");
    if (a.channels < 3 || b.channels < 3)
        return makeError(ErrorCode::InvalidInput, "image difference: RGB or RGBA images expected");
    ImageDifference d;
    if (a.empty()) return d;
    double abs = 0.0;
    std::size_t over = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::uint8_t* p = a.at(x, y);
            const std::uint8_t* q = b.at(x, y);
            int worst = 0;
            for (int c = 0; c < 3; ++c) {
                const int diff = std::abs(int(p[c]) - int(q[c]));
                abs += diff;
                worst = std::max(worst, diff);
            }
            if (worst > tolerance) ++over;
        }
    const double pixels = double(a.width) * a.height;
    d.meanAbsoluteError = abs / (3.0 * pixels);
    d.shareOverTolerance = double(over) / pixels;
    return d;
}

Image downscale(const Image& image, int factor) {
    factor = std::max(factor, 1);
    const int w = std::max(1, (image.width + factor - 1) / factor), h = std::max(1, (image.height + factor - 1) / factor);
    Image out = makeImage(w, h, image.channels);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::array<int, 4> sum{};
            int n = 0;
            for (int sy = y * factor; sy < std::min(image.height, (y + 1) * factor); ++sy)
                for (int sx = x * factor; sx < std::min(image.width, (x + 1) * factor); ++sx) {
                    const std::uint8_t* p = image.at(sx, sy);
                    for (int c = 0; c < image.channels; ++c) sum[std::size_t(c)] += p[c];
                    ++n;
                }
            std::uint8_t* q = out.at(x, y);
            for (int c = 0; c < image.channels; ++c) q[c] = std::uint8_t(n ? (sum[std::size_t(c)] + n / 2) / n : 0);
        }
    return out;
}

Image differenceHeatmap(const Image& a, const Image& b) {
    const int w = std::min(a.width, b.width), h = std::min(a.height, b.height);
    Image out = makeImage(w, h, 4, 255);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint8_t* p = a.at(x, y);
            const std::uint8_t* q = b.at(x, y);
            int worst = 0;
            for (int c = 0; c < std::min({3, a.channels, b.channels}); ++c) worst = std::max(worst, std::abs(int(p[c]) - int(q[c])));
            const int v = std::min(255 * 2, worst * 4);  // 0..510: black -> red -> yellow
            std::uint8_t* o = out.at(x, y);
            o[0] = std::uint8_t(std::min(v, 255));
            o[1] = std::uint8_t(std::max(0, v - 255));
            o[2] = 0;
            o[3] = 255;
        }
    return out;
}

Image contactSheet(const std::vector<std::vector<Image>>& rows, int gap) {
    gap = std::max(gap, 0);
    std::size_t columns = 0;
    for (const auto& r : rows) columns = std::max(columns, r.size());
    std::vector<int> colWidth(columns, 0), rowHeight(rows.size(), 0);
    for (std::size_t r = 0; r < rows.size(); ++r)
        for (std::size_t c = 0; c < rows[r].size(); ++c) {
            colWidth[c] = std::max(colWidth[c], rows[r][c].width);
            rowHeight[r] = std::max(rowHeight[r], rows[r][c].height);
        }
    int w = gap, h = gap;
    for (int cw : colWidth) w += cw + gap;
    for (int rh : rowHeight) h += rh + gap;
    Image sheet = makeImage(std::max(w, 1), std::max(h, 1), 4, 255);
    int y0 = gap;
    for (std::size_t r = 0; r < rows.size(); ++r) {
        int x0 = gap;
        for (std::size_t c = 0; c < rows[r].size(); ++c) {
            const Image& t = rows[r][c];
            for (int y = 0; y < t.height; ++y)
                for (int x = 0; x < t.width; ++x) {
                    const std::uint8_t* p = t.at(x, y);
                    std::uint8_t* q = sheet.at(x0 + x, y0 + y);
                    for (int k = 0; k < 3; ++k) q[k] = p[std::min(k, t.channels - 1)];
                    q[3] = 255;
                }
            x0 += colWidth[c] + gap;
        }
        y0 += rowHeight[r] + gap;
    }
    return sheet;
}

} // namespace citylod::bench
