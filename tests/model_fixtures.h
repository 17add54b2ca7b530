// Model files the tests write themselves: one axis-aligned box in every
// format shadediff reads through assimp (PLY ASCII and binary, STL ASCII and
// binary, glTF with an embedded base64 buffer, GLB), so each loads to a known
// triangle count (12) and known bounds.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "tests/temp_dir.h"

namespace shadediff::fixtures {

namespace fs = std::filesystem;

struct TempDir : testing::TempDir {
    TempDir() : testing::TempDir("model-test") {}
};

// The box from `lo` to `hi`: corner i has x = hi.x when bit 0 of i is set
// (else lo.x), y by bit 1, z by bit 2. Six quads, counter-clockwise seen
// from outside.
struct Box {
    glm::vec3 lo{-1.0f, 0.5f, -2.0f};
    glm::vec3 hi{3.0f, 2.0f, 1.0f};

    glm::vec3 corner(int i) const {
        return {i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z};
    }
    static constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    // The 12 triangles (a, b, c), (a, c, d) of the quads.
    std::vector<glm::ivec3> triangles() const {
        std::vector<glm::ivec3> t;
        for (const auto& q : kQuads) {
            t.push_back({q[0], q[1], q[2]});
            t.push_back({q[0], q[2], q[3]});
        }
        return t;
    }
};

inline std::string num(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

template <typename T>
void append(std::string& out, T value, bool bigEndian = false) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof b);
    if (bigEndian)
        for (std::size_t i = 0; i < sizeof b / 2; ++i) std::swap(b[i], b[sizeof b - 1 - i]);
    out.append(b, sizeof b);
}

// ASCII PLY with the box's quads as faces.
inline std::string plyAscii(const Box& box = {}) {
    std::string s =
        "ply\nformat ascii 1.0\ncomment a box written by shadediff's tests\n"
        "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 p = box.corner(i);
        s += num(p.x) + " " + num(p.y) + " " + num(p.z) + "\n";
    }
    for (const auto& q : Box::kQuads)
        s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
             " " + std::to_string(q[3]) + "\n";
    return s;
}

inline std::string plyBinary(const Box& box = {}, bool bigEndian = false) {
    std::string s = std::string("ply\nformat ") +
                    (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 6\nproperty list uchar uint vertex_indices\n"
                    "end_header\n";
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 p = box.corner(i);
        append(s, p.x, bigEndian);
        append(s, p.y, bigEndian);
        append(s, p.z, bigEndian);
    }
    for (const auto& q : Box::kQuads) {
        append(s, std::uint8_t(4));
        for (int k : q) append(s, std::uint32_t(k), bigEndian);
    }
    return s;
}

inline std::string stlAscii(const Box& box = {}) {
    std::string s = "solid box\n";
    for (const glm::ivec3& t : box.triangles()) {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 p = box.corner(t[k]);
            s += "      vertex " + num(p.x) + " " + num(p.y) + " " + num(p.z) + "\n";
        }
        s += "    endloop\n  endfacet\n";
    }
    return s + "endsolid box\n";
}

inline std::string stlBinary(const Box& box = {}) {
    std::string s(80, ' ');
    s.replace(0, 20, "shadediff test box  ");
    const auto tris = box.triangles();
    append(s, std::uint32_t(tris.size()));
    for (const glm::ivec3& t : tris) {
        for (int k = 0; k < 3; ++k) append(s, 0.0f);  // facet normal: not used
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 p = box.corner(t[k]);
            append(s, p.x);
            append(s, p.y);
            append(s, p.z);
        }
        append(s, std::uint16_t(0));
    }
    return s;
}

inline std::string base64(const std::string& bytes) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                                std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                                std::uint8_t(bytes[i + 2]);
        for (int k = 3; k >= 0; --k) out += table[v >> (6 * k) & 63];
    }
    if (bytes.size() - i == 1) {
        const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
        out += std::string{table[v >> 18 & 63], table[v >> 12 & 63], '=', '='};
    } else if (bytes.size() - i == 2) {
        const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                                std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
        out += std::string{table[v >> 18 & 63], table[v >> 12 & 63], table[v >> 6 & 63], '='};
    }
    return out;
}

// How a glTF fixture differs from the plain box.
struct GltfOptions {
    std::string nodes = R"([{"mesh": 0}])";  // the "nodes" array
    bool normals = false;  // a NORMAL attribute: the corner's direction from the centre
    std::string material = R"({"name": "gold", "pbrMetallicRoughness": )"
                           R"({"baseColorFactor": [1, 0.8, 0.3, 1], "metallicFactor": 1, )"
                           R"("roughnessFactor": 0.5}})";  // empty: no material
    std::vector<int> indices;  // replaces the box's 36 indices when not empty
    float poison = 0.0f;       // added to corner 3's x (NaN makes a bad file)
    std::string extra;         // more top-level members, each followed by ", "
};

