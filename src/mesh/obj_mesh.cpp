// Mesh building (obj_parts.h): tinyobjloader's triangulated shapes become the
// indexed Mesh. A vertex is one (position, texcoord, normal source) triple;
// normals come from the file where it has them, else from area-weighted
// face normals summed per smoothing group, else from the face itself.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include "src/mesh/obj_parts.h"

namespace shadediff::obj {
namespace {

// A triangle is degenerate (zero-area) when |e1 x e2| <= kDegenerateSine *
// |e1| |e2|, computed in double from the float positions: this catches exactly
// collinear corners despite rounding in the cross product.
constexpr double kDegenerateSine = 1e-12;

// Normal of a vertex that touches only degenerate triangles.
constexpr glm::vec3 kFallbackNormal{0.0f, 1.0f, 0.0f};

struct Corner {
    std::uint32_t position;
    std::int32_t texcoord;  // -1: none
    std::int32_t normal;    // -1: none
};

enum class NormalSource : std::uint32_t { File, Smooth, Facet };

// One output vertex: position, texcoord and where its normal comes from.
struct VertexKey {
    std::uint32_t position;
    std::int32_t texcoord;
    NormalSource source;
    std::uint32_t id;  // File: normal index; Smooth: group; Facet: triangle index
    bool operator==(const VertexKey&) const = default;
};

struct VertexKeyHash {
    std::size_t operator()(const VertexKey& k) const {
        std::uint64_t h = k.position;
        h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint32_t>(k.texcoord);
        h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint32_t>(k.source);
        h = h * 0x9E3779B97F4A7C15ull + k.id;
        return static_cast<std::size_t>(h ^ (h >> 29));
    }
};

std::uint64_t smoothKey(std::uint32_t position, std::uint32_t group) {
    return (static_cast<std::uint64_t>(position) << 32) | group;
}

[[noreturn]] void internal(const std::string& path, const std::string& what) {
    throwBadInput(SourceLocation{path, 0, 0}, "tinyobjloader returned " + what);
}

// Builds one ObjMesh; each step is one method, called in order by build().
class MeshBuilder {
public:
    MeshBuilder(const std::string& path, const tinyobj::attrib_t& attrib, ObjMesh& out)
        : path_(path), attrib_(attrib), out_(out) {}

    void build(const std::vector<tinyobj::shape_t>& shapes, bool smoothByDefault,
               std::size_t materialCount) {
        checkAttributes();
        for (const tinyobj::shape_t& shape : shapes)
            collectTriangles(shape.mesh, smoothByDefault, materialCount);
        computeFaceNormals();
        normaliseFileNormals();
        emitVertices();
        warn();
    }

private:
    void checkAttributes() {
        if (attrib_.vertices.size() % 3 || attrib_.normals.size() % 3 ||
            attrib_.texcoords.size() % 2)
            internal(path_, "attribute arrays of odd length");
        nv_ = attrib_.vertices.size() / 3;
        nn_ = attrib_.normals.size() / 3;
        nt_ = attrib_.texcoords.size() / 2;
        for (float x : attrib_.vertices)
            if (!std::isfinite(x)) internal(path_, "a non-finite vertex position");
        for (float x : attrib_.normals)
            if (!std::isfinite(x)) internal(path_, "a non-finite normal");
        for (float x : attrib_.texcoords)
            if (!std::isfinite(x)) internal(path_, "a non-finite texture coordinate");
    }

    Corner checkedCorner(const tinyobj::index_t& i) const {
        if (i.vertex_index < 0 || static_cast<std::size_t>(i.vertex_index) >= nv_)
            internal(path_, "vertex index " + std::to_string(i.vertex_index) + " out of range");
        if (i.normal_index < -1 ||
            (i.normal_index >= 0 && static_cast<std::size_t>(i.normal_index) >= nn_))
            internal(path_, "normal index " + std::to_string(i.normal_index) + " out of range");
        if (i.texcoord_index < -1 ||
            (i.texcoord_index >= 0 && static_cast<std::size_t>(i.texcoord_index) >= nt_))
            internal(path_, "texcoord index " + std::to_string(i.texcoord_index) + " out of range");
        return {static_cast<std::uint32_t>(i.vertex_index), i.texcoord_index, i.normal_index};
    }

