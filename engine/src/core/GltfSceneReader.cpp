// glTF 2.0 -> Scene. tinygltf parses the JSON and GLB container; everything it hands back is validated here
// before a single byte of a buffer is read (tinygltf itself does not range-check accessors).

#include "citylod/core/GltfSceneReader.h"

#include "GltfDraco.h"
#include "GltfMeshopt.h"

#include "citylod/core/FileIo.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>

namespace citylod {
namespace {

namespace fs = std::filesystem;

struct ImageLoadContext {
    bool loadImages = true;
};

// Decodes images ourselves (stb via citylod::decodeImage) so that a bad image never fails the model.
bool loadImageTolerant(tinygltf::Image* image, const int imageIndex, std::string* /*err*/, std::string* warn,
                       int /*reqWidth*/, int /*reqHeight*/, const unsigned char* bytes, int size, void* user) {
    const auto* ctx = static_cast<const ImageLoadContext*>(user);
    if (!ctx->loadImages) return true;
    auto decoded = decodeImage(std::span(bytes, std::size_t(std::max(size, 0))), "image " + std::to_string(imageIndex), 4);
    if (!decoded) {
        if (warn) *warn += decoded.error().message + "\n";
        return true;  // keep going: this texture will draw flat
    }
    image->width = decoded->width;
    image->height = decoded->height;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image = std::move(decoded->pixels);
    return true;
}

int componentCountOf(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
    }
}

int componentSizeOf(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

double readComponent(const std::uint8_t* p, int componentType, bool normalized) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        std::int8_t v; std::memcpy(&v, p, 1);
        return normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        std::uint8_t v; std::memcpy(&v, p, 1);
        return normalized ? double(v) / 255.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t v; std::memcpy(&v, p, 2);
        return normalized ? std::max(double(v) / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v; std::memcpy(&v, p, 2);
        return normalized ? double(v) / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v; std::memcpy(&v, p, 4);
        return normalized ? double(v) / 4294967295.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v; std::memcpy(&v, p, 4);
        return double(v);
    }
    default: return 0.0;
    }
}

class Reader {
public:
    Reader(const tinygltf::Model& model, std::string name) : model_(model), name_(std::move(name)) {}

    // A checked view of one bufferView's bytes.
    Result<std::span<const std::uint8_t>> bufferViewBytes(int viewIndex, const std::string& user) const {
        if (viewIndex < 0 || std::size_t(viewIndex) >= model_.bufferViews.size())
            return fail(user + ": bufferView " + std::to_string(viewIndex) + " does not exist");
        const auto& view = model_.bufferViews[std::size_t(viewIndex)];
        if (view.buffer < 0 || std::size_t(view.buffer) >= model_.buffers.size())
            return fail("bufferView " + std::to_string(viewIndex) + ": buffer " + std::to_string(view.buffer) +
                        " does not exist");
        const auto& data = model_.buffers[std::size_t(view.buffer)].data;
        if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
            return fail("bufferView " + std::to_string(viewIndex) + ": bytes " + std::to_string(view.byteOffset) +
                        ".." + std::to_string(view.byteOffset + view.byteLength) + " exceed buffer " +
                        std::to_string(view.buffer) + " (" + std::to_string(data.size()) + " bytes" +
                        (data.empty() ? ", not loaded" : "") + ")");
        return std::span<const std::uint8_t>(data.data() + view.byteOffset, view.byteLength);
    }

