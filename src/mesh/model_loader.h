// Meshes from model files: OBJ (+ MTL) through tinyobjloader (obj_loader.h),
// PLY, STL and glTF 2.0 (.gltf, .glb) through assimp, all with the same rules
// (docs/scene-format.md, "Model files"):
// - non-finite positions or normals and out-of-range indices are
//   Error(BadInput) naming the file, and the element (and the line in text
//   formats) where the format has one;
// - zero-area triangles are kept but left out of normal averaging, counted
//   and warned about;
// - missing normals are computed from area-weighted face normals: OBJ by its
//   smoothing groups, the other formats (which have none) as one smooth group
//   over vertices at equal positions, as an OBJ without `s` statements. STL
//   facet normals are face normals by definition and are not used;
// - the file's materials where it has them (MTL; glTF metallic-roughness,
//   mapped as modelMaterial says), else none (the scene's default).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "src/mesh/obj_loader.h"
#include "src/scene/scene.h"

namespace shadediff {

enum class ModelFormat { Obj, Ply, Stl, Gltf };  // Gltf: .gltf and .glb
const char* toString(ModelFormat format);        // "OBJ", "PLY", "STL", "glTF"

// The model extensions, for messages and help texts.
inline constexpr const char* kModelExtensions = ".obj, .ply, .stl, .gltf, .glb";

// The format a path's extension names (any letter case), or nullopt.
std::optional<ModelFormat> modelFormatOf(const std::string& path);

// Most triangles, or vertices, one model may have (the same bound as a scene
// object's, kMaxObjectTriangles): about 3 GiB of mesh.
inline constexpr std::size_t kMaxModelElements = std::size_t(1) << 26;

struct Model {
    ModelFormat format = ModelFormat::Obj;
    Mesh mesh;  // object space (glTF: its nodes' transforms applied); Mesh::materials index
                // into `materials`, kNoMaterial where the file gives none
    std::vector<Material> materials;      // the file's, in file order
    std::vector<std::string> warnings;    // "FILE[:LINE]: text"
    std::size_t degenerateTriangles = 0;  // zero-area triangles left out of normal averaging
};

// `path`: a disk path or a "builtin:" path (files.h); the format comes from
// the extension (modelFormatOf; anything else is Error(BadInput) listing the
// extensions). `checkSize`, when given, is called before the mesh is built
// with the number of triangles (OBJ: from a scan of its faces) or, for the
// other formats, the larger of the triangles and the vertices that assimp will
// allocate (from a scan of the file), so a caller can refuse a model too
// large for memory by throwing.
Model loadModel(const std::string& path,
                const std::function<void(std::size_t elements)>& checkSize = {});

// The mapping from glTF 2.0 metallic-roughness to the lecture's material
// (docs/scene-format.md, "glTF materials"): base colour b, metallic m,
// perceptual roughness r, alpha a.
//   kd = b (1 - m), ka = kd, ks = 0.04 (1 - m) + b m (the Fresnel F0 of a
//   dielectric, or the metal's colour), ns = 2 / alpha^2 - 2 with alpha = r^2
//   (the Blinn-Phong exponent whose lobe matches a Beckmann distribution of
//   slope alpha), clamped to [1, 4096]; roughness = alpha, at least 0.001
//   (Cook-Torrance's Beckmann slope; MTL Pr's clamp); d = a for alphaMode
//   BLEND, else 1.
Material gltfMaterial(const std::string& name, glm::vec4 baseColor, float metallic, float roughness,
                      bool blend);

}  // namespace shadediff