    void collectTriangles(const tinyobj::mesh_t& m, bool smoothByDefault,
                          std::size_t materialCount) {
        const std::size_t faces = m.num_face_vertices.size();
        if (m.indices.size() != 3 * faces || m.material_ids.size() != faces ||
            m.smoothing_group_ids.size() != faces)
            internal(path_, "inconsistent face arrays");
        for (std::size_t f = 0; f < faces; ++f) {
            if (m.num_face_vertices[f] != 3) internal(path_, "a non-triangle after triangulation");
            std::array<Corner, 3> tri;
            for (std::size_t k = 0; k < 3; ++k) {
                tri[k] = checkedCorner(m.indices[3 * f + k]);
                hasTexcoords_ |= tri[k].texcoord >= 0;
            }
            const int material = m.material_ids[f];
            if (material < -1 ||
                (material >= 0 && static_cast<std::size_t>(material) >= materialCount))
                internal(path_, "material id " + std::to_string(material) + " out of range");
            triangles_.push_back(tri);
            groups_.push_back(smoothByDefault ? 1u : m.smoothing_group_ids[f]);
            out_.mesh.materials.push_back(material < 0 ? kNoMaterial
                                                       : static_cast<std::uint32_t>(material));
        }
    }

    glm::vec3 position(std::uint32_t i) const {
        return glm::vec3(attrib_.vertices[3 * i], attrib_.vertices[3 * i + 1],
                         attrib_.vertices[3 * i + 2]);
    }

    // Face normals: the unnormalised edge cross product, |c| = twice the area,
    // summed per (position, smoothing group); and at each position the unit
    // normal of its largest face, the fallback for a zero smooth sum.
    void computeFaceNormals() {
        faceCross_.resize(triangles_.size());
        degenerate_.resize(triangles_.size());
        largestNormal_.resize(nv_);
        largestArea_.assign(nv_, 0.0);
        for (std::size_t t = 0; t < triangles_.size(); ++t) {
            const auto& tri = triangles_[t];
            glm::dvec3 p0 = position(tri[0].position), p1 = position(tri[1].position),
                       p2 = position(tri[2].position);
            glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
            glm::dvec3 c = glm::cross(e1, e2);
            double len = glm::length(c);
            bool bad =
                !std::isfinite(len) || !(len > kDegenerateSine * glm::length(e1) * glm::length(e2));
            degenerate_[t] = bad;
            faceCross_[t] = c;
            if (bad) {
                ++out_.degenerateTriangles;
                continue;
            }
            for (const Corner& corner : tri) {
                if (groups_[t] != 0) smoothSum_[smoothKey(corner.position, groups_[t])] += c;
                if (len > largestArea_[corner.position]) {
                    largestArea_[corner.position] = len;
                    largestNormal_[corner.position] = c / len;
                }
            }
        }
    }

    // File normals, normalised; zero-length ones are not usable.
    void normaliseFileNormals() {
        fileNormals_.resize(nn_);
        fileNormalOk_.resize(nn_);
        for (std::size_t i = 0; i < nn_; ++i) {
            glm::dvec3 n(attrib_.normals[3 * i], attrib_.normals[3 * i + 1],
                         attrib_.normals[3 * i + 2]);
            double len = glm::length(n);
            fileNormalOk_[i] = len > 0.0;
            if (fileNormalOk_[i]) fileNormals_[i] = glm::vec3(n / len);
        }
    }

    glm::vec3 fallback(std::uint32_t p) {
        if (largestArea_[p] > 0.0) return glm::vec3(largestNormal_[p]);
        ++isolated_;
        return kFallbackNormal;
    }

