// KHR_draco_mesh_compression: the citylod_draco codec (DracoCodec.h) on its own, and Draco GLBs through
// the glTF reader compared with the same mesh uncompressed. The Draco streams are written by libdraco's
// encoder through the same isolated library; the Khronos CesiumMilkTruck (a Draco file written by another
// tool) is read in test_gltf_reader.cpp. In the unit suite so that tools/run's ASan+UBSan pass runs it.
#include "citylod/core/GltfSceneReader.h"

#ifdef CITYLOD_HAVE_DRACO
#include "core/DracoCodec.h"
#endif

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

using namespace citylod;

#ifdef CITYLOD_HAVE_DRACO
namespace {

// An 11 x 11 vertex grid (200 triangles) with relief, per-vertex normals that vary (so a normal mixed up
// between vertices shows) and UVs spanning [0, 1].
struct TestMesh {
    std::vector<float> positions, normals, texcoords;
    std::vector<std::uint32_t> indices;
    std::size_t vertices() const { return positions.size() / 3; }
};

TestMesh grid() {
    TestMesh m;
    for (int y = 0; y <= 10; ++y)
        for (int x = 0; x <= 10; ++x) {
            m.positions.insert(m.positions.end(), {float(x), float((x * y) % 7) * 0.25f, float(-y)});
            const float nx = 0.3f * std::sin(float(x)), nz = 0.3f * std::cos(float(y));
            const float len = std::sqrt(nx * nx + 1.0f + nz * nz);
            m.normals.insert(m.normals.end(), {nx / len, 1.0f / len, nz / len});
            m.texcoords.insert(m.texcoords.end(), {float(x) / 10.0f, float(y) / 10.0f});
        }
    for (std::uint32_t y = 0; y < 10; ++y)
        for (std::uint32_t x = 0; x < 10; ++x) {
            const std::uint32_t a = y * 11 + x, b = a + 1, c = a + 11, d = a + 12;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

// One triangle corner: position, normal, uv.
struct Corner {
    float p[3], n[3], uv[2];
};
using Triangle = std::array<Corner, 3>;

std::vector<Triangle> triangles(const float* pos, const float* nrm, const float* uv, const std::uint32_t* idx,
                                std::size_t count) {
    std::vector<Triangle> out;
    for (std::size_t t = 0; t + 2 < count; t += 3) {
        Triangle tri{};
        for (int k = 0; k < 3; ++k) {
            const std::size_t v = idx[t + std::size_t(k)];
            std::memcpy(tri[std::size_t(k)].p, pos + 3 * v, 12);
            std::memcpy(tri[std::size_t(k)].n, nrm + 3 * v, 12);
            std::memcpy(tri[std::size_t(k)].uv, uv + 2 * v, 8);
        }
        out.push_back(tri);
    }
    return out;
}

bool near(const float* a, const float* b, int n, float tolerance) {
    for (int i = 0; i < n; ++i)
        if (std::abs(a[i] - b[i]) > tolerance) return false;
    return true;
}

// Draco reorders vertices and triangles (edgebreaker), so triangles are compared as sets: every decoded
// triangle must match a distinct original triangle corner by corner in the same cyclic order (winding
// kept), positions, normals and UVs each within its tolerance.
void expectSameTriangles(const std::vector<Triangle>& expected, const std::vector<Triangle>& actual,
                         float posTol, float normalTol, float uvTol) {
    ASSERT_EQ(actual.size(), expected.size());
    std::vector<bool> used(expected.size(), false);
    int unmatched = 0;
    for (const Triangle& a : actual) {
        bool found = false;
        for (std::size_t e = 0; e < expected.size() && !found; ++e) {
            if (used[e]) continue;
            for (int r = 0; r < 3 && !found; ++r) {
                bool all = true;
                for (int k = 0; k < 3 && all; ++k) {
                    const Corner& x = a[std::size_t(k)];
                    const Corner& y = expected[e][std::size_t((k + r) % 3)];
                    all = near(x.p, y.p, 3, posTol) && near(x.n, y.n, 3, normalTol) &&
                          near(x.uv, y.uv, 2, uvTol);
                }
                if (all) found = used[e] = true;
            }
        }
        if (!found) ++unmatched;
    }
    EXPECT_EQ(unmatched, 0) << "decoded triangles without an original within tolerance";
}

// Tolerances for the quantization below, with a factor 2 for rounding at both ends: positions 16 bits
// over the 10 m extent (0.15 mm), UVs 14 bits over [0, 1] (6e-5), normals 12 bits octahedral (about 1e-3).
constexpr float kPosTol = 2 * 10.0f / 65536, kUvTol = 2.0f / 16384, kNormalTol = 4e-3f;

dracocodec::EncodedMesh encode(const TestMesh& m) {
    dracocodec::MeshToEncode in{m.positions, m.normals, m.texcoords, m.indices, 16, 12, 14};
    dracocodec::EncodedMesh out;
    std::string error;
    EXPECT_TRUE(dracocodec::encodeMesh(in, out, error)) << error;
    return out;
}

// GLB container: JSON chunk (space-padded) and BIN chunk (4-byte aligned).
std::vector<std::uint8_t> assembleGlb(const nlohmann::json& j, std::vector<std::uint8_t> bin) {
    std::string text = j.dump();
    while (text.size() % 4)
        text.push_back(' ');
    bin.resize((bin.size() + 3) / 4 * 4, 0);
    std::vector<std::uint8_t> out(12 + 8 + text.size() + 8 + bin.size());
    const std::uint32_t header[5] = {2, std::uint32_t(out.size()), std::uint32_t(text.size()), 0x4E4F534Au,
                                     0};
    std::memcpy(out.data(), "glTF", 4);
    std::memcpy(out.data() + 4, header, 16);
    std::memcpy(out.data() + 20, text.data(), text.size());
    const std::uint32_t binHeader[2] = {std::uint32_t(bin.size()), 0x004E4942u};
    std::memcpy(out.data() + 20 + text.size(), binHeader, 8);
    if (!bin.empty()) std::memcpy(out.data() + 28 + text.size(), bin.data(), bin.size());
    return out;
}

// The mesh as a GLB: plain (four bufferViews), or its Draco stream in a KHR_draco_mesh_compression
// primitive whose accessors have no bufferView, as the extension specifies. `dracoIds` overrides the
// attribute ids written into the extension (POSITION, NORMAL, TEXCOORD_0) to make broken files.
std::vector<std::uint8_t> makeGlb(const TestMesh& m, const dracocodec::EncodedMesh* draco,
                                  std::size_t streamBytes = 0, std::array<int, 3> dracoIds = {-1, -1, -1}) {
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    std::vector<float> lo(3, 1e30f), hi(3, -1e30f); // POSITION min/max are required
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], m.positions[i]);
        hi[i % 3] = std::max(hi[i % 3], m.positions[i]);
    }
    const std::size_t n = m.vertices();
    j["accessors"] = {{{"componentType", 5126}, {"count", n}, {"type", "VEC3"}, {"min", lo}, {"max", hi}},
                      {{"componentType", 5126}, {"count", n}, {"type", "VEC3"}},
                      {{"componentType", 5126}, {"count", n}, {"type", "VEC2"}},
                      {{"componentType", 5125}, {"count", m.indices.size()}, {"type", "SCALAR"}}};
    nlohmann::json prim = {{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
                           {"indices", 3}};
    std::vector<std::uint8_t> bin;
    if (!draco) {
        const std::size_t sizes[4] = {m.positions.size() * 4, m.normals.size() * 4, m.texcoords.size() * 4,
                                      m.indices.size() * 4};
        const void* data[4] = {m.positions.data(), m.normals.data(), m.texcoords.data(), m.indices.data()};
        j["bufferViews"] = nlohmann::json::array();
        for (int i = 0; i < 4; ++i) {
            j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", sizes[i]}});
            j["accessors"][std::size_t(i)]["bufferView"] = i;
            const std::size_t at = bin.size();
            bin.resize(at + sizes[i]);
            std::memcpy(bin.data() + at, data[i], sizes[i]);
        }
    } else {
        bin = draco->bytes;
        const int ids[3] = {dracoIds[0] >= 0 ? dracoIds[0] : draco->positionId,
                            dracoIds[1] >= 0 ? dracoIds[1] : draco->normalId,
                            dracoIds[2] >= 0 ? dracoIds[2] : draco->texcoordId};
        j["bufferViews"] = {
            {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", streamBytes ? streamBytes : bin.size()}}};
        prim["extensions"] = {
            {"KHR_draco_mesh_compression",
             {{"bufferView", 0},
              {"attributes", {{"POSITION", ids[0]}, {"NORMAL", ids[1]}, {"TEXCOORD_0", ids[2]}}}}}};
        j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
        j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    }
    j["buffers"] = {{{"byteLength", (bin.size() + 3) / 4 * 4}}};
    j["meshes"] = {{{"primitives", {prim}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    return assembleGlb(j, bin);
}

std::vector<Triangle> sceneTriangles(const Scene& s) {
    std::vector<Triangle> out;
    for (const MeshPrimitive& p : s.primitives) {
        std::vector<float> pos, nrm, uv;
        for (const glm::vec3& v : p.positions) {
            const glm::dvec3 a = p.origin + glm::dvec3(v);
            pos.insert(pos.end(), {float(a.x), float(a.y), float(a.z)});
        }
        for (const glm::vec3& v : p.normals)
            nrm.insert(nrm.end(), {v.x, v.y, v.z});
        for (const glm::vec2& v : p.uvs)
            uv.insert(uv.end(), {v.x, v.y});
        EXPECT_EQ(nrm.size(), pos.size());
        EXPECT_EQ(uv.size() / 2, pos.size() / 3);
        if (nrm.size() != pos.size() || uv.size() / 2 != pos.size() / 3) return {};
        auto t = triangles(pos.data(), nrm.data(), uv.data(), p.indices.data(), p.indices.size());
        out.insert(out.end(), t.begin(), t.end());
    }
    return out;
}

} // namespace

TEST(DracoCodec, RoundTripKeepsEveryTriangleWithinTheQuantization) {
    const TestMesh m = grid();
    const dracocodec::EncodedMesh enc = encode(m);
    ASSERT_FALSE(enc.bytes.empty());
    // 121 vertices x 8 floats = 3.9 kB raw; a Draco stream of this grid is a few hundred bytes.
    EXPECT_LT(enc.bytes.size(), m.positions.size() * 4);
    const dracocodec::AttributeRequest req[3] = {{std::uint32_t(enc.positionId), dracocodec::kFloat, 3},
                                                 {std::uint32_t(enc.normalId), dracocodec::kFloat, 3},
                                                 {std::uint32_t(enc.texcoordId), dracocodec::kFloat, 2}};
    dracocodec::DecodedMesh dec;
    dracocodec::DecodeFailure failure;
    ASSERT_TRUE(dracocodec::decodeMesh(enc.bytes, req, dec, failure)) << failure.reason;
    ASSERT_EQ(dec.attributes.size(), 3u);
    ASSERT_EQ(dec.attributes[0].size(), std::size_t(dec.pointCount) * 12);
    ASSERT_EQ(dec.attributes[1].size(), std::size_t(dec.pointCount) * 12);
    ASSERT_EQ(dec.attributes[2].size(), std::size_t(dec.pointCount) * 8);
    for (std::uint32_t i : dec.indices)
        ASSERT_LT(i, dec.pointCount);
    std::vector<float> pos(dec.pointCount * 3), nrm(dec.pointCount * 3), uv(dec.pointCount * 2);
    std::memcpy(pos.data(), dec.attributes[0].data(), dec.attributes[0].size());
    std::memcpy(nrm.data(), dec.attributes[1].data(), dec.attributes[1].size());
    std::memcpy(uv.data(), dec.attributes[2].data(), dec.attributes[2].size());
    expectSameTriangles(triangles(m.positions.data(), m.normals.data(), m.texcoords.data(), m.indices.data(),
                                  m.indices.size()),
                        triangles(pos.data(), nrm.data(), uv.data(), dec.indices.data(), dec.indices.size()),
                        kPosTol, kNormalTol, kUvTol);
}

TEST(DracoCodec, BadStreamsAndRequestsAreNamedNotCrashed) {
    const TestMesh m = grid();
    const dracocodec::EncodedMesh enc = encode(m);
    dracocodec::DecodedMesh dec;
    dracocodec::DecodeFailure f;
    const auto decode = [&](std::span<const std::uint8_t> bytes,
                            std::vector<dracocodec::AttributeRequest> req) {
        f = {};
        return dracocodec::decodeMesh(bytes, req, dec, f);
    };
    const std::uint32_t pos = std::uint32_t(enc.positionId);
    // The stream as a whole: request -1.
    for (std::size_t cut : {std::size_t(0), std::size_t(3), enc.bytes.size() / 2}) {
        EXPECT_FALSE(decode(std::span(enc.bytes).first(cut), {{pos, dracocodec::kFloat, 3}})) << cut;
        EXPECT_EQ(f.request, -1);
        EXPECT_NE(f.reason.find("Draco cannot decode the stream"), std::string::npos) << f.reason;
    }
    std::vector<std::uint8_t> garbage(enc.bytes.size(), 0x5a);
    EXPECT_FALSE(decode(garbage, {}));
    // One request at fault: its index. The stream has ids for POSITION, NORMAL, TEX_COORD only.
    EXPECT_FALSE(decode(enc.bytes, {{pos, dracocodec::kFloat, 3}, {99, dracocodec::kFloat, 3}}));
    EXPECT_EQ(f.request, 1);
    EXPECT_EQ(f.reason, "attribute 99 is not in the stream");
    EXPECT_FALSE(decode(enc.bytes, {{pos, dracocodec::kFloat, 4}})); // positions have 3 components
    EXPECT_EQ(f.request, 0);
    EXPECT_NE(f.reason.find("4 components"), std::string::npos) << f.reason;
    EXPECT_FALSE(decode(enc.bytes, {{pos, 5124, 3}})); // INT is not a glTF attribute type
    EXPECT_NE(f.reason.find("unsupported componentType 5124"), std::string::npos) << f.reason;
    // Inconsistent input to the encoder is refused with the reason.
    std::vector<std::uint32_t> badIndices = m.indices;
    badIndices[5] = 121;
    dracocodec::EncodedMesh out;
    std::string error;
    EXPECT_FALSE(dracocodec::encodeMesh({m.positions, m.normals, m.texcoords, badIndices}, out, error));
    EXPECT_EQ(error, "index 5 is 121, there are 121 vertices");
    EXPECT_FALSE(
        dracocodec::encodeMesh({m.positions, std::span(m.normals).first(9), {}, m.indices}, out, error));
    EXPECT_EQ(error, "normals: expected 3 floats per vertex");
}

TEST(GltfDraco, CompressedGlbReadsLikeThePlainGlb) {
    // The same mesh as a plain GLB and as a KHR_draco_mesh_compression GLB: the reader gives the same
    // triangles (after the same y-up -> z-up turn), with normals and UVs, within the quantization.
    const TestMesh m = grid();
    const dracocodec::EncodedMesh enc = encode(m);
    auto plain = readGltfSceneFromMemory(makeGlb(m, nullptr), "plain.glb", {});
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    auto draco = readGltfSceneFromMemory(makeGlb(m, &enc), "draco.glb", {});
    ASSERT_TRUE(draco.ok()) << draco.error().message;
    EXPECT_EQ(draco->triangleCount(), 200u);
    EXPECT_TRUE(draco->warnings.empty());
    expectSameTriangles(sceneTriangles(*plain), sceneTriangles(*draco), kPosTol, kNormalTol, kUvTol);
}

TEST(GltfDraco, BrokenDracoPrimitivesNameFileMeshAndAttribute) {
    const TestMesh m = grid();
    const dracocodec::EncodedMesh enc = encode(m);
    // A stream cut to a third: the decoder's error, prefixed with the file, mesh and primitive.
    auto cut = readGltfSceneFromMemory(makeGlb(m, &enc, enc.bytes.size() / 3), "cut.glb", {});
    ASSERT_FALSE(cut.ok());
    EXPECT_EQ(cut.error().code, ErrorCode::InvalidInput);
    EXPECT_EQ(cut.error().message.rfind(
                  "cut.glb: mesh 0 primitive 0 KHR_draco_mesh_compression: Draco cannot decode", 0),
              0u)
        << cut.error().message;
    // NORMAL mapped to an id the stream does not have: the semantic is named.
    auto wrongId = readGltfSceneFromMemory(makeGlb(m, &enc, 0, {-1, 42, -1}), "id.glb", {});
    ASSERT_FALSE(wrongId.ok());
    EXPECT_EQ(
        wrongId.error().message,
        "id.glb: mesh 0 primitive 0 KHR_draco_mesh_compression: NORMAL: attribute 42 is not in the stream");
}

#else
TEST(GltfDraco, RefusedWithTheExtensionNameWithoutLibdraco) {
    // Built with -DCITYLOD_USE_DRACO=OFF: the message says which extension is missing.
    const std::string json = R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_draco_mesh_compression"],
                                 "extensionsRequired":["KHR_draco_mesh_compression"]})";
    auto r = readGltfSceneFromMemory(
        std::span(reinterpret_cast<const std::uint8_t*>(json.data()), json.size()), "d.gltf", {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("requires extension KHR_draco_mesh_compression"), std::string::npos);
}
#endif
