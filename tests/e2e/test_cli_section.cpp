// End-to-end: `citylod section` (exact profiles) and `citylod render --section / --section-box`.
#include "ImageCompare.h"
#include "RunProcess.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/Image.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
ProcessResult runCitylod(std::vector<std::string> args, ProcessOptions o = {}) {
    args.insert(args.begin(), citylodExe());
    o.env.emplace("DISPLAY", std::nullopt);
    o.env.emplace("WAYLAND_DISPLAY", std::nullopt);
    return runProcess(args, o);
}

void expectBadInput(const ProcessResult& r, const std::string& mustMention) {
    EXPECT_EQ(r.exitCode, 2) << "stderr: " << r.err;
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << r.err;
    EXPECT_NE(errLines[0].find(mustMention), std::string::npos) << errLines[0];
}
} // namespace

// The LoD4 building cut horizontally at z = 114.5: its room and body polygons with areas; the GeoJSON
// carries class, id and area per polygon, and the closing step reports the virtual surfaces it added.
TEST(CliSection, Lod4BuildingProfileAsGeoJson) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "citygml/citygml4j/lod4_building_v2.gml");
    const fs::path dir = processScratchDir("cli_section");
    fs::create_directories(dir);
    const fs::path out = dir / "profile.geojson";
    auto r = runCitylod({"section", path, "--plane", "0,0,1,-114.5", "-o", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("virtual surfaces"), std::string::npos) << r.out;
    auto bytes = readFileBytes(out);
    ASSERT_TRUE(bytes.ok());
    const auto doc = nlohmann::json::parse(bytes->begin(), bytes->end());
    std::map<std::string, double> area;
    for (const auto& f : doc["features"])
        if (f["geometry"]["type"] == "Polygon") area[f["properties"]["class"].get<std::string>()] += f["properties"]["area"].get<double>();
    EXPECT_GT(area["room"], 10.0);
    EXPECT_GT(area["wall"], area["room"]) << "the body's cut contains the room's";
    auto svg = runCitylod({"section", path, "--plane", "1,0,0,0", "-o", (dir / "profile.svg").string()});
    EXPECT_EQ(svg.exitCode, 0) << svg.err;
    EXPECT_TRUE(fs::exists(dir / "profile.svg"));
}

TEST(CliSection, BadPlaneAndOutputAreBadInput) {
    expectBadInput(runCitylod({"section", "builtin:boxes", "--plane", "0,0,0,1", "-o", "x.svg"}), "normal is zero");
    expectBadInput(runCitylod({"section", "a.gml", "--plane", "0,0,1,1", "-o", "x.png"}), ".svg, .geojson");
    expectBadInput(runCitylod({"render", "builtin:boxes", "--section", "plane:1,2", "-o", "x.png"}), "expected 4");
    expectBadInput(runCitylod({"render", "builtin:boxes", "--section-box", "0,0,0,1,1,-1", "-o", "x.png"}), "min z");
}

// Headless render of the builtin boxes cut by a plane and by a box: the run reports the caps.
TEST(CliSection, RenderWithSectionPlaneAndBox) {
    const fs::path dir = processScratchDir("cli_section_render");
    fs::create_directories(dir);
    auto r = runCitylod({"render", "builtin:boxes", "--section", "plane:1,0,0,0", "--width", "160", "--height", "120", "-o",
                         (dir / "plane.png").string()},
                        glContextOptions());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("section: 1 planes"), std::string::npos) << r.out;
    auto b = runCitylod({"render", "builtin:boxes", "--section-box", "-5,-5,0,5,5,3", "--width", "160", "--height", "120",
                         "-o", (dir / "box.png").string()},
                        glContextOptions());
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_NE(b.out.find("section: 6 planes"), std::string::npos) << b.out;
}