    // Where the normal of corner `c` of triangle `t` comes from.
    VertexKey keyOf(const Corner& c, std::size_t t) {
        VertexKey key{c.position, hasTexcoords_ ? c.texcoord : -1, NormalSource::Facet,
                      static_cast<std::uint32_t>(t)};
        const bool fileNormal = c.normal >= 0 && fileNormalOk_[static_cast<std::size_t>(c.normal)];
        if (c.normal >= 0 && !fileNormal) ++zeroFileNormals_;
        if (fileNormal) {
            key.source = NormalSource::File;
            key.id = static_cast<std::uint32_t>(c.normal);
        } else if (groups_[t] != 0) {
            key.source = NormalSource::Smooth;
            key.id = groups_[t];
        }
        return key;
    }

    glm::vec3 normalOf(const VertexKey& key, const Corner& c, std::size_t t) {
        if (key.source == NormalSource::File) return fileNormals_[std::size_t(c.normal)];
        if (key.source == NormalSource::Smooth) {
            glm::dvec3 sum = smoothSum_[smoothKey(c.position, key.id)];
            double len = glm::length(sum);
            return len > 0.0 ? glm::vec3(sum / len) : fallback(c.position);
        }
        return degenerate_[t] ? fallback(c.position)
                              : glm::vec3(faceCross_[t] / glm::length(faceCross_[t]));
    }

    // One vertex per distinct key, in order of first use.
    void emitVertices() {
        Mesh& mesh = out_.mesh;
        std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> vertexIds;
        vertexIds.reserve(nv_ * 2);
        mesh.triangles.reserve(triangles_.size());
        for (std::size_t t = 0; t < triangles_.size(); ++t) {
            glm::uvec3 ids;
            for (int k = 0; k < 3; ++k) {
                const Corner& c = triangles_[t][static_cast<std::size_t>(k)];
                const VertexKey key = keyOf(c, t);
                auto [it, inserted] =
                    vertexIds.emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
                if (inserted) {
                    mesh.normals.push_back(normalOf(key, c, t));
                    mesh.positions.push_back(position(c.position));
                    if (hasTexcoords_) {
                        const std::size_t i = static_cast<std::size_t>(c.texcoord);
                        mesh.texcoords.push_back(
                            c.texcoord >= 0
                                ? glm::vec2(attrib_.texcoords[2 * i], attrib_.texcoords[2 * i + 1])
                                : glm::vec2(0.0f));
                    }
                }
                ids[k] = it->second;
            }
            mesh.triangles.push_back(ids);
        }
    }

    void warn() {
        auto add = [&](const std::string& text) {
            out_.warnings.push_back(formatDiagnostic(SourceLocation{path_, 0, 0}, text));
        };
        if (out_.degenerateTriangles)
            add(std::to_string(out_.degenerateTriangles) +
                " degenerate (zero-area) triangles ignored for normals");
        if (zeroFileNormals_)
            add(std::to_string(zeroFileNormals_) +
                " face corners have zero-length file normals; computed normals used instead");
        if (isolated_)
            add(std::to_string(isolated_) +
                " vertices touch only degenerate triangles; their normal is (0, 1, 0)");
    }

    const std::string& path_;
    const tinyobj::attrib_t& attrib_;
    ObjMesh& out_;
    std::size_t nv_ = 0, nn_ = 0, nt_ = 0;  // positions, normals, texcoords in the file

    std::vector<std::array<Corner, 3>> triangles_;
    std::vector<std::uint32_t> groups_;  // per triangle: smoothing group, 0 = faceted
    bool hasTexcoords_ = false;

    std::vector<glm::dvec3> faceCross_;                        // per triangle
    std::vector<bool> degenerate_;                             // per triangle
    std::unordered_map<std::uint64_t, glm::dvec3> smoothSum_;  // (position, group) -> sum
    std::vector<glm::dvec3> largestNormal_;                    // per position
    std::vector<double> largestArea_;                          // per position

    std::vector<glm::vec3> fileNormals_;
    std::vector<bool> fileNormalOk_;

    std::size_t zeroFileNormals_ = 0, isolated_ = 0;
};

}  // namespace

void buildMesh(const std::string& path, const tinyobj::attrib_t& attrib,
               const std::vector<tinyobj::shape_t>& shapes, bool smoothByDefault,
               std::size_t materialCount, ObjMesh& out) {
    MeshBuilder(path, attrib, out).build(shapes, smoothByDefault, materialCount);
}

}  // namespace shadediff::obj
