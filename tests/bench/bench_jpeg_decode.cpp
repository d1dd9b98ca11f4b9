// Decoding a tile atlas on a streaming worker: libjpeg-turbo (what decodeImage uses for JPEG,
// engine/src/core/JpegDecode.cpp) against stb_image (what it used before, and still the fallback), in one
// run so the ratio is measured side by side.
//
//   build/tests/citylod_benchmarks --benchmark_filter=Jpeg --benchmark_repetitions=5
//
// Input: an atlas-like 448 x 664 image (the size of a typical leaf atlas of the 60,000-building district)
// tiled from the generator's facade and roof textures, JPEG-encoded as `citylod build` does (quality 85,
// libjpeg-turbo), decoded to RGBA as the glTF reader asks.

#include "core/JpegDecode.h"

#include "citylod/preprocess/Atlas.h"
#include "citylod/preprocess/Generate.h"

#include <benchmark/benchmark.h>
#include <stb_image.h>

#include <algorithm>

using namespace citylod;

namespace {

const std::vector<std::uint8_t>& atlasJpeg() {
    static const std::vector<std::uint8_t> bytes = [] {
        gen::GenerateConfig config;
        config.textureSize = 128;
        const std::vector<gen::StyleTexture> textures = gen::makeTextures(config);
        Image atlas = makeImage(448, 664, 3);
        for (int y = 0; y < atlas.height; ++y)
            for (int x = 0; x < atlas.width; ++x) {
                // 128-pixel cells, each from another texture, as an atlas packs the members' images.
                const std::size_t cell = std::size_t((y / 128) * 4 + x / 128);
                const Image& t = textures[cell % textures.size()].image;
                const std::uint8_t* s = t.at(x % t.width, y % t.height);
                std::copy(s, s + 3, atlas.at(x, y));
            }
        auto jpeg = encodeJpeg(atlas, 85);
        return jpeg ? *jpeg : std::vector<std::uint8_t>{};
    }();
    return bytes;
}

void BM_JpegDecode_LibjpegTurbo(benchmark::State& state) {
    const auto& bytes = atlasJpeg();
    for (auto _ : state) {
        auto image = decodeJpeg(bytes, "atlas", 4);
        if (!image) {
            state.SkipWithError(image.error().message.c_str());
            return;
        }
        benchmark::DoNotOptimize(image->pixels.data());
    }
    state.SetItemsProcessed(state.iterations() * 448 * 664);
}

void BM_JpegDecode_StbImage(benchmark::State& state) {
    const auto& bytes = atlasJpeg();
    for (auto _ : state) {
        int w = 0, h = 0, n = 0;
        stbi_uc* data = stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &n, 4);
        if (!data) {
            state.SkipWithError(stbi_failure_reason());
            return;
        }
        benchmark::DoNotOptimize(data);
        stbi_image_free(data);
    }
    state.SetItemsProcessed(state.iterations() * 448 * 664);
}

} // namespace

BENCHMARK(BM_JpegDecode_LibjpegTurbo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JpegDecode_StbImage)->Unit(benchmark::kMillisecond);
