// Interiors for cross-section demos: storeys, rooms, interior walls with door openings, slabs.
//
// Representation (documented in assets/generator/README.md): children of the
// Building, each with "parents": [building]:
//   BuildingStorey               one per storey, no geometry; attributes storeyIndex, elevation, rooms
//   BuildingRoom                 closed box (Solid): FloorSurface below, CeilingSurface above,
//                                InteriorWallSurface around; where a door leads to the next room, that side
//                                is split into an InteriorWallSurface with a notch and a Door polygon
//   BuildingConstructiveElement  "slab" (Solid box: FloorSurface on top, CeilingSurface below) and
//                                "interior wall" (MultiSolid: two jambs and a lintel around the door gap)
// Rooms sit in a row along the building's long axis, 0.3 m inside the outer walls, separated by 0.15 m
// walls; slabs are 0.25 m thick. The door gap (0.9 x 2.1 m) is empty space, so a section through it shows
// an opening.

#include "generate/Shapes.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace citylod::gen {

namespace {
using namespace detail;

std::string fmt2(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

// Frame of the building rectangle: p(x, y, z) = centre + x u + y v + z up.
struct Frame {
    glm::dvec2 c, u, v;
    glm::dvec3 p(double x, double y, double z) const {
        const glm::dvec2 q = c + x * u + y * v;
        return {q.x, q.y, z};
    }
    glm::dvec3 U() const { return {u.x, u.y, 0}; }
    glm::dvec3 V() const { return {v.x, v.y, 0}; }
};

// Side face of a room in the plane x = X, y in [y0, y1], z in [z0, z1], facing +x (sign > 0) or -x.
// With a door, the face is split into a notched wall and the door rectangle.
void roomSide(std::vector<GenSurface>& shell, const Frame& f, double X, int sign, double y0, double y1, double z0,
              double z1, bool door, double yd0, double yd1, double zd, int material) {
    // Counter-clockwise in (y, z) faces +x; reverse for -x.
    auto emit = [&](std::vector<glm::dvec2> yz, SemanticClass sem) {
        if (sign < 0) std::reverse(yz.begin(), yz.end());
        Ring3 r;
        for (const auto& q : yz) r.push_back(f.p(X, q.x, q.y));
        shell.push_back(makeFace(std::move(r), sem, material));
    };
    if (!door) {
        emit({{y0, z0}, {y1, z0}, {y1, z1}, {y0, z1}}, SemanticClass::InteriorWall);
        return;
    }
    emit({{y0, z0}, {yd0, z0}, {yd0, zd}, {yd1, zd}, {yd1, z0}, {y1, z0}, {y1, z1}, {y0, z1}}, SemanticClass::InteriorWall);
    emit({{yd0, z0}, {yd1, z0}, {yd1, zd}, {yd0, zd}}, SemanticClass::Door);
}

} // namespace

std::vector<GenObject> buildInterior(const PlannedBuilding& b) {
    std::vector<GenObject> out;
    const Frame f{b.center, b.axis, perpLeft(b.axis)};
    const double ext = 0.3, iw = 0.15, slab = 0.25, doorW = 0.9, doorH = 2.1;
    const double x0 = -b.width / 2 + ext, x1 = b.width / 2 - ext, y0 = -b.depth / 2 + ext, y1 = b.depth / 2 - ext;
    const int rooms = std::clamp(int(std::lround((x1 - x0) / 4.5)), 2, 5);
    const double roomW = ((x1 - x0) - (rooms - 1) * iw) / rooms;
    const double yd0 = y0 + 0.6, yd1 = yd0 + doorW;
    const int mat = interiorMaterial();
    const glm::dvec3 up{0, 0, 1};

    auto slabObject = [&](const std::string& id, double zb) {
        GenObject s;
        s.id = id;
        s.type = "BuildingConstructiveElement";
        s.parent = b.id;
        s.attributes = {{"function", "\"slab\""}};
        std::vector<GenSurface> box;
        addBox(box, f.p(x0, y0, zb), f.U() * (x1 - x0), f.V() * (y1 - y0), up * slab, SemanticClass::InteriorWall,
               SemanticClass::Floor, SemanticClass::Ceiling, mat);
        s.solids.push_back(std::move(box));
        return s;
    };

    for (int k = 0; k < b.storeys; ++k) {
        const double zf = k * b.storeyHeight, z0 = zf + slab;
        const double z1 = (k + 1 == b.storeys) ? b.eaveHeight - slab : (k + 1) * b.storeyHeight;
        if (z1 - z0 < doorH + 0.2) break;
        const std::string sid = b.id + "-S" + std::to_string(k);
        GenObject storey;
        storey.id = sid;
        storey.type = "BuildingStorey";
        storey.parent = b.id;
        std::string roomList = "[";
        out.push_back(slabObject(sid + "-slab", zf));
        for (int r = 0; r < rooms; ++r) {
            const double rx0 = x0 + r * (roomW + iw), rx1 = rx0 + roomW;
            GenObject room;
            room.id = sid + "-R" + std::to_string(r);
            room.type = "BuildingRoom";
            room.parent = b.id;
            room.attributes = {{"storey", "\"" + sid + "\""}, {"usage", r == 0 ? "\"hall\"" : "\"office\""}};
            std::vector<GenSurface> shell;
            // Floor (facing down, out of the room) and ceiling.
            // The floor ring carries the door jamb points too, so its edges meet the split sides exactly.
            const bool doorLeft = r > 0, doorRight = r + 1 < rooms;
            Ring3 floor = {f.p(rx0, y0, z0)};
            if (doorLeft) floor.insert(floor.end(), {f.p(rx0, yd0, z0), f.p(rx0, yd1, z0)});
            floor.insert(floor.end(), {f.p(rx0, y1, z0), f.p(rx1, y1, z0)});
            if (doorRight) floor.insert(floor.end(), {f.p(rx1, yd1, z0), f.p(rx1, yd0, z0)});
            floor.push_back(f.p(rx1, y0, z0));
            shell.push_back(makeFace(std::move(floor), SemanticClass::Floor, mat));
            shell.push_back(makeFace({f.p(rx0, y0, z1), f.p(rx1, y0, z1), f.p(rx1, y1, z1), f.p(rx0, y1, z1)},
                                     SemanticClass::Ceiling, mat));
            // Front (-y) and back (+y) walls.
            shell.push_back(makeFace({f.p(rx0, y0, z0), f.p(rx1, y0, z0), f.p(rx1, y0, z1), f.p(rx0, y0, z1)},
                                     SemanticClass::InteriorWall, mat));
            shell.push_back(makeFace({f.p(rx1, y1, z0), f.p(rx0, y1, z0), f.p(rx0, y1, z1), f.p(rx1, y1, z1)},
                                     SemanticClass::InteriorWall, mat));
            roomSide(shell, f, rx0, -1, y0, y1, z0, z1, doorLeft, yd0, yd1, z0 + doorH, mat);
            roomSide(shell, f, rx1, +1, y0, y1, z0, z1, doorRight, yd0, yd1, z0 + doorH, mat);
            room.solids.push_back(std::move(shell));
            roomList += (r ? ",\"" : "\"") + room.id + "\"";
            out.push_back(std::move(room));
            if (r + 1 < rooms) {  // the wall to the next room: two jambs and a lintel around the door gap
                GenObject w;
                w.id = sid + "-W" + std::to_string(r);
                w.type = "BuildingConstructiveElement";
                w.parent = b.id;
                w.attributes = {{"function", "\"interior wall\""}};
                const glm::dvec3 X = f.U() * iw;
                const auto S = SemanticClass::InteriorWall;
                std::vector<GenSurface> a, c, l;
                addBox(a, f.p(rx1, y0, z0), X, f.V() * (yd0 - y0), up * (z1 - z0), S, S, S, mat);
                addBox(c, f.p(rx1, yd1, z0), X, f.V() * (y1 - yd1), up * (z1 - z0), S, S, S, mat);
                addBox(l, f.p(rx1, yd0, z0 + doorH), X, f.V() * doorW, up * (z1 - z0 - doorH), S, S, S, mat);
                w.solids = {std::move(a), std::move(c), std::move(l)};
                out.push_back(std::move(w));
            }
        }
        storey.attributes = {{"storeyIndex", std::to_string(k)}, {"elevation", fmt2(zf)}, {"rooms", roomList + "]"}};
        out.push_back(std::move(storey));
    }
    out.push_back(slabObject(b.id + "-roofslab", b.eaveHeight - slab));
    return out;
}

} // namespace citylod::gen