    // Reads an accessor into doubles, `components` per element (after checking the type matches).
    Result<std::vector<double>> readAccessor(int accessorIndex, int expectComponents, const std::string& user) const {
        const std::string where = "accessor " + std::to_string(accessorIndex);
        if (accessorIndex < 0 || std::size_t(accessorIndex) >= model_.accessors.size())
            return fail(user + ": " + where + " does not exist");
        const auto& acc = model_.accessors[std::size_t(accessorIndex)];
        const int components = componentCountOf(acc.type);
        const int componentSize = componentSizeOf(acc.componentType);
        if (components == 0 || componentSize == 0) return fail(where + ": unknown type or componentType");
        if (expectComponents && components != expectComponents)
            return fail(where + " (" + user + "): has " + std::to_string(components) + " components, expected " +
                        std::to_string(expectComponents));
        const std::size_t count = acc.count;
        if (count == 0) return fail(where + ": count is 0");
        if (count > (std::size_t(1) << 31)) return fail(where + ": count " + std::to_string(count) + " is too large");
        const std::size_t elementSize = std::size_t(components) * std::size_t(componentSize);
        std::vector<double> out(count * std::size_t(components), 0.0);

        if (acc.bufferView >= 0) {
            auto bytes = bufferViewBytes(acc.bufferView, where);
            if (!bytes) return bytes.error();
            const auto& view = model_.bufferViews[std::size_t(acc.bufferView)];
            const std::size_t stride = view.byteStride ? view.byteStride : elementSize;
            if (stride < elementSize) return fail(where + ": byteStride " + std::to_string(stride) + " < element size");
            const std::size_t last = acc.byteOffset + (count - 1) * stride + elementSize;
            if (acc.byteOffset > bytes->size() || last > bytes->size())
                return fail(where + ": elements 0.." + std::to_string(count) + " need " + std::to_string(last) +
                            " bytes but bufferView " + std::to_string(acc.bufferView) + " has " +
                            std::to_string(bytes->size()));
            for (std::size_t i = 0; i < count; ++i) {
                const std::uint8_t* e = bytes->data() + acc.byteOffset + i * stride;
                for (int c = 0; c < components; ++c)
                    out[i * components + c] = readComponent(e + c * componentSize, acc.componentType, acc.normalized);
            }
        }
        if (acc.sparse.isSparse) {
            auto r = applySparse(acc, components, out, where);
            if (!r) return r.error();
        }
        for (double v : out)
            if (!std::isfinite(v)) return fail(where + ": contains a non-finite value");
        return out;
    }

    Result<std::vector<std::uint32_t>> readIndices(int accessorIndex, std::size_t vertexCount,
                                                   const std::string& user) const {
        auto values = readAccessor(accessorIndex, 1, user);
        if (!values) return values.error();
        const int ct = model_.accessors[std::size_t(accessorIndex)].componentType;
        if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            return fail("accessor " + std::to_string(accessorIndex) + " (" + user + "): indices must be unsigned integers");
        std::vector<std::uint32_t> out(values->size());
        for (std::size_t i = 0; i < out.size(); ++i) {
            const double v = (*values)[i];
            if (v >= double(vertexCount))
                return fail("accessor " + std::to_string(accessorIndex) + " (" + user + "): index " +
                            std::to_string(std::uint64_t(v)) + " at position " + std::to_string(i) +
                            " is out of range (" + std::to_string(vertexCount) + " vertices)");
            out[i] = std::uint32_t(v);
        }
        return out;
    }

    Error fail(const std::string& what) const { return makeError(ErrorCode::InvalidInput, name_ + ": " + what); }

private:
    Result<void> applySparse(const tinygltf::Accessor& acc, int components, std::vector<double>& out,
                             const std::string& where) const {
        const auto& sp = acc.sparse;
        if (sp.count <= 0 || std::size_t(sp.count) > acc.count) return fail(where + ": bad sparse count");
        const std::size_t n = std::size_t(sp.count);
        auto idxBytes = bufferViewBytes(sp.indices.bufferView, where + " sparse indices");
        if (!idxBytes) return idxBytes.error();
        auto valBytes = bufferViewBytes(sp.values.bufferView, where + " sparse values");
        if (!valBytes) return valBytes.error();
        const int idxSize = componentSizeOf(sp.indices.componentType);
        const std::size_t valSize = std::size_t(components) * std::size_t(componentSizeOf(acc.componentType));
        if (idxSize == 0 || std::size_t(sp.indices.byteOffset) + n * std::size_t(idxSize) > idxBytes->size() ||
            std::size_t(sp.values.byteOffset) + n * valSize > valBytes->size())
            return fail(where + ": sparse data exceeds its bufferView");
        for (std::size_t i = 0; i < n; ++i) {
            const double target = readComponent(idxBytes->data() + sp.indices.byteOffset + i * std::size_t(idxSize),
                                                sp.indices.componentType, false);
            if (target >= double(acc.count)) return fail(where + ": sparse index out of range");
            const std::uint8_t* v = valBytes->data() + sp.values.byteOffset + i * valSize;
            for (int c = 0; c < components; ++c)
                out[std::size_t(target) * components + c] =
                    readComponent(v + c * componentSizeOf(acc.componentType), acc.componentType, acc.normalized);
        }
        return {};
    }

