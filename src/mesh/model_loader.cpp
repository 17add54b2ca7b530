#include "src/mesh/model_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <unordered_map>

#include <assimp/MemoryIOWrapper.h>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <glm/glm.hpp>

#include "src/mesh/model_scan.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff {
namespace {

// A triangle is degenerate (zero-area) when |e1 x e2| <= kDegenerateSine *
// |e1| |e2|, computed in double from the float positions (the OBJ loader's rule).
constexpr double kDegenerateSine = 1e-12;

// Normal of a vertex that touches only degenerate triangles.
constexpr glm::vec3 kFallbackNormal{0.0f, 1.0f, 0.0f};

// assimp reads through this: only the files the scan checked, from memory.
class ScannedFiles : public Assimp::IOSystem {
public:
    explicit ScannedFiles(const std::map<std::string, std::string>& files) : files_(files) {}
    bool Exists(const char* path) const override { return files_.count(path) > 0; }
    char getOsSeparator() const override { return '/'; }
    Assimp::IOStream* Open(const char* path, const char* mode) override {
        if (mode && std::strpbrk(mode, "wa+")) return nullptr;
        auto it = files_.find(path);
        if (it == files_.end()) return nullptr;
        return new Assimp::MemoryIOStream(reinterpret_cast<const std::uint8_t*>(it->second.data()),
                                          it->second.size(), false);
    }
    void Close(Assimp::IOStream* stream) override { delete stream; }

private:
    const std::map<std::string, std::string>& files_;
};

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

glm::dmat4 toGlm(const aiMatrix4x4& m) {
    // assimp is row-major with column vectors (a4 = x translation); glm is column-major.
    return glm::transpose(glm::dmat4(m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2,
                                     m.c3, m.c4, m.d1, m.d2, m.d3, m.d4));
}

// One vertex of the output mesh.
struct VertexKey {
    std::uint32_t weld;    // equal positions share a weld id (per assimp mesh instance)
    std::uint32_t source;  // the assimp vertex, when its file normal is used; else ~0
    float u, v;
    bool operator==(const VertexKey& o) const {
        return weld == o.weld && source == o.source && std::memcmp(&u, &o.u, 4) == 0 &&
               std::memcmp(&v, &o.v, 4) == 0;
    }
};
struct VertexKeyHash {
    std::size_t operator()(const VertexKey& k) const {
        std::uint32_t u, v;
        std::memcpy(&u, &k.u, 4);
        std::memcpy(&v, &k.v, 4);
        std::uint64_t h = k.weld;
        h = h * 0x9E3779B97F4A7C15ull + k.source;
        h = h * 0x9E3779B97F4A7C15ull + u;
        h = h * 0x9E3779B97F4A7C15ull + v;
        return std::size_t(h ^ (h >> 29));
    }
};

struct PositionHash {
    std::size_t operator()(const glm::vec3& p) const {
        std::uint32_t b[3];
        std::memcpy(b, &p, sizeof b);
        std::uint64_t h = b[0];
        h = h * 0x9E3779B97F4A7C15ull + b[1];
        h = h * 0x9E3779B97F4A7C15ull + b[2];
        return std::size_t(h ^ (h >> 29));
    }
};
// Bitwise equality (so -0 and 0 differ, as the hash has it; NaN never gets here).
struct PositionEqual {
    bool operator()(const glm::vec3& a, const glm::vec3& b) const {
        return std::memcmp(&a, &b, sizeof a) == 0;
    }
};

class MeshBuilder {
public:
    MeshBuilder(const std::string& path, const aiScene& scene, bool ignoreFileNormals,
                const std::vector<std::uint32_t>& materialOf, Model& out)
        : path_(path),
          scene_(scene),
          ignoreFileNormals_(ignoreFileNormals),
          materialOf_(materialOf),
          out_(out) {}

    void build() {
        if (scene_.mRootNode) visit(*scene_.mRootNode, glm::dmat4(1.0), 0);
        // One warning for the normals, however many of their causes the
        // file has: a degenerate triangle's corners are often the vertices
        // without a normal too.
        std::string normals;
        auto add = [&normals](std::size_t count, const std::string& text) {
            if (count) normals += (normals.empty() ? "" : "; ") + std::to_string(count) + text;
        };
        add(out_.degenerateTriangles, " degenerate (zero-area) triangles ignored for normals");
        add(zeroFileNormals_,
            " vertices have zero-length file normals, computed normals used instead");
        add(isolated_, " vertices touch only degenerate triangles, their normal is (0, 1, 0)");
        if (!normals.empty()) warn(normals);
        if (skippedFaces_ > shortFacesNamed_)
            warn(std::to_string(skippedFaces_ - shortFacesNamed_) +
                 " point and line primitives ignored");
    }