// The box's buffer: 36 uint16 indices (padded to 4), 8 float positions,
// optionally 8 float normals.
inline std::string gltfBuffer(const Box& box, const GltfOptions& o) {
    std::string b;
    std::vector<int> idx = o.indices;
    if (idx.empty())
        for (const glm::ivec3& t : box.triangles())
            for (int k = 0; k < 3; ++k) idx.push_back(t[k]);
    for (int i : idx) append(b, std::uint16_t(i));
    while (b.size() % 4) b += '\0';
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 p = box.corner(i);
        append(b, p.x + (i == 3 ? o.poison : 0.0f));
        append(b, p.y);
        append(b, p.z);
    }
    if (o.normals)
        for (int i = 0; i < 8; ++i) {
            const glm::vec3 n = glm::normalize(box.corner(i) - 0.5f * (box.lo + box.hi));
            append(b, n.x);
            append(b, n.y);
            append(b, n.z);
        }
    return b;
}

// The glTF JSON; `uri` is the buffer's "uri" (empty: none, for GLB).
inline std::string gltfJson(const Box& box, const GltfOptions& o, const std::string& uri,
                            std::size_t bufferLength) {
    const std::size_t indexCount = o.indices.empty() ? 36 : o.indices.size();
    const std::size_t indexBytes = (indexCount * 2 + 3) / 4 * 4;
    std::string attributes = R"({"POSITION": 1)";
    if (o.normals) attributes += R"(, "NORMAL": 2)";
    attributes += "}";
    std::string s = R"({"asset": {"version": "2.0", "generator": "shadediff tests"}, )";
    s += R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": )" + o.nodes + ", ";
    s += R"("meshes": [{"name": "box", "primitives": [{"attributes": )" + attributes +
         R"(, "indices": 0)" + (o.material.empty() ? "" : R"(, "material": 0)") + "}]}], ";
    if (!o.material.empty()) s += R"("materials": [)" + o.material + "], ";
    s += o.extra;
    s += R"("buffers": [{"byteLength": )" + std::to_string(bufferLength) +
         (uri.empty() ? "" : R"(, "uri": ")" + uri + "\"") + "}], ";
    s += R"("bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" +
         std::to_string(indexCount * 2) + "}, " + R"({"buffer": 0, "byteOffset": )" +
         std::to_string(indexBytes) + R"(, "byteLength": 96})";
    if (o.normals)
        s += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(indexBytes + 96) +
             R"(, "byteLength": 96})";
    s += "], ";
    s += R"("accessors": [{"bufferView": 0, "componentType": 5123, "count": )" +
         std::to_string(indexCount) + R"(, "type": "SCALAR"}, )";
    s += R"({"bufferView": 1, "componentType": 5126, "count": 8, "type": "VEC3", "min": [)" +
         num(box.lo.x) + ", " + num(box.lo.y) + ", " + num(box.lo.z) + R"(], "max": [)" +
         num(box.hi.x) + ", " + num(box.hi.y) + ", " + num(box.hi.z) + "]}";
    if (o.normals) s += R"(, {"bufferView": 2, "componentType": 5126, "count": 8, "type": "VEC3"})";
    return s + "]}\n";
}

// glTF with the buffer embedded as a base64 data: URI.
inline std::string gltfEmbedded(const Box& box = {}, const GltfOptions& o = {}) {
    const std::string buffer = gltfBuffer(box, o);
    return gltfJson(box, o, "data:application/octet-stream;base64," + base64(buffer),
                    buffer.size());
}

// GLB: header, JSON chunk (space padded), BIN chunk (zero padded).
inline std::string glb(const Box& box = {}, const GltfOptions& o = {}) {
    std::string buffer = gltfBuffer(box, o);
    std::string json = gltfJson(box, o, "", buffer.size());
    while (json.size() % 4) json += ' ';
    while (buffer.size() % 4) buffer += '\0';
    std::string s;
    append(s, std::uint32_t(0x46546C67));
    append(s, std::uint32_t(2));
    append(s, std::uint32_t(12 + 8 + json.size() + 8 + buffer.size()));
    append(s, std::uint32_t(json.size()));
    append(s, std::uint32_t(0x4E4F534A));
    s += json;
    append(s, std::uint32_t(buffer.size()));
    append(s, std::uint32_t(0x004E4942));
    return s + buffer;
}

}  // namespace shadediff::fixtures