    const tinygltf::Model& model_;
    std::string name_;
};

glm::dmat4 localMatrix(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());
    glm::dmat4 m(1.0);
    if (node.translation.size() == 3) m = glm::translate(m, glm::make_vec3(node.translation.data()));
    if (node.rotation.size() == 4) {
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (node.scale.size() == 3) m = glm::scale(m, glm::make_vec3(node.scale.data()));
    return m;
}

// glTF y-up -> citylod z-up: (x, y, z) -> (x, -z, y).
const glm::dmat4 kYUpToZUp(1, 0, 0, 0,  0, 0, 1, 0,  0, -1, 0, 0,  0, 0, 0, 1);

// Expands strips and fans into lists; returns an empty vector for non-triangle modes.
std::vector<std::uint32_t> toTriangleList(const std::vector<std::uint32_t>& idx, int mode) {
    std::vector<std::uint32_t> out;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        out.assign(idx.begin(), idx.begin() + std::ptrdiff_t(idx.size() / 3 * 3));
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 2; i < idx.size(); ++i) {
            if (i % 2 == 0) out.insert(out.end(), {idx[i - 2], idx[i - 1], idx[i]});
            else out.insert(out.end(), {idx[i - 1], idx[i - 2], idx[i]});
        }
    } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        for (std::size_t i = 2; i < idx.size(); ++i) out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
    }
    return out;
}

class SceneBuilder {
public:
    SceneBuilder(const tinygltf::Model& model, const std::string& name) : model_(model), reader_(model, name) {}

    Result<Scene> build() {
        convertMaterialsAndTextures();

        std::vector<int> roots;
        if (model_.defaultScene >= 0 && std::size_t(model_.defaultScene) < model_.scenes.size())
            roots = model_.scenes[std::size_t(model_.defaultScene)].nodes;
        else if (!model_.scenes.empty())
            roots = model_.scenes[0].nodes;
        else
            for (std::size_t i = 0; i < model_.nodes.size(); ++i) roots.push_back(int(i));

        std::vector<int> onPath(model_.nodes.size(), 0);
        for (int root : roots) {
            auto r = visit(root, kYUpToZUp, onPath, 0);
            if (!r) return r.error();
        }
        if (scene_.primitives.empty() && !model_.meshes.empty() && roots.empty()) {
            scene_.warnings.push_back("no scene nodes reference the meshes; nothing to draw");
        }
        scene_.recomputeBounds();
        return std::move(scene_);
    }

private:
    void convertMaterialsAndTextures() {
        for (std::size_t i = 0; i < model_.images.size(); ++i) {
            const auto& img = model_.images[i];
            Texture tex;
            tex.name = img.uri.empty() ? "image " + std::to_string(i) : img.uri;
            if (!img.image.empty() && img.width > 0 && img.height > 0 && img.component == 4 &&
                img.image.size() == std::size_t(img.width) * std::size_t(img.height) * 4u) {
                tex.image.width = img.width;
                tex.image.height = img.height;
                tex.image.channels = 4;
                tex.image.pixels = img.image;
            }
            scene_.textures.push_back(std::move(tex));
        }
        for (const auto& m : model_.materials) {
            SceneMaterial mat;
            mat.name = m.name;
            const auto& f = m.pbrMetallicRoughness.baseColorFactor;
            if (f.size() == 4) mat.baseColor = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
            mat.doubleSided = m.doubleSided;
            const int texIndex = m.pbrMetallicRoughness.baseColorTexture.index;
            if (texIndex >= 0 && std::size_t(texIndex) < model_.textures.size()) {
                const int source = model_.textures[std::size_t(texIndex)].source;
                if (source >= 0 && std::size_t(source) < scene_.textures.size()) {
                    if (scene_.textures[std::size_t(source)].image.empty())
                        warnOnce("texture '" + scene_.textures[std::size_t(source)].name +
                                 "' could not be loaded; material '" + m.name + "' is drawn in its flat colour");
                    else
                        mat.texture = source;
                }
            }
            scene_.materials.push_back(std::move(mat));
        }
    }