    // Faces with fewer than 3 vertices a scan has already warned about.
    std::size_t shortFacesNamed_ = 0;

private:
    [[noreturn]] void internal(const std::string& what) const {
        throwBadInput(SourceLocation{path_, 0, 0}, "assimp returned " + what);
    }
    void warn(const std::string& text) {
        out_.warnings.push_back(formatDiagnostic(SourceLocation{path_, 0, 0}, text));
    }

    void visit(const aiNode& node, const glm::dmat4& parent, int depth) {
        if (depth > 1024) internal("a node hierarchy deeper than 1024");
        const glm::dmat4 worldFromMesh = parent * toGlm(node.mTransformation);
        for (unsigned i = 0; i < node.mNumMeshes; ++i) {
            if (node.mMeshes[i] >= scene_.mNumMeshes) internal("a node naming a missing mesh");
            append(*scene_.mMeshes[node.mMeshes[i]], worldFromMesh);
        }
        for (unsigned i = 0; i < node.mNumChildren; ++i)
            if (node.mChildren[i]) visit(*node.mChildren[i], worldFromMesh, depth + 1);
    }

    void append(const aiMesh& m, const glm::dmat4& worldFromMesh) {
        const std::size_t n = m.mNumVertices;
        if (n > 0 && !m.mVertices) internal("a mesh without positions");
        std::vector<glm::vec3> positions(n);
        for (std::size_t i = 0; i < n; ++i) {
            const aiVector3D& p = m.mVertices[i];
            const glm::dvec4 w = worldFromMesh * glm::dvec4(p.x, p.y, p.z, 1.0);
            positions[i] = glm::vec3(w);
            if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y) ||
                !std::isfinite(positions[i].z))
                throwBadInput(
                    SourceLocation{path_, 0, 0},
                    "vertex " + std::to_string(i) + " of mesh \"" + m.mName.C_Str() +
                        "\" is not finite after its node transforms: " +
                        scan::formatVector(positions[i].x, positions[i].y, positions[i].z));
        }
        // A mirroring transform turns counter-clockwise into clockwise: swap
        // two corners so front faces stay counter-clockwise (as glTF says).
        const bool mirrored = glm::determinant(glm::dmat3(worldFromMesh)) < 0.0;
        const glm::dmat3 normalFromMesh = glm::transpose(glm::inverse(glm::dmat3(worldFromMesh)));

        std::vector<glm::uvec3> triangles;
        triangles.reserve(m.mNumFaces);
        for (unsigned f = 0; f < m.mNumFaces; ++f) {
            const aiFace& face = m.mFaces[f];
            if (face.mNumIndices < 3 || !face.mIndices) {
                ++skippedFaces_;
                continue;
            }
            for (unsigned k = 0; k < face.mNumIndices; ++k)
                if (face.mIndices[k] >= n) internal("a face index out of range");
            // Polygons (PLY) as fans from their first corner: exact for the
            // convex ones exporters write. Not assimp's Triangulate step: it
            // aborts on an assertion for faces without indices (fuzz_model).
            for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
                glm::uvec3 t(face.mIndices[0], face.mIndices[k], face.mIndices[k + 1]);
                if (mirrored) std::swap(t[1], t[2]);
                triangles.push_back(t);
            }
        }

        // Weld equal positions, then sum area-weighted face normals per weld.
        std::unordered_map<glm::vec3, std::uint32_t, PositionHash, PositionEqual> welds;
        std::vector<std::uint32_t> weldOf(n);
        for (std::size_t i = 0; i < n; ++i)
            weldOf[i] = welds.emplace(positions[i], std::uint32_t(welds.size())).first->second;
        std::vector<glm::dvec3> sum(welds.size(), glm::dvec3(0.0));
        std::vector<glm::dvec3> largest(welds.size(), glm::dvec3(0.0));
        std::vector<double> largestArea(welds.size(), 0.0);
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            const glm::dvec3 p0 = positions[triangles[t][0]], p1 = positions[triangles[t][1]],
                             p2 = positions[triangles[t][2]];
            const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, c = glm::cross(e1, e2);
            const double len = glm::length(c);
            if (!std::isfinite(len) ||
                !(len > kDegenerateSine * glm::length(e1) * glm::length(e2))) {
                ++out_.degenerateTriangles;
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t w = weldOf[triangles[t][k]];
                sum[w] += c;
                if (len > largestArea[w]) {
                    largestArea[w] = len;
                    largest[w] = c / len;
                }
            }
        }
        auto computed = [&](std::uint32_t w) {
            const double len = glm::length(sum[w]);
            if (len > 0.0) return glm::vec3(sum[w] / len);
            if (largestArea[w] > 0.0) return glm::vec3(largest[w]);
            ++isolated_;
            return kFallbackNormal;
        };

        const bool fileNormals = m.mNormals && !ignoreFileNormals_;
        const aiVector3D* uv = m.mTextureCoords[0];
        if (uv) hasTexcoords_ = true;
        if (hasTexcoords_ && out_.mesh.texcoords.size() < out_.mesh.positions.size())
            out_.mesh.texcoords.resize(out_.mesh.positions.size(), glm::vec2(0.0f));
        const std::uint32_t material =
            m.mMaterialIndex < materialOf_.size() ? materialOf_[m.mMaterialIndex] : kNoMaterial;

        Mesh& mesh = out_.mesh;
        std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> ids;
        ids.reserve(n);
        for (const glm::uvec3& t : triangles) {
            glm::uvec3 out;
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t i = t[k];
                glm::vec3 normal(0.0f);
                bool useFile = false;
                if (fileNormals) {
                    const aiVector3D& fn = m.mNormals[i];
                    const glm::dvec3 wn = normalFromMesh * glm::dvec3(fn.x, fn.y, fn.z);
                    const double len = glm::length(wn);
                    useFile = len > 0.0 && std::isfinite(len);
                    if (useFile) normal = glm::vec3(wn / len);
                }
                const VertexKey key{weldOf[i], useFile ? i : ~0u, uv ? uv[i].x : 0.0f,
                                    uv ? uv[i].y : 0.0f};
                auto [it, inserted] = ids.emplace(key, std::uint32_t(mesh.positions.size()));
                if (inserted) {
                    if (fileNormals && !useFile) ++zeroFileNormals_;
                    mesh.positions.push_back(positions[i]);
                    mesh.normals.push_back(useFile ? normal : computed(weldOf[i]));
                    if (hasTexcoords_) mesh.texcoords.push_back(glm::vec2(key.u, key.v));
                }
                out[k] = it->second;
            }
            mesh.triangles.push_back(out);
            mesh.materials.push_back(material);
        }
    }

    const std::string& path_;
    const aiScene& scene_;
    bool ignoreFileNormals_;
    const std::vector<std::uint32_t>& materialOf_;
    Model& out_;
    bool hasTexcoords_ = false;
    std::size_t zeroFileNormals_ = 0, isolated_ = 0, skippedFaces_ = 0;
};

