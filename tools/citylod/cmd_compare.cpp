// citylod compare: how far one picture is from another, with the measures `citylod bench` reports (SSIM
// of the luma, mean absolute error, share of pixels over a tolerance: bench/ImageMetrics.h), so a render
// of a tileset can be held against a reference render of the same camera (a finer τ, another operator,
// another build). --scale box-averages both first: at 4, a 4x4 block of pixels counts as one, which is
// how far apart two renders are once single-pixel detail no longer matters (docs/benchmarks.md, session 12).

#include "Commands.h"

#include "citylod/core/Image.h"
#include "citylod/engine/bench/ImageMetrics.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace citylod::cli {

namespace {
struct CompareOptions {
    std::string reference, image;
    int tolerance = 16;
    int scale = 1;
    std::string heatmap;
    bool json = false;
};

Result<void> run(const CompareOptions& o) {
    auto a = loadImage(o.reference, 4);
    if (!a) return a.error();
    auto b = loadImage(o.image, 4);
    if (!b) return b.error();
    if (a->width != b->width || a->height != b->height)
        return makeError(ErrorCode::InvalidInput, o.image + " is " + std::to_string(b->width) + "x" + std::to_string(b->height) + " but " +
                                                      o.reference + " is " + std::to_string(a->width) + "x" + std::to_string(a->height) +
                                                      ": render both at the same --width and --height");
    if (o.scale > a->width || o.scale > a->height)
        return makeError(ErrorCode::InvalidInput, "--scale " + std::to_string(o.scale) + " is larger than the images (" +
                                                      std::to_string(a->width) + "x" + std::to_string(a->height) + ")");
    const Image ra = o.scale > 1 ? bench::downscale(*a, o.scale) : *a;
    const Image rb = o.scale > 1 ? bench::downscale(*b, o.scale) : *b;
    auto d = bench::compareImages(ra, rb, o.tolerance);
    if (!d) return d.error();
    if (!o.heatmap.empty())
        if (auto w = writePng(o.heatmap, bench::differenceHeatmap(ra, rb)); !w) return w;
    if (o.json) {
        const nlohmann::json j = {{"reference", o.reference}, {"image", o.image},        {"width", ra.width},
                                  {"height", ra.height},      {"scale", o.scale},         {"tolerance", o.tolerance},
                                  {"ssim", d->ssim},          {"mean_absolute_error", d->meanAbsoluteError},
                                  {"share_over_tolerance", d->shareOverTolerance}};
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf("%s against %s (%dx%d%s)\n", o.image.c_str(), o.reference.c_str(), ra.width, ra.height,
                    o.scale > 1 ? (", box-averaged " + std::to_string(o.scale) + "x" + std::to_string(o.scale)).c_str() : "");
        std::printf("  SSIM (luma)          %.4f\n", d->ssim);
        std::printf("  mean absolute error  %.2f of 255\n", d->meanAbsoluteError);
        std::printf("  over tolerance %-3d   %.2f %% of the pixels\n", o.tolerance, 100.0 * d->shareOverTolerance);
        if (!o.heatmap.empty()) std::printf("wrote %s\n", o.heatmap.c_str());
    }
    return {};
}
} // namespace

Command registerCompare(CLI::App& app) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* sub = app.add_subcommand(
        "compare", "Compare a picture with a reference: SSIM, mean absolute error and pixels over a tolerance (as `bench` reports them)");
    sub->add_option("reference", o->reference, "Reference picture (PNG or JPEG), e.g. a render at a fine --tau")->required();
    sub->add_option("image", o->image, "Picture to measure, same size")->required();
    sub->add_option("--tolerance", o->tolerance, "Largest RGB difference (0-255) a pixel may have before it counts as changed")
        ->check(CLI::Range(0, 255))->capture_default_str();
    sub->add_option("--scale", o->scale, "Box-average both pictures over N x N pixels first (1: as they are)")
        ->check(CLI::Range(1, 64))->capture_default_str();
    sub->add_option("--heatmap", o->heatmap, "Also write the per-pixel difference as a PNG (black: equal; red to yellow: larger)");
    sub->add_flag("--json", o->json, "Print the result as JSON");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