    void warnOnce(const std::string& text) {
        for (const auto& w : scene_.warnings)
            if (w == text) return;
        scene_.warnings.push_back(text);
    }

    Result<void> visit(int nodeIndex, const glm::dmat4& parent, std::vector<int>& onPath, int depth) {
        if (nodeIndex < 0 || std::size_t(nodeIndex) >= model_.nodes.size())
            return reader_.fail("node " + std::to_string(nodeIndex) + " does not exist");
        if (onPath[std::size_t(nodeIndex)] || depth > 256)
            return reader_.fail("node " + std::to_string(nodeIndex) + ": node hierarchy has a cycle");
        onPath[std::size_t(nodeIndex)] = 1;
        const auto& node = model_.nodes[std::size_t(nodeIndex)];
        const glm::dmat4 world = parent * localMatrix(node);
        if (node.mesh >= 0) {
            if (std::size_t(node.mesh) >= model_.meshes.size())
                return reader_.fail("node " + std::to_string(nodeIndex) + ": mesh " + std::to_string(node.mesh) +
                                    " does not exist");
            const auto& mesh = model_.meshes[std::size_t(node.mesh)];
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
                const std::size_t before = scene_.primitives.size();
                auto r = addPrimitive(mesh.primitives[p], world,
                                      "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p));
                if (!r) return r;
                if (scene_.primitives.size() > before) {
                    scene_.primitives.back().sourceNode = nodeIndex;
                    scene_.primitives.back().sourceMesh = node.mesh;
                }
            }
        }
        for (int child : node.children) {
            auto r = visit(child, world, onPath, depth + 1);
            if (!r) return r;
        }
        onPath[std::size_t(nodeIndex)] = 0;
        return {};
    }

    Result<void> addPrimitive(const tinygltf::Primitive& prim, const glm::dmat4& world, const std::string& where) {
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1) {
            warnOnce(where + ": points and lines are not drawn");
            return {};
        }
        const int mode = prim.mode == -1 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        auto posIt = prim.attributes.find("POSITION");
        if (posIt == prim.attributes.end()) return reader_.fail(where + ": has no POSITION attribute");
        auto pos = reader_.readAccessor(posIt->second, 3, where + " POSITION");
        if (!pos) return pos.error();
        const std::size_t vertexCount = pos->size() / 3;