namespace {
// A small generated district where every building that can have interiors has them (storeys, rooms,
// interior walls, slabs), built into a georeferenced tileset (the default --frame auto: ECEF root
// transform, which the runtime places in east-north-up metres at the model's south-west base corner).
const fs::path& interiorsTileset() {
    static const fs::path dir = [] {
        const fs::path d = processScratchDir("cli_section_interiors");
        fs::remove_all(d);
        auto g = runCitylod({"-q", "generate", "--buildings", "12", "--interiors", "12", "--seed", "4", "--texture-size",
                             "32", "--out", (d / "city").string()});
        EXPECT_EQ(g.exitCode, 0) << g.err;
        auto b = runCitylod({"-q", "build", (d / "city" / "city.json").string(), "--roads",
                             (d / "city" / "roads.geojson").string(), "--out", (d / "tiles").string()});
        EXPECT_EQ(b.exitCode, 0) << b.err;
        return d / "tiles";
    }();
    return dir;
}

// Pixels within 6 per channel of an sRGB colour.
std::size_t countNear(const Image& img, int r, int g, int b) {
    std::size_t n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            n += std::abs(p[0] - r) <= 6 && std::abs(p[1] - g) <= 6 && std::abs(p[2] - b) <= 6;
        }
    return n;
}
// The cap palette (capColor in Section.h, linear RGB) as the cap shader writes it (pow 1/2.2, unlit):
// rooms (0.95, 0.72, 0.10) -> (249, 220, 90), building structure (0.62, 0.10, 0.08) -> (205, 90, 81).
constexpr int kRoomCap[3] = {249, 220, 90}, kWallCap[3] = {205, 90, 81};
} // namespace

// A tileset with interiors cut open: a horizontal plane 4.5 m above the model's base (--section-origin
// center: relative to the model, so the test does not depend on where the generator puts buildings) shows
// room caps (yellow) and wall/slab caps (red) in the leaf tiles (--tau 1 draws leaves only: they carry
// the interiors, one feature id per volume); the same view without a section shows neither colour, so the
// colours come from the caps. In world terms (the default origin) a plane written for the model's middle
// can miss it: the world origin is the tileset's south-west base corner, so y >= -500 keeps everything,
// and the run says so and points at --section-origin center (the "no cut" a user met with plane:1,0,0,0).
TEST(CliSection, CutOpenTilesetWithInteriorsShowsRoomAndWallCaps) {
    const fs::path& tiles = interiorsTileset();
    ASSERT_TRUE(fs::exists(tiles / "tileset.json"));
    const fs::path dir = processScratchDir("cli_section_street");
    fs::create_directories(dir);
    const auto render = [&](std::vector<std::string> extra, const std::string& name) {
        std::vector<std::string> a = {"render", tiles.string(), "--no-textures", "--no-hatch", "--tau", "1", "--width",
                                      "480", "--height", "360", "-o", (dir / name).string()};
        a.insert(a.end(), extra.begin(), extra.end());
        return runCitylod(a, glContextOptions());
    };
    auto cut = render({"--section", "plane:0,0,-1,4.5", "--section-origin", "center"}, "cut.png");
    ASSERT_EQ(cut.exitCode, 0) << cut.err;
    EXPECT_NE(cut.out.find("crosses the model's bounds"), std::string::npos) << cut.out;
    auto plain = render({}, "plain.png");
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    auto world = render({"--section", "plane:0,1,0,500"}, "world.png");
    ASSERT_EQ(world.exitCode, 0) << world.err;
    EXPECT_NE(world.out.find("keeps all of the model"), std::string::npos) << world.out;
    EXPECT_NE(world.err.find("--section-origin center"), std::string::npos) << "the warning says what to do: " << world.err;

    auto a = loadImage(dir / "cut.png", 4), b = loadImage(dir / "plain.png", 4);
    ASSERT_TRUE(a.ok() && b.ok());
    const std::size_t rooms = countNear(*a, kRoomCap[0], kRoomCap[1], kRoomCap[2]);
    const std::size_t walls = countNear(*a, kWallCap[0], kWallCap[1], kWallCap[2]);
    std::printf("cut: %zu room-cap pixels, %zu wall-cap pixels; plain: %zu, %zu\n", rooms, walls,
                countNear(*b, kRoomCap[0], kRoomCap[1], kRoomCap[2]), countNear(*b, kWallCap[0], kWallCap[1], kWallCap[2]));
    EXPECT_GT(rooms, 200u) << "rooms cut open (yellow caps)";
    EXPECT_GT(walls, 100u) << "walls, slabs and buildings without interiors cut (red caps)";
    EXPECT_LT(countNear(*b, kRoomCap[0], kRoomCap[1], kRoomCap[2]), 20u) << "no cap colours without a section";
    EXPECT_LT(countNear(*b, kWallCap[0], kWallCap[1], kWallCap[2]), 20u);
}

