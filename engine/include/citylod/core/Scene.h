#pragma once
// Scene: the renderer's CPU-side input. Triangle meshes in citylod's world frame (metres, x east, y north,
// z up), each primitive with positions stored as floats relative to a double-precision origin so that
// city-scale coordinates lose no precision (camera-relative rendering subtracts the eye in double).

#include "citylod/core/Bounds.h"
#include "citylod/core/Image.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace citylod {

struct SceneMaterial {
    std::string name;
    glm::vec4 baseColor{1.0f};  // linear multiplier of the texture (or the flat colour without one)
    int texture = -1;           // index into Scene::textures, -1 for none
    bool doubleSided = false;
};

struct Texture {
    std::string name;  // file name or "image N" for embedded images, for messages
    Image image;       // empty when the image could not be loaded: the material then draws flat
};

struct MeshPrimitive {
    glm::dvec3 origin{0.0};            // positions are relative to this point
    std::vector<glm::vec3> positions;  // metres, relative to origin
    std::vector<glm::vec3> normals;    // unit length, same size as positions
    std::vector<glm::vec2> uvs;        // empty or same size as positions; (0,0) is the image's top-left
    std::vector<std::uint32_t> indices;  // triangle list, every index < positions.size()
    int material = -1;                 // index into Scene::materials, -1 for the default material
    Box3 bounds;                       // absolute (origin already added)
    // Empty or same size as positions: the SemanticClass of the surface each vertex belongs to (glTF
    // attribute _SEMANTIC, written by citylod's tiles) and its feature id (_FEATURE_ID_0).
    std::vector<std::uint8_t> semantics;
    std::vector<std::uint32_t> featureIds;
    int sourceNode = -1;               // glTF node and mesh this primitive was instanced from (-1: none)
    int sourceMesh = -1;

    std::size_t triangleCount() const { return indices.size() / 3; }
};

struct Scene {
    std::vector<MeshPrimitive> primitives;
    std::vector<SceneMaterial> materials;
    std::vector<Texture> textures;
    Box3 bounds;
    std::vector<std::string> warnings;  // non-fatal problems met while building the scene

    std::size_t triangleCount() const;
    void recomputeBounds();
};

// Fills normals with flat per-face normals, duplicating vertices that are shared by faces of different
// orientation (the primitive is de-indexed; adequate for building-like meshes with sharp edges).
void computeFlatNormals(MeshPrimitive& primitive);

} // namespace citylod