        std::vector<double> normals, uvs;
        if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
            auto n = reader_.readAccessor(it->second, 3, where + " NORMAL");
            if (!n) return n.error();
            if (n->size() != pos->size()) return reader_.fail(where + ": NORMAL count differs from POSITION count");
            normals = std::move(*n);
        }
        if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) {
            auto t = reader_.readAccessor(it->second, 2, where + " TEXCOORD_0");
            if (!t) return t.error();
            if (t->size() / 2 != vertexCount) return reader_.fail(where + ": TEXCOORD_0 count differs from POSITION count");
            uvs = std::move(*t);
        }
        // citylod's own per-vertex attributes (scalar floats holding small integers): the surface class
        // and the feature id; cross-section caps colour by the first. Out-of-range values are refused.
        std::vector<std::uint8_t> semantics;
        std::vector<std::uint32_t> featureIds;
        if (auto it = prim.attributes.find("_SEMANTIC"); it != prim.attributes.end()) {
            auto a = reader_.readAccessor(it->second, 1, where + " _SEMANTIC");
            if (!a) return a.error();
            if (a->size() != vertexCount) return reader_.fail(where + ": _SEMANTIC count differs from POSITION count");
            semantics.resize(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i) {
                const double c = (*a)[i];
                if (!(c >= 0.0 && c < 256.0)) return reader_.fail(where + ": _SEMANTIC value out of range");
                semantics[i] = std::uint8_t(c);
            }
        }
        if (auto it = prim.attributes.find("_FEATURE_ID_0"); it != prim.attributes.end()) {
            auto a = reader_.readAccessor(it->second, 1, where + " _FEATURE_ID_0");
            if (!a) return a.error();
            if (a->size() != vertexCount) return reader_.fail(where + ": _FEATURE_ID_0 count differs from POSITION count");
            featureIds.resize(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i) {
                const double f = (*a)[i];
                if (!(f >= 0.0 && f < 4294967296.0)) return reader_.fail(where + ": _FEATURE_ID_0 value out of range");
                featureIds[i] = std::uint32_t(f);
            }
        }
        std::vector<std::uint32_t> indices;
        if (prim.indices >= 0) {
            auto idx = reader_.readIndices(prim.indices, vertexCount, where + " indices");
            if (!idx) return idx.error();
            indices = std::move(*idx);
        } else {
            indices.resize(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i) indices[i] = std::uint32_t(i);
        }
        indices = toTriangleList(indices, mode);
        if (indices.empty()) {
            warnOnce(where + ": has no complete triangle");
            return {};
        }

        MeshPrimitive out;
        if (prim.material >= 0) {
            if (std::size_t(prim.material) >= model_.materials.size())
                return reader_.fail(where + ": material " + std::to_string(prim.material) + " does not exist");
            out.material = prim.material;
        }
        std::vector<glm::dvec3> worldPos(vertexCount);
        Box3 box;
        for (std::size_t i = 0; i < vertexCount; ++i) {
            worldPos[i] = glm::dvec3(world * glm::dvec4((*pos)[3 * i], (*pos)[3 * i + 1], (*pos)[3 * i + 2], 1.0));
            box.extend(worldPos[i]);
        }
        out.origin = box.center();
        out.positions.resize(vertexCount);
        for (std::size_t i = 0; i < vertexCount; ++i) out.positions[i] = glm::vec3(worldPos[i] - out.origin);
        if (!uvs.empty()) {
            out.uvs.resize(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i) out.uvs[i] = glm::vec2(float(uvs[2 * i]), float(uvs[2 * i + 1]));
        }
        out.indices = std::move(indices);
        out.semantics = std::move(semantics);
        out.featureIds = std::move(featureIds);
        // A mirroring transform flips the winding; keep front faces counter-clockwise.
        if (glm::determinant(glm::dmat3(world)) < 0.0)
            for (std::size_t t = 0; t + 2 < out.indices.size(); t += 3) std::swap(out.indices[t + 1], out.indices[t + 2]);
        if (!normals.empty()) {
            const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(world)));
            out.normals.resize(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i) {
                glm::dvec3 n = normalMatrix * glm::dvec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
                const double len = glm::length(n);
                out.normals[i] = len > 0.0 ? glm::vec3(n / len) : glm::vec3(0, 0, 1);
            }
        } else {
            computeFlatNormals(out);
        }
        out.bounds = box;
        scene_.primitives.push_back(std::move(out));
        return {};
    }

    const tinygltf::Model& model_;
    Reader reader_;
    Scene scene_;
};

// Compressed geometry would make tinygltf fail with a confusing accessor error; look at
// extensionsRequired first so the user learns what is really missing. `json` is the glTF JSON text.
// Meshopt (EXT_/KHR_meshopt_compression) is decoded (GltfMeshopt.cpp), Draco via citylod_draco.
Result<void> checkRequiredExtensions(std::string_view json, const std::string& name) {
    const auto doc = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) return {};  // tinygltf reports the syntax error with context
    const auto it = doc.find("extensionsRequired");
    if (it == doc.end() || !it->is_array()) return {};
    for (const auto& e : *it) {
        if (!e.is_string()) continue;
        const std::string ext = e.get<std::string>();
        if (ext == "KHR_draco_mesh_compression" && !gltf::dracoAvailable())
            return makeError(ErrorCode::Unsupported,
                             name + ": requires extension " + ext + ", which citylod does not decode");
    }
    return {};
}