// `render --section-handles` draws the viewer's handles over the image (SectionGizmo.h): two planes
// through the builtin boxes, the second highlighted, show both handle colours; the same cut without the
// flag shows neither (the boxes, caps and sky have no such colours), and a box shows its edges. Handle
// colours (linear) as the line shader writes them (pow 1/2.2): cyan (0.02, 0.55, 1) -> (43, 194, 255),
// amber (1, 0.6, 0) -> (255, 202, 0). Counts, not exact pixels: a 1-pixel line on 320x240 gives hundreds
// (measured: 164 cyan and 426 amber for the planes, 616 and 365 for the box).
TEST(CliSection, RenderDrawsSectionHandles) {
    const fs::path dir = processScratchDir("cli_section_handles");
    fs::create_directories(dir);
    const auto render = [&](std::vector<std::string> extra, const std::string& name) {
        std::vector<std::string> a = {"render", "builtin:boxes", "--width", "320", "--height", "240", "-o",
                                      (dir / name).string()};
        a.insert(a.end(), extra.begin(), extra.end());
        return runCitylod(a, glContextOptions());
    };
    // Planes x = 0 (keeps x >= 0) and z = 2 (keeps below) seen from the south-east; the box from closer.
    const std::vector<std::string> planes = {"--camera", "35,-45,30,0,0,2", "--section", "plane:1,0,0,0",
                                             "--section", "plane:0,0,-1,2"};
    auto plain = render(planes, "plain.png");
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    std::vector<std::string> withHandles = planes;
    withHandles.insert(withHandles.end(), {"--section-handles", "--section-highlight", "2"});
    auto handles = render(withHandles, "handles.png");
    ASSERT_EQ(handles.exitCode, 0) << handles.err;
    auto box = render({"--camera", "14,-18,12,0,0,1.5", "--section-box", "-5,-5,0,5,5,3", "--section-handles",
                       "--section-highlight", "5"},
                      "box.png");
    ASSERT_EQ(box.exitCode, 0) << box.err;

    auto a = loadImage(dir / "plain.png", 4), b = loadImage(dir / "handles.png", 4), c = loadImage(dir / "box.png", 4);
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    const std::size_t cyanPlain = countNear(*a, 43, 194, 255), amberPlain = countNear(*a, 255, 202, 0);
    const std::size_t cyan = countNear(*b, 43, 194, 255), amber = countNear(*b, 255, 202, 0);
    const std::size_t cyanBox = countNear(*c, 43, 194, 255), amberBox = countNear(*c, 255, 202, 0);
    std::printf("handle pixels: plain cyan %zu amber %zu; handles cyan %zu amber %zu; box cyan %zu amber %zu\n",
                cyanPlain, amberPlain, cyan, amber, cyanBox, amberBox);
    EXPECT_LT(cyanPlain, 5u) << "no handle colour without --section-handles";
    EXPECT_LT(amberPlain, 5u);
    EXPECT_GT(cyan, 120u) << "plane 1's outline and arrow";
    EXPECT_GT(amber, 250u) << "plane 2 (highlighted)";
    EXPECT_GT(cyanBox, 400u) << "the box's edges and face marks";
    EXPECT_GT(amberBox, 200u) << "the highlighted top face (+z): its outline and mark";

    expectBadInput(runCitylod({"render", "builtin:boxes", "--section", "plane:1,0,0,0", "--section-handles",
                               "--section-highlight", "2", "-o", "x.png"}),
                   "expected 1 to 1");
    expectBadInput(runCitylod({"render", "builtin:boxes", "--section", "plane:1,0,0,0", "--section-highlight", "1", "-o",
                               "x.png"}),
                   "needs --section-handles");
}

