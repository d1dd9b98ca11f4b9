// buildFeature: the Building solid (ground, walls, roof) of one planned building, with its detail
// (windows, ledges) and interior children. The shell is closed: roof faces share their edges with the
// wall tops, gable walls carry the ridge apex, and the ground closes the bottom.

#include "generate/Shapes.h"

#include <cstdio>

namespace citylod::gen {

// Interiors.cpp
std::vector<GenObject> buildInterior(const PlannedBuilding& b);

namespace {
using namespace detail;

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}
std::string str(std::string_view s) { return "\"" + std::string(s) + "\""; }

glm::dvec3 at(const glm::dvec2& p, double z) { return {p.x, p.y, z}; }

struct ShellBuilder {
    const PlannedBuilding& b;
    bool detail;
    std::vector<GenSurface> shell;
    std::vector<std::vector<GenSurface>> ledges;
    int facade, roofTex, wallMat, roofMat;
    double perimeter = 0.0;  // running facade texture offset
    double roofOffset;

    ShellBuilder(const PlannedBuilding& pb, bool d)
        : b(pb), detail(d), facade(facadeTexture(pb.style)), roofTex(roofTexture(pb.style, pb.roofVariant)),
          wallMat(wallMaterial(pb.style)), roofMat(roofMaterial(pb.style)), roofOffset(double(pb.seed % 1000) / 1000.0) {}

    // A wall along a -> b. `profile` lists the top of the wall as (s, z) from s = len back to s = 0
    // (empty: flat top at the eaves). Rectangular walls get windows and ledges in detail mode.
    void wall(const glm::dvec2& a, const glm::dvec2& c, std::vector<glm::dvec2> top = {}) {
        const double len = glm::length(c - a);
        if (len < 1e-6) return;
        WallFrame f{a, (c - a) / len, perimeter};
        perimeter += len;
        const double h = b.eaveHeight;
        if (top.empty()) {
            if (detail) {
                addLedges(ledges, f, len, h, b.storeyHeight, wallMat);
                if (addWallWithWindows(shell, f, len, h, b.storeyHeight, facade, wallMat)) return;
            }
            top = {{len, h}, {0, h}};
        }
        std::vector<glm::dvec2> ring = {{0, 0}, {len, 0}};
        ring.insert(ring.end(), top.begin(), top.end());
        addWall(shell, f, {ring}, facade, wallMat);
    }

    void roof(Ring3 ring, std::vector<Ring3> holes = {}) {
        GenSurface s = makeFace(std::move(ring), SemanticClass::Roof, roofMat);
        for (auto& h : holes) s.rings.push_back(std::move(h));
        setRoofUvs(s, roofTex, roofOffset);
        shell.push_back(std::move(s));
    }

    void ground() {
        GenSurface g;
        g.semantic = SemanticClass::Ground;
        g.material = groundMaterial();
        for (const auto& r : b.footprint) {
            Ring3 rr;
            for (auto it = r.rbegin(); it != r.rend(); ++it) rr.push_back(at(*it, 0.0));
            g.rings.push_back(std::move(rr));
        }
        shell.push_back(std::move(g));
    }

    void allWallsFlat() {
        for (const auto& r : b.footprint)
            for (std::size_t i = 0; i < r.size(); ++i) wall(r[i], r[(i + 1) % r.size()]);
    }