// The file's own materials (glTF's, the first `fileMaterials` of assimp's);
// assimp's stand-in for "no material" and every PLY/STL material are not the
// file's and map to kNoMaterial.
std::vector<std::uint32_t> readMaterials(const std::string& path, ModelFormat format,
                                         std::size_t fileMaterials, const aiScene& scene,
                                         Model& out) {
    std::vector<std::uint32_t> materialOf(scene.mNumMaterials, kNoMaterial);
    if (format != ModelFormat::Gltf) return materialOf;
    std::size_t embedded = 0, masked = 0;
    for (unsigned i = 0; i < scene.mNumMaterials && i < fileMaterials; ++i) {
        const aiMaterial& am = *scene.mMaterials[i];
        aiString name;
        am.Get(AI_MATKEY_NAME, name);
        aiColor4D base(1.0f, 1.0f, 1.0f, 1.0f);
        am.Get(AI_MATKEY_BASE_COLOR, base);
        float metallic = 1.0f, roughness = 1.0f;  // glTF's defaults
        am.Get(AI_MATKEY_METALLIC_FACTOR, metallic);
        am.Get(AI_MATKEY_ROUGHNESS_FACTOR, roughness);
        aiString alphaMode;
        am.Get("$mat.gltf.alphaMode", 0, 0, alphaMode);
        const std::string mode = alphaMode.C_Str();
        if (mode == "MASK") ++masked;
        Material m = gltfMaterial(name.length ? name.C_Str() : "material#" + std::to_string(i),
                                  glm::vec4(base.r, base.g, base.b, base.a), metallic, roughness,
                                  mode == "BLEND");
        m.where = SourceLocation{path, 0, 0};
        aiString texture;
        if (am.GetTexture(aiTextureType_BASE_COLOR, 0, &texture) == AI_SUCCESS ||
            am.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
            const std::string uri = texture.C_Str();
            if (!uri.empty() && uri[0] == '*') {
                ++embedded;
            } else if (!uri.empty()) {
                const std::string file = resolveRelative(path, uri);
                if (fileExists(file))
                    m.mapKd = file;
                else
                    out.warnings.push_back(formatDiagnostic(
                        SourceLocation{path, 0, 0}, "cannot read texture " + file +
                                                        " (base colour of \"" + m.name +
                                                        "\"); the material is used without it"));
            }
        }
        materialOf[i] = std::uint32_t(out.materials.size());
        out.materials.push_back(std::move(m));
    }
    if (embedded)
        out.warnings.push_back(formatDiagnostic(
            SourceLocation{path, 0, 0}, std::to_string(embedded) +
                                            " materials have embedded textures, which are not used "
                                            "(textures from files beside the model are)"));
    if (masked)
        out.warnings.push_back(formatDiagnostic(
            SourceLocation{path, 0, 0},
            std::to_string(masked) + " materials use alphaMode MASK; rendered opaque"));
    return materialOf;
}