namespace {
// Rows of a tile's EXT_structural_metadata property table (its feature count), from the GLB's JSON chunk.
std::size_t featureRowsOf(const fs::path& glb) {
    auto bytes = readFileBytes(glb);
    EXPECT_TRUE(bytes.ok()) << glb;
    if (!bytes || bytes->size() < 20) return 0;
    std::uint32_t length = 0;
    std::memcpy(&length, bytes->data() + 12, 4);
    const auto json = nlohmann::json::parse(bytes->begin() + 20, bytes->begin() + 20 + length);
    return json["extensions"]["EXT_structural_metadata"]["propertyTables"][0]["count"].get<std::size_t>();
}
} // namespace

// Level-1 parents (the tiles right above the leaves) keep per-volume feature ids when conflation and QEM
// left every volume closed, which they do on generated interiors: each such tile has exactly as many
// features as its leaf children together (one per building body, room, wall element and slab), not one
// per building; the building with interiors makes the sum larger than the child count.
TEST(CliSection, LevelOneTilesKeepPerVolumeFeatureIds) {
    const fs::path& tiles = interiorsTileset();
    auto bytes = readFileBytes(tiles / "tileset.json");
    ASSERT_TRUE(bytes.ok());
    const auto doc = nlohmann::json::parse(bytes->begin(), bytes->end());
    std::size_t parents = 0, volumesAboveBuildings = 0;
    std::vector<const nlohmann::json*> stack{&doc["root"]};
    while (!stack.empty()) {
        const nlohmann::json& t = *stack.back();
        stack.pop_back();
        if (!t.contains("children")) continue;
        bool leafChildren = true;
        for (const auto& k : t["children"]) {
            leafChildren = leafChildren && !k.contains("children");
            stack.push_back(&k);
        }
        if (!leafChildren || !t.contains("content")) continue;
        std::size_t sum = 0;
        for (const auto& k : t["children"]) sum += featureRowsOf(tiles / k["content"]["uri"].get<std::string>());
        EXPECT_EQ(featureRowsOf(tiles / t["content"]["uri"].get<std::string>()), sum) << t["content"]["uri"];
        volumesAboveBuildings += sum - t["children"].size();
        ++parents;
    }
    EXPECT_GT(parents, 0u);
    EXPECT_GT(volumesAboveBuildings, 10u) << "the district has buildings with interiors";
}

TEST(CliSection, BadSectionOriginIsBadInput) {
    expectBadInput(runCitylod({"render", "builtin:boxes", "--section", "plane:1,0,0,0", "--section-origin", "middle", "-o",
                               "x.png"}),
                   "--section-origin");
}

