#include "TestTileset.h"

#include "citylod/core/FileIo.h"
#include "citylod/core/Image.h"
#include "citylod/core/Tileset.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace citylod::test {

namespace {
glm::vec3 toYUp(const glm::dvec3& p) { return glm::vec3(float(p.x), float(p.z), float(-p.y)); }

void appendU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
template <class T> void appendRaw(std::vector<std::uint8_t>& out, const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
}
} // namespace

std::vector<std::uint8_t> makeBoxesGlb(const std::vector<BoxMesh>& boxes, const glm::vec3& baseColor) {
    return makeBoxesGlb(boxes, baseColor, BoxTexture{});
}

std::vector<std::uint8_t> makeBoxesGlb(const std::vector<BoxMesh>& boxes, const glm::vec3& baseColor,
                                       const BoxTexture& texture) {
    const bool textured = !texture.imageUri.empty();
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> indices;
    // Faces as (normal, u, v) in z-up; corners c + (+-u) + (+-v) counter-clockwise seen from outside.
    for (const BoxMesh& b : boxes) {
        const glm::dvec3 c = 0.5 * (b.min + b.max), h = 0.5 * (b.max - b.min);
        const glm::dvec3 ax[3] = {{h.x, 0, 0}, {0, h.y, 0}, {0, 0, h.z}};
        for (int axis = 0; axis < 3; ++axis)
            for (int sign = -1; sign <= 1; sign += 2) {
                const glm::dvec3 n = ax[axis] * double(sign);
                const glm::dvec3 u = ax[(axis + 1) % 3] * double(sign), v = ax[(axis + 2) % 3];
                const auto base = std::uint32_t(positions.size());
                const glm::dvec3 corners[4] = {c + n - u - v, c + n + u - v, c + n + u + v, c + n - u + v};
                for (const auto& p : corners) {
                    positions.push_back(toYUp(p));
                    normals.push_back(glm::normalize(toYUp(n)));
                }
                const float r = texture.repeats;
                const glm::vec2 faceUvs[4] = {{0, r}, {r, r}, {r, 0}, {0, 0}};
                for (const glm::vec2& uv : faceUvs) uvs.push_back(axis == 2 && sign > 0 ? texture.roofUv : uv);
                for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + k);
            }
    }
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    std::vector<std::uint8_t> bin;
    appendRaw(bin, positions);
    appendRaw(bin, normals);
    appendRaw(bin, indices);
    const std::size_t vBytes = positions.size() * sizeof(glm::vec3), iBytes = indices.size() * 4;
    const std::size_t uvOffset = bin.size();
    if (textured) appendRaw(bin, uvs);
    char json[8192];
    std::snprintf(
        json, sizeof json,
        R"({"asset":{"version":"2.0","generator":"citylod test"},"scene":0,"scenes":[{"nodes":[0]}],)"
        R"("nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"indices":2,"material":0}]}],)"
        R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[%.4f,%.4f,%.4f,1],"metallicFactor":0,"roughnessFactor":1}}],)"
        R"("buffers":[{"byteLength":%zu}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":%zu,"target":34962},)"
        R"({"buffer":0,"byteOffset":%zu,"byteLength":%zu,"target":34962},{"buffer":0,"byteOffset":%zu,"byteLength":%zu,"target":34963}],)"
        R"("accessors":[{"bufferView":0,"componentType":5126,"count":%zu,"type":"VEC3","min":[%.6f,%.6f,%.6f],"max":[%.6f,%.6f,%.6f]},)"
        R"({"bufferView":1,"componentType":5126,"count":%zu,"type":"VEC3"},{"bufferView":2,"componentType":5125,"count":%zu,"type":"SCALAR"}]})",
        double(baseColor.x), double(baseColor.y), double(baseColor.z), bin.size(), vBytes, vBytes, vBytes, 2 * vBytes,
        iBytes, positions.size(), double(lo.x), double(lo.y), double(lo.z), double(hi.x), double(hi.y), double(hi.z),
        normals.size(), indices.size());
    std::string j = json;
    if (textured) {
        const auto replaceOnce = [&](const std::string& from, const std::string& to) { j.replace(j.find(from), from.size(), to); };
        replaceOnce(R"("NORMAL":1})", R"("NORMAL":1,"TEXCOORD_0":3})");
        replaceOnce(R"("metallicFactor":0)", R"("baseColorTexture":{"index":0},"metallicFactor":0)");
        replaceOnce(R"("target":34963}])", R"("target":34963},{"buffer":0,"byteOffset":)" + std::to_string(uvOffset) +
                                               R"(,"byteLength":)" + std::to_string(uvs.size() * sizeof(glm::vec2)) + R"(,"target":34962}])");
        replaceOnce(R"("type":"SCALAR"}])", R"("type":"SCALAR"},{"bufferView":3,"componentType":5126,"count":)" +
                                                std::to_string(uvs.size()) + R"(,"type":"VEC2"}])");
        j.pop_back();  // the closing brace
        j += R"(,"images":[{"uri":")" + texture.imageUri + R"("}],"samplers":[{"wrapS":10497,"wrapT":10497}],)"
             R"("textures":[{"source":0,"sampler":0}]})";
    }
    while (j.size() % 4) j += ' ';
    while (bin.size() % 4) bin.push_back(0);
    std::vector<std::uint8_t> glb;
    appendU32(glb, 0x46546C67u);
    appendU32(glb, 2);
    appendU32(glb, std::uint32_t(12 + 8 + j.size() + 8 + bin.size()));
    appendU32(glb, std::uint32_t(j.size()));
    appendU32(glb, 0x4E4F534Au);
    glb.insert(glb.end(), j.begin(), j.end());
    appendU32(glb, std::uint32_t(bin.size()));
    appendU32(glb, 0x004E4942u);
    glb.insert(glb.end(), bin.begin(), bin.end());
    return glb;
}