    void build() {
        ground();
        const double h = b.eaveHeight, top = b.totalHeight();
        const glm::dvec2 u = b.axis, v = perpLeft(u);
        const double hw = b.width / 2, hd = b.depth / 2;
        const glm::dvec2 c0 = b.center - hw * u - hd * v, c1 = b.center + hw * u - hd * v;
        const glm::dvec2 c2 = b.center + hw * u + hd * v, c3 = b.center - hw * u + hd * v;
        switch (b.roof) {
        case RoofShape::Flat: {
            allWallsFlat();
            Ring3 outer;
            std::vector<Ring3> holes;
            for (std::size_t k = 0; k < b.footprint.size(); ++k) {
                Ring3 r;
                for (const auto& p : b.footprint[k]) r.push_back(at(p, h));
                if (k == 0) outer = std::move(r);
                else holes.push_back(std::move(r));
            }
            roof(std::move(outer), std::move(holes));
            break;
        }
        case RoofShape::Mansard: {
            allWallsFlat();
            const double d = mansardInset(b.roofHeight);
            Ring3 topOuter;
            std::vector<Ring3> topHoles;
            for (std::size_t k = 0; k < b.footprint.size(); ++k) {
                const Ring2& r = b.footprint[k];
                const Ring2 in = offsetLeft(r, d);
                for (std::size_t i = 0; i < r.size(); ++i) {
                    const std::size_t j = (i + 1) % r.size();
                    roof({at(r[i], h), at(r[j], h), at(in[j], top), at(in[i], top)});
                }
                Ring3 t;
                for (const auto& p : in) t.push_back(at(p, top));
                if (k == 0) topOuter = std::move(t);
                else topHoles.push_back(std::move(t));
            }
            roof(std::move(topOuter), std::move(topHoles));
            break;
        }
        case RoofShape::Gabled: {
            const double d = b.depth;
            wall(c0, c1);
            wall(c1, c2, {{d, h}, {d / 2, top}, {0, h}});
            wall(c2, c3);
            wall(c3, c0, {{d, h}, {d / 2, top}, {0, h}});
            const glm::dvec3 r0 = at(b.center - hw * u, top), r1 = at(b.center + hw * u, top);
            roof({at(c0, h), at(c1, h), r1, r0});
            roof({at(c2, h), at(c3, h), r0, r1});
            break;
        }
        case RoofShape::Shed: {
            const double d = b.depth;
            wall(c0, c1);
            wall(c1, c2, {{d, top}, {0, h}});
            wall(c2, c3, {{b.width, top}, {0, top}});
            wall(c3, c0, {{d, h}, {0, top}});
            roof({at(c0, h), at(c1, h), at(c2, top), at(c3, top)});
            break;
        }
        case RoofShape::Hipped:
        case RoofShape::Pyramid: {
            allWallsFlat();
            if (b.roof == RoofShape::Pyramid || b.width - b.depth < 0.05) {
                const glm::dvec3 apex = at(b.center, top);
                const glm::dvec2 cs[4] = {c0, c1, c2, c3};
                for (int i = 0; i < 4; ++i) roof({at(cs[i], h), at(cs[(i + 1) % 4], h), apex});
            } else {
                const glm::dvec3 r0 = at(b.center - (hw - hd) * u, top), r1 = at(b.center + (hw - hd) * u, top);
                roof({at(c0, h), at(c1, h), r1, r0});
                roof({at(c1, h), at(c2, h), r1});
                roof({at(c2, h), at(c3, h), r0, r1});
                roof({at(c3, h), at(c0, h), r0});
            }
            break;
        }
        case RoofShape::Dome: {
            allWallsFlat();
            const Ring2& ring = b.footprint[0];
            const int lat = 6;
            const double r = b.roofHeight;
            std::vector<Ring3> rings;
            for (int j = 0; j < lat; ++j) {
                const double phi = j * (kPi / 2) / lat, s = std::cos(phi);
                Ring3 rr;
                for (const auto& p : ring) rr.push_back(at(b.center + (p - b.center) * s, h + r * std::sin(phi)));
                rings.push_back(std::move(rr));
            }
            const glm::dvec3 apex = at(b.center, h + r);
            const std::size_t n = ring.size();
            for (int j = 0; j < lat; ++j)
                for (std::size_t i = 0; i < n; ++i) {
                    const std::size_t k = (i + 1) % n;
                    if (j + 1 < lat) roof({rings[std::size_t(j)][i], rings[std::size_t(j)][k], rings[std::size_t(j + 1)][k], rings[std::size_t(j + 1)][i]});
                    else roof({rings[std::size_t(j)][i], rings[std::size_t(j)][k], apex});
                }
            break;
        }
        }
    }
};

} // namespace

std::vector<GenObject> buildFeature(const DistrictPlan& plan, std::size_t index) {
    const PlannedBuilding& b = plan.buildings.at(index);
    ShellBuilder sb(b, plan.config.detail);
    sb.build();

    std::vector<GenObject> out;
    GenObject bo;
    bo.id = b.id;
    bo.type = "Building";
    bo.lod = plan.config.detail ? "3" : "2.2";
    bo.attributes = {
        {"measuredHeight", num(b.totalHeight())},
        {"storeysAboveGround", std::to_string(b.storeys)},
        {"roofType", str(toString(b.roof))},
        {"citylod:zone", str(toString(b.zone))},
        {"citylod:style", str(styleName(b.style))},
        {"citylod:footprint", str(toString(b.shape))},
        {"citylod:landmark", b.landmark ? "true" : "false"},
    };
    bo.solids.push_back(std::move(sb.shell));
    out.push_back(std::move(bo));
    if (!sb.ledges.empty()) {
        GenObject lo;
        lo.id = b.id + "-ledges";
        lo.type = "BuildingInstallation";
        lo.parent = b.id;
        lo.lod = "3";
        lo.attributes = {{"function", str("ledges")}};
        lo.solids = std::move(sb.ledges);
        out.front().children.push_back(lo.id);
        out.push_back(std::move(lo));
    }
    if (b.interiors)
        for (auto& child : buildInterior(b)) {
            // Same LoD as the shell: readers keep one LoD per building, and the interior must survive
            // that choice to reach the tiles (cross-section demo).
            child.lod = out.front().lod;
            out.front().children.push_back(child.id);
            out.push_back(std::move(child));
        }
    return out;
}

} // namespace citylod::gen