Model loadWithAssimp(const std::string& path, ModelFormat format,
                     const std::function<void(std::size_t)>& checkSize) {
    std::string bytes = readFile(path);
    ModelScan scan = format == ModelFormat::Ply   ? scanPly(path, std::move(bytes))
                     : format == ModelFormat::Stl ? scanStl(path, std::move(bytes))
                                                  : scanGltf(path, std::move(bytes));
    const std::size_t elements = std::max(scan.triangles, scan.vertices);
    if (elements > kMaxModelElements)
        throwBadInput(SourceLocation{path, 0, 0},
                      std::to_string(scan.triangles) + " triangles and " +
                          std::to_string(scan.vertices) + " vertices: more than the " +
                          std::to_string(kMaxModelElements) + " a model may have");
    if (checkSize) checkSize(elements);

    Model out;
    out.format = format;
    out.warnings = std::move(scan.warnings);
    Assimp::Importer importer;
    importer.SetIOHandler(new ScannedFiles(scan.files));  // the importer owns it
    const aiScene* scene = nullptr;
    try {
        scene = importer.ReadFile(path, 0);  // no post-processing: MeshBuilder does it
    } catch (const std::exception& e) {
        throwBadInput(SourceLocation{path, 0, 0}, std::string("assimp: ") + e.what());
    }
    if (!scene)
        throwBadInput(SourceLocation{path, 0, 0},
                      std::string("assimp: ") + importer.GetErrorString());
    if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
        throwBadInput(SourceLocation{path, 0, 0}, "assimp read an incomplete scene");
    const std::vector<std::uint32_t> materialOf =
        readMaterials(path, format, scan.materials, *scene, out);
    MeshBuilder builder(path, *scene, scan.ignoreFileNormals, materialOf, out);
    builder.shortFacesNamed_ = scan.shortFaces;
    builder.build();
    return out;
}

}  // namespace

const char* toString(ModelFormat format) {
    switch (format) {
        case ModelFormat::Obj:
            return "OBJ";
        case ModelFormat::Ply:
            return "PLY";
        case ModelFormat::Stl:
            return "STL";
        case ModelFormat::Gltf:
            return "glTF";
    }
    return "?";
}

std::optional<ModelFormat> modelFormatOf(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".obj") return ModelFormat::Obj;
    if (ext == ".ply") return ModelFormat::Ply;
    if (ext == ".stl") return ModelFormat::Stl;
    if (ext == ".gltf" || ext == ".glb") return ModelFormat::Gltf;
    return std::nullopt;
}

Material gltfMaterial(const std::string& name, glm::vec4 baseColor, float metallic, float roughness,
                      bool blend) {
    const glm::vec3 base = glm::clamp(glm::vec3(baseColor), 0.0f, 1.0f);
    const float m = std::clamp(std::isfinite(metallic) ? metallic : 1.0f, 0.0f, 1.0f);
    const float r = std::clamp(std::isfinite(roughness) ? roughness : 1.0f, 0.0f, 1.0f);
    Material out;
    out.name = name;
    out.kd = base * (1.0f - m);
    out.ka = out.kd;
    out.ks = glm::mix(glm::vec3(0.04f), base, m);
    const double alpha = std::max(double(r) * r, 1e-3);
    out.ns = float(std::clamp(2.0 / (alpha * alpha) - 2.0, 1.0, 4096.0));
    out.roughness = float(alpha);
    out.d = blend ? std::clamp(std::isfinite(baseColor.a) ? baseColor.a : 1.0f, 0.0f, 1.0f) : 1.0f;
    out.illum = 2;
    return out;
}

Model loadModel(const std::string& path, const std::function<void(std::size_t)>& checkSize) {
    const std::optional<ModelFormat> format = modelFormatOf(path);
    if (!format)
        throwBadInput(SourceLocation{path, 0, 0}, "not a model file: the extension \"" +
                                                      lowerExtension(path) + "\" is none of " +
                                                      kModelExtensions);
    if (*format == ModelFormat::Obj) {
        ObjMesh obj = loadObj(path, checkSize);
        Model out;
        out.format = ModelFormat::Obj;
        out.mesh = std::move(obj.mesh);
        out.materials = std::move(obj.materials);
        out.warnings = std::move(obj.warnings);
        out.degenerateTriangles = obj.degenerateTriangles;
        return out;
    }
    return loadWithAssimp(path, *format, checkSize);
}

}  // namespace shadediff