Result<Scene> parseWith(std::span<const std::uint8_t> bytes, const std::string& name, const fs::path& baseDir,
                        const GltfReadOptions& options) {
    if (bytes.size() < 4) return makeError(ErrorCode::InvalidInput, name + ": file is too short to be glTF");
    // Meshopt fallback buffers and Draco accessors hold no data; stub them so tinygltf loads the rest.
    const auto stubbed = gltf::stubDataTinygltfRefuses(bytes, std::memcmp(bytes.data(), "glTF", 4) == 0);
    if (stubbed) bytes = *stubbed;
    tinygltf::TinyGLTF loader;
    ImageLoadContext ctx{options.loadImages};
    loader.SetImageLoader(loadImageTolerant, &ctx);
    tinygltf::Model model;
    std::string err, warn;
    const bool isGlb = std::memcmp(bytes.data(), "glTF", 4) == 0;
    bool parsed = false;
    if (isGlb) {
        if (bytes.size() < 20) return makeError(ErrorCode::InvalidInput, name + ": GLB header is truncated");
        std::uint32_t declared = 0;
        std::memcpy(&declared, bytes.data() + 8, 4);
        if (declared > bytes.size())
            return makeError(ErrorCode::InvalidInput, name + ": GLB is truncated: header says " +
                                                          std::to_string(declared) + " bytes, file has " +
                                                          std::to_string(bytes.size()));
        std::uint32_t jsonLength = 0, jsonType = 0;
        std::memcpy(&jsonLength, bytes.data() + 12, 4);
        std::memcpy(&jsonType, bytes.data() + 16, 4);
        if (jsonType == 0x4E4F534Au && jsonLength <= bytes.size() - 20) {
            auto ext = checkRequiredExtensions(
                std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, jsonLength), name);
            if (!ext) return ext.error();
        }
        parsed = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()),
                                             baseDir.string());
    } else {
        // Anything that is not GLB must be glTF JSON: its first non-space byte is '{'.
        std::size_t i = 0;
        if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) i = 3;
        while (i < bytes.size() && std::isspace(bytes[i])) ++i;
        if (i >= bytes.size() || bytes[i] != '{')
            return makeError(ErrorCode::InvalidInput, name + ": not a glTF file (neither GLB magic nor JSON)");
        auto ext = checkRequiredExtensions(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), name);
        if (!ext) return ext.error();
        parsed = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                            unsigned(bytes.size()), baseDir.string());
    }
    if (!parsed) {
        std::string reason = err.empty() ? "tinygltf could not parse it" : err;
        while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
        for (char& c : reason)
            if (c == '\n') c = ';';
        return makeError(ErrorCode::InvalidInput, name + ": " + reason);
    }
    if (auto decoded = gltf::decodeMeshoptBufferViews(model, name); !decoded) return decoded.error();
    if (auto decoded = gltf::decodeDracoPrimitives(model, name); !decoded) return decoded.error();
    auto scene = SceneBuilder(model, name).build();
    if (scene && !warn.empty()) {
        std::istringstream lines(warn);
        for (std::string line; std::getline(lines, line);)
            if (!line.empty()) scene->warnings.push_back(line);
    }
    return scene;
}

} // namespace

Result<Scene> readGltfSceneFromMemory(std::span<const std::uint8_t> bytes, const std::string& name,
                                      const fs::path& baseDir, const GltfReadOptions& options) {
    return parseWith(bytes, name, baseDir, options);
}

Result<Scene> readGltfScene(const fs::path& path, const GltfReadOptions& options) {
    auto bytes = readFileBytes(path);
    if (!bytes) return bytes.error();
    return parseWith(*bytes, path.string(), path.parent_path(), options);
}

} // namespace citylod