// Per-volume feature ids end to end: `citylod section` on the built tileset finds as many volumetric
// features as on the city file it was built from (each room, wall element and slab its own solid in the
// leaf tiles; with one id per building, touching volumes weld into one), and a floor-plan cut 4.5 m above
// the base gives the same room area (within the grid scale factor and curvature of the georeferenced
// frame, well under 1 %). A .json city file is read as a city model, not as a tileset.
TEST(CliSection, TilesetProfileHasTheCityModelsVolumes) {
    const fs::path& tiles = interiorsTileset();
    const fs::path city = tiles.parent_path() / "city" / "city.json";
    const fs::path dir = processScratchDir("cli_section_volumes");
    fs::create_directories(dir);
    const auto profile = [&](const fs::path& input, const std::string& name, std::size_t& features) {
        auto r = runCitylod({"section", input.string(), "--plane", "0,0,-1,4.5", "--origin", "center", "-o",
                             (dir / name).string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        std::smatch m;
        EXPECT_TRUE(std::regex_search(r.out, m, std::regex(R"((\d+) volumetric features)"))) << r.out;
        features = m.size() > 1 ? std::stoul(m[1]) : 0;
        auto bytes = readFileBytes(dir / name);
        EXPECT_TRUE(bytes.ok());
        double rooms = 0.0;
        if (!bytes) return rooms;
        const auto doc = nlohmann::json::parse(bytes->begin(), bytes->end());
        for (const auto& f : doc["features"])
            if (f["geometry"]["type"] == "Polygon" && f["properties"]["class"] == "room") rooms += f["properties"]["area"].get<double>();
        return rooms;
    };
    std::size_t fromCity = 0, fromTiles = 0;
    const double cityRooms = profile(city, "city.geojson", fromCity);
    const double tileRooms = profile(tiles, "tiles.geojson", fromTiles);
    EXPECT_GT(fromCity, 12u) << "buildings plus their rooms, walls and slabs";
    EXPECT_EQ(fromTiles, fromCity);
    EXPECT_GT(cityRooms, 50.0);
    EXPECT_NEAR(tileRooms, cityRooms, 0.01 * cityRooms);
}

namespace {
// Drives `citylod view builtin:boxes` under Xvfb with xdotool (XTEST events, as a user's): X turns the
// section on (one plane x >= centre), then with mode "drag" Ctrl + left drag from the window centre 20
// pixels to the right, then P writes the screenshot and Esc quits. Sleeps leave the viewer time to see
// each event (events queue in the X server, so a slow frame delays but does not lose them).
const char* kDriveViewer = R"(#!/bin/bash
"$1" view builtin:boxes --width 400 --height 300 --screenshot "$2" &
pid=$!
wid=$(xdotool search --sync --onlyvisible --name citylod | head -1)
sleep 1
xdotool mousemove --window "$wid" 200 150; sleep 0.3
xdotool key x; sleep 0.5
if [ "$3" = drag ]; then
  xdotool keydown ctrl; sleep 0.2; xdotool mousedown 1; sleep 0.5
  for x in 205 210 215 220; do xdotool mousemove --window "$wid" $x 150; sleep 0.2; done
  sleep 0.3; xdotool mouseup 1; sleep 0.2; xdotool keyup ctrl; sleep 0.3
fi
xdotool key p; sleep 1
xdotool key Escape
wait $pid
)";

// Pixels that are not the sky (the top-left corner's colour).
std::size_t modelPixels(const Image& img) {
    const std::uint8_t* sky = img.at(0, 0);
    std::size_t n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            n += std::abs(p[0] - sky[0]) + std::abs(p[1] - sky[1]) + std::abs(p[2] - sky[2]) > 24;
        }
    return n;
}
} // namespace

// The viewer's mouse handle: Ctrl + drag to the right grabs the section plane under the cursor (through
// the model's centre, normal +x, seen from the south-west) and moves it along +x, so more of the model is
// cut away than with the plane where X put it, and the screenshot shows fewer model pixels.
TEST(CliSection, ViewerCtrlDragMovesTheSectionPlane) {
    if (!fs::exists("/usr/bin/xvfb-run")) GTEST_SKIP() << "xvfb-run not installed (apt-get install xvfb xauth)";
    if (!fs::exists("/usr/bin/xdotool")) GTEST_SKIP() << "xdotool not installed (apt-get install xdotool)";
    const fs::path dir = processScratchDir("cli_section_viewer");
    fs::create_directories(dir);
    const fs::path script = dir / "drive.sh";
    ASSERT_TRUE(writeFileAtomic(script, std::string(kDriveViewer)).ok());
    const auto shoot = [&](const std::string& mode) {
        const fs::path shot = dir / ("view-" + mode + ".png");
        fs::remove(shot);
        auto r = runProcess({"/usr/bin/xvfb-run", "-a", "-s", "-screen 0 800x600x24", "/bin/bash", script.string(),
                             citylodExe(), shot.string(), mode},
                            glContextOptions(120));
        EXPECT_EQ(r.exitCode, 0) << r.err;
        auto img = loadImage(shot, 4);
        EXPECT_TRUE(img.ok()) << shot << "\n" << r.err;
        return img.ok() ? modelPixels(*img) : std::size_t(0);
    };
    const std::size_t cut = shoot("section"), dragged = shoot("drag");
    std::printf("model pixels: section %zu, after Ctrl+drag %zu\n", cut, dragged);
    EXPECT_GT(cut, 2000u);
    EXPECT_LT(double(dragged), 0.9 * double(cut)) << "the drag moved the plane along +x, cutting more away";
    EXPECT_GT(dragged, 200u) << "a 20-pixel drag moves the plane a few metres, not past the model";
}
