// citylod generate: a reproducible procedural district (CityJSON 2.0 + CityJSONSeq + roads GeoJSON).

#include "Commands.h"

#include "citylod/preprocess/Generate.h"

#include <cstdio>
#include <memory>

namespace citylod::cli {

namespace {
struct GenerateOptions {
    gen::GenerateConfig config;
    std::string out;
};

Result<void> run(const GenerateOptions& o) {
    auto r = gen::generateDistrict(o.config, o.out);
    if (!r) return r.error();
    const auto& s = *r;
    std::printf("%-24s %s\n", "output", o.out.c_str());
    std::printf("%-24s %zu (%zu landmarks, %zu with interiors)\n", "buildings", s.buildings, s.landmarks, s.withInteriors);
    std::printf("%-24s %zu\n", "city objects", s.cityObjects);
    std::printf("%-24s %zu\n", "surfaces", s.surfaces);
    std::printf("%-24s %zu\n", "vertices", s.vertices);
    std::printf("%-24s %zu\n", "streets", s.streets);
    std::printf("%-24s %.0f m x %.0f m\n", "district", s.extent, s.extent);
    std::printf("%-24s %zu\n", "textures", s.textures);
    std::printf("%-24s %s\n", "CityJSONSeq", s.wroteSeq ? "city.city.jsonl" : "no (use --seq)");
    return {};
}
} // namespace

Command registerGenerate(CLI::App& app) {
    auto o = std::make_shared<GenerateOptions>();
    CLI::App* sub = app.add_subcommand(
        "generate",
        "Write a reproducible procedural city district: CityJSON 2.0 with textures, roads as GeoJSON");
    sub->footer(
        "Output (DIR): city.json (CityJSON 2.0, EPSG:32633 = WGS 84 / UTM 33N, origin near Vienna, heights in metres\n"
        "above flat ground), city.city.jsonl (CityJSONSeq, with --seq or more than 20000 buildings), roads.geojson\n"
        "(LineStrings: highway, class, width, name), textures/*.png (shared per neighbourhood style), summary.json.\n"
        "The same options give byte-identical files.");
    sub->add_option("--buildings,-n", o->config.buildings, "Number of buildings (landmarks included)")
        ->default_val(1000)
        ->check(CLI::Range(std::size_t(1), std::size_t(5000000)));
    sub->add_option("--seed,-s", o->config.seed, "Random seed; the same seed gives the same bytes")->default_val(1);
    sub->add_option("--out,-o", o->out, "Output folder (created when missing)")->required();
    sub->add_flag("--detail", o->config.detail,
                  "Model window openings (recessed panes, reveals) and ledges as geometry: a heavy input");
    sub->add_option("--interiors", o->config.interiors,
                    "Buildings that get storeys, rooms, interior walls with doors and slabs (0 for none)")
        ->default_val(8)
        ->check(CLI::Range(0, 1000000));
    sub->add_flag("--seq", o->config.seq, "Also write CityJSONSeq (automatic above 20000 buildings)");
    sub->add_option("--texture-size", o->config.textureSize, "Side of each generated texture in pixels")
        ->default_val(256)
        ->check(CLI::Range(16, 4096));
    return [o] { return run(*o); };
}

} // namespace citylod::cli