Result<TestTileset> writeTestTileset(const std::filesystem::path& dir, const TestTilesetOptions& o) {
    std::error_code ec;
    std::filesystem::create_directories(dir / "tiles", ec);
    if (ec) return makeError(ErrorCode::Io, dir.string() + ": cannot create: " + ec.message());
    TestTileset out;
    out.dir = dir;
    out.tileset = dir / "tileset.json";

    // Leaves: 4x4 buildings; leaf index = 4 * row + column, cell 16 m, footprint 10 m, heights 8..29 m.
    std::vector<BoxMesh> leaves;
    for (int i = 0; i < 16; ++i) {
        const double x0 = (i % 4) * 16.0 + 3.0, y0 = (i / 4) * 16.0 + 3.0;
        const double height = 8.0 + double((i * 7) % 22);
        leaves.push_back({{x0, y0, 0.0}, {x0 + 10.0, y0 + 10.0, height}});
    }
    const auto unionOf = [](const std::vector<BoxMesh>& boxes) {
        BoxMesh u{glm::dvec3(1e30), glm::dvec3(-1e30)};
        for (const auto& b : boxes) {
            u.min = glm::min(u.min, b.min);
            u.max = glm::max(u.max, b.max);
        }
        return u;
    };

    TileTree tree;
    tree.geometricError = 32.0;
    const glm::dmat4 rootTransform = glm::translate(glm::dmat4(1.0), o.origin);
    const auto addNode = [&](int parent, const BoxMesh& bounds, double error, int level, const std::string& uri,
                             std::uint64_t triangles) {
        TileNode n;
        n.parent = parent;
        n.boundingVolume.kind = BoundingVolumeKind::Box;
        n.boundingVolume.box.center = 0.5 * (bounds.min + bounds.max);
        const glm::dvec3 h = 0.5 * (bounds.max - bounds.min);
        n.boundingVolume.box.halfAxes = glm::dmat3(h.x, 0, 0, 0, h.y, 0, 0, 0, h.z);
        n.geometricError = error;
        n.contentUri = uri;
        CitylodExtras e;
        e.level = level;
        e.op = "test-box";
        e.sphere = Sphere{n.boundingVolume.box.center, glm::length(h)};
        e.buildingIds = {uri};
        e.triangleCount = triangles;
        n.citylod = e;
        const auto index = std::uint32_t(tree.nodes.size());
        if (parent >= 0) tree.nodes[std::size_t(parent)].children.push_back(index);
        tree.nodes.push_back(std::move(n));
        return int(index);
    };
    struct Content { std::string uri; std::vector<BoxMesh> boxes; int leaf; };
    std::vector<Content> contents;
    const BoxMesh rootBox = unionOf(leaves);
    const int root = addNode(-1, rootBox, 16.0, 2, "tiles/L2_0.glb", o.rootHoldsBuildings ? 12 * leaves.size() : 12);
    tree.nodes[std::size_t(root)].transform = rootTransform;
    tree.nodes[std::size_t(root)].worldTransform = rootTransform;
    contents.push_back({"tiles/L2_0.glb", o.rootHoldsBuildings ? leaves : std::vector<BoxMesh>{rootBox}, -1});
    for (int q = 0; q < 4; ++q) {
        std::vector<BoxMesh> group;
        std::vector<int> groupLeaves;
        for (int i = 0; i < 16; ++i)
            if ((i % 4) / 2 == q % 2 && (i / 4) / 2 == q / 2) {
                group.push_back(leaves[std::size_t(i)]);
                groupLeaves.push_back(i);
            }
        const BoxMesh box = unionOf(group);
        const std::string uri = "tiles/L1_" + std::to_string(q) + ".glb";
        const int mid = addNode(root, box, 8.0, 1, uri, 12);
        tree.nodes[std::size_t(mid)].worldTransform = rootTransform;
        contents.push_back({uri, {box}, -1});
        for (int i : groupLeaves) {
            const std::string leafUri = "tiles/L0_" + std::to_string(i) + ".glb";
            const int leaf = addNode(mid, leaves[std::size_t(i)], 0.0, 0, leafUri, 12);
            tree.nodes[std::size_t(leaf)].worldTransform = rootTransform;
            contents.push_back({leafUri, {leaves[std::size_t(i)]}, i});
        }
    }
    if (auto w = writeTileset(tree, out.tileset); !w) return w.error();
    if (o.textured) {
        Image image = makeImage(kTestTextureSize, kTestTextureSize, 3);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                std::uint8_t* p = image.at(x, y);
                const bool red = x < 2 && y < 2, white = ((x / 2) + (y / 2)) % 2 == 0;
                p[0] = red ? 230 : white ? 240 : 20;
                p[1] = red ? 20 : white ? 240 : 40;
                p[2] = red ? 20 : white ? 240 : 140;
            }
        if (auto w = writePng(dir / "tiles" / "texture.png", image); !w) return w.error();
    }
    for (const Content& c : contents) {
        if (c.leaf >= 0 && c.leaf == o.missingLeaf) {
            std::filesystem::remove(dir / c.uri, ec);
            continue;
        }
        BoxTexture texture;
        if (o.textured) {
            texture.imageUri = "texture.png";
            texture.repeats = 16.0f;
            texture.roofUv = glm::vec2(1.0f / kTestTextureSize);  // the corner of the four red texels
        }
        std::vector<std::uint8_t> glb = makeBoxesGlb(c.boxes, o.textured ? glm::vec3(1.0f) : glm::vec3(0.72f, 0.72f, 0.70f), texture);
        if (c.leaf >= 0 && c.leaf == o.corruptLeaf) glb.resize(glb.size() / 2);
        if (auto w = writeFileAtomic(dir / c.uri, glb); !w) return w.error();
    }
    for (const BoxMesh& b : leaves) {
        Box3 w;
        w.extend(b.min + o.origin);
        w.extend(b.max + o.origin);
        out.leafWorldBoxes.push_back(w);
        out.worldBounds.extend(w);
    }
    return out;
}

} // namespace citylod::test
