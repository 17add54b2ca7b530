// The glTF 2.0 scan (.gltf JSON and .glb containers): the container, the
// JSON, every buffer (data: URIs decoded, GLB's BIN chunk, files beside the
// model), every buffer view and accessor within its bounds, and for each mesh
// primitive: finite POSITION and NORMAL values, indices below the vertex
// count; nodes a forest (no cycles, no shared children, at most kMaxDepth
// deep) with finite transforms. Errors name the JSON pointer of the element
// (with its line in a .gltf file).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <optional>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/mesh/model_scan.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/json_locations.h"
#include "src/util/json_schema.h"
#include "src/util/limits.h"

namespace shadediff {
namespace {

using json = nlohmann::json;

// Deeper node hierarchies are refused: assimp walks them recursively.
constexpr int kMaxDepth = 256;

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::uint32_t readU32(const std::string& b, std::size_t at) {
    const auto* u = reinterpret_cast<const unsigned char*>(b.data() + at);
    return std::uint32_t(u[0]) | std::uint32_t(u[1]) << 8 | std::uint32_t(u[2]) << 16 |
           std::uint32_t(u[3]) << 24;
}

// Strict base64 (RFC 4648, '=' padding optional); nullopt on any other byte.
std::optional<std::string> decodeBase64(std::string_view s) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    while (!s.empty() && s.back() == '=') s.remove_suffix(1);
    if (s.size() % 4 == 1) return std::nullopt;
    std::string out;
    out.reserve(s.size() * 3 / 4);
    std::uint32_t bits = 0;
    int count = 0;
    for (char c : s) {
        const int v = value(c);
        if (v < 0) return std::nullopt;
        bits = bits << 6 | std::uint32_t(v);
        if (++count == 4) {
            out += char(bits >> 16);
            out += char(bits >> 8 & 0xFF);
            out += char(bits & 0xFF);
            bits = 0;
            count = 0;
        }
    }
    if (count == 2) out += char(bits >> 4);
    if (count == 3) {
        out += char(bits >> 10);
        out += char(bits >> 2 & 0xFF);
    }
    return out;
}

struct BufferView {
    std::size_t buffer = 0, offset = 0, length = 0, stride = 0;  // stride 0: tightly packed
};

struct Accessor {
    std::optional<std::size_t> view;
    std::size_t offset = 0, count = 0;
    int componentType = 0;  // GL enum: 5120 byte ... 5126 float
    int components = 1;     // SCALAR 1, VEC2 2, VEC3 3, VEC4 4, MAT2 4, MAT3 9, MAT4 16
    std::size_t componentSize = 1;
};

class GltfScanner {
public:
    GltfScanner(const std::string& path, std::string bytes)
        : path_(path), bytes_(std::move(bytes)) {}

    ModelScan run() {
        std::string_view text = bytes_;
        const bool glb = bytes_.size() >= 4 && readU32(bytes_, 0) == kGlbMagic;
        if (!glb && hasGlbExtension()) {
            // A .glb is binary: without the magic it is not one, whatever JSON
            // may follow (a .gltf's text is told apart by its extension too).
            if (bytes_.empty()) failFile("empty file: a GLB starts with the magic \"glTF\"");
            failFile("not a GLB file: it does not start with the magic \"glTF\" (its first " +
                     std::to_string(std::min<std::size_t>(bytes_.size(), 4)) + " bytes are " +
                     hexBytes(bytes_.substr(0, 4)) + ")");
        }
        if (glb) text = readContainer();
        parse(text, glb);
        if (!glb) where_.emplace(path_, bytes_);
        checkAsset();
        readBuffers();
        readViews();
        readAccessors();
        checkMeshes();
        checkNodes();
        out_.files.emplace(path_, std::move(bytes_));
        return std::move(out_);
    }

private:
    [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
        const SourceLocation at = where_ ? where_->value(pointer) : SourceLocation{path_, 0, 0};
        throwBadInput(at,
                      (pointer.empty() ? std::string("the top level") : pointer) + ": " + message);
    }
    [[noreturn]] void failFile(const std::string& message) const {
        throwBadInput(SourceLocation{path_, 0, 0}, message);
    }

    // GLB: a 12-byte header (magic, version 2, total length), a JSON chunk,
    // then an optional BIN chunk; each chunk is (length, type, bytes).
    std::string_view readContainer() {
        if (bytes_.size() < 20)
            failFile("truncated GLB: " + std::to_string(bytes_.size()) + " bytes");
        const std::uint32_t version = readU32(bytes_, 4), length = readU32(bytes_, 8);
        if (version != 2)
            failFile("GLB version " + std::to_string(version) + " is not supported (2 is)");
        if (length != bytes_.size())
            failFile("GLB header says " + std::to_string(length) + " bytes, the file has " +
                     std::to_string(bytes_.size()) +
                     (length > bytes_.size() ? " (truncated?)" : ""));
        const std::uint64_t jsonLength = readU32(bytes_, 12);
        if (readU32(bytes_, 16) != kChunkJson) failFile("GLB: the first chunk is not JSON");
        if (20 + jsonLength > bytes_.size())
            failFile("GLB: the JSON chunk (" + std::to_string(jsonLength) +
                     " bytes) ends past the end of the file");
        const std::size_t next = 20 + std::size_t(jsonLength);
        if (next + 8 <= bytes_.size() && readU32(bytes_, next + 4) == kChunkBin) {
            const std::uint64_t binLength = readU32(bytes_, next);
            if (next + 8 + binLength > bytes_.size())
                failFile("GLB: the BIN chunk (" + std::to_string(binLength) +
                         " bytes) ends past the end of the file");
            bin_ = std::string_view(bytes_).substr(next + 8, binLength);
            hasBin_ = true;
        }
        return std::string_view(bytes_).substr(20, jsonLength);
    }

    bool hasGlbExtension() const {
        const std::size_t dot = path_.rfind('.');
        if (dot == std::string::npos) return false;
        std::string ext = path_.substr(dot);
        for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        return ext == ".glb";
    }

    // "67 6c 54 00".
    static std::string hexBytes(std::string_view bytes) {
        std::string out;
        char buf[4];
        for (char c : bytes) {
            std::snprintf(buf, sizeof buf, "%02x", unsigned(static_cast<unsigned char>(c)));
            out += (out.empty() ? "" : " ") + std::string(buf);
        }
        return out;
    }

    void parse(std::string_view text, bool glb) {
        if (glb) {
            const std::uint64_t limit = inputLimits().maxJsonDepth;
            if (const std::size_t at = jsonTooDeepAt(text, limit); at != std::string_view::npos)
                failFile("the GLB's JSON chunk at byte " + std::to_string(at) + ": " +
                         jsonTooDeepMessage(limit));
        } else {
            checkJsonDepth(path_, text);
        }
        try {
            doc_ = json::parse(text.begin(), text.end());
        } catch (const json::parse_error& e) {
            const std::size_t at = e.byte == 0 ? 0 : e.byte - 1;
            std::string what = e.what();
            const std::size_t colon = what.find(": ", what.find("parse error"));
            what = colon == std::string::npos ? what : what.substr(colon + 2);
            if (glb)
                failFile("invalid JSON in the GLB's JSON chunk at byte " + std::to_string(at) +
                         ": " + what);
            throwBadInput(locationOfOffset(path_, bytes_, at), "invalid JSON: " + what);
        } catch (const json::exception& e) {
            failFile(std::string("invalid JSON: ") + e.what());
        }
        if (!doc_.is_object()) fail("", "a glTF file is a JSON object");
    }

    // ---- typed access to the JSON, failing at the element's pointer --------

    const json* member(const json& obj, const char* key) const {
        if (!obj.is_object()) return nullptr;
        auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }
    const json& array(const char* key) const {
        static const json empty = json::array();
        const json* a = member(doc_, key);
        if (!a) return empty;
        if (!a->is_array()) fail(std::string("/") + key, "must be an array");
        return *a;
    }
    std::size_t count(const json& obj, const char* key, const std::string& at,
                      std::optional<std::size_t> fallback = std::nullopt) const {
        const json* v = member(obj, key);
        if (!v) {
            if (fallback) return *fallback;
            fail(at, std::string("missing \"") + key + "\"");
        }
        if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<long long>() >= 0))
            fail(at + "/" + key, "must be an integer >= 0, got " + v->dump().substr(0, 40));
        const std::uint64_t n = v->get<std::uint64_t>();
        if (n > (std::uint64_t(1) << 48)) fail(at + "/" + key, "too large: " + std::to_string(n));
        return std::size_t(n);
    }
    std::size_t indexInto(const json& obj, const char* key, const std::string& at, std::size_t size,
                          const char* what) const {
        const std::size_t i = count(obj, key, at);
        if (i >= size)
            fail(at + "/" + key, std::string(what) + " " + std::to_string(i) + " does not exist (" +
                                     std::to_string(size) + " defined)");
        return i;
    }

    void checkAsset() {
        const json* asset = member(doc_, "asset");
        if (!asset || !asset->is_object()) fail("/asset", "missing (not a glTF 2.0 file?)");
        const json* version = member(*asset, "version");
        if (!version || !version->is_string())
            fail("/asset", "missing \"version\" (not a glTF 2.0 file?)");
        const std::string v = version->get<std::string>();
        if (v.rfind("2.", 0) != 0)
            fail("/asset/version",
                 "glTF version \"" + v.substr(0, 20) + "\" is not supported (2.0 is)");
        if (const json* required = member(doc_, "extensionsRequired");
            required && required->is_array())
            for (const json& e : *required)
                if (e.is_string() &&
                    (e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression"))
                    fail("/extensionsRequired", "extension " + e.get<std::string>() +
                                                    " (compressed meshes) is not supported");
    }

    void readBuffers() {
        const json& buffers = array("buffers");
        for (std::size_t i = 0; i < buffers.size(); ++i) {
            const std::string at = "/buffers/" + std::to_string(i);
            const json& b = buffers[i];
            if (!b.is_object()) fail(at, "must be an object");
            const std::size_t length = count(b, "byteLength", at);
            std::string_view data;
            const json* uri = member(b, "uri");
            if (!uri) {
                if (i != 0 || !hasBin_)
                    fail(at, "has no \"uri\" (only a GLB's first buffer may use its BIN chunk)");
                data = bin_;
            } else {
                if (!uri->is_string()) fail(at + "/uri", "must be a string");
                const std::string u = uri->get<std::string>();
                if (u.rfind("data:", 0) == 0) {
                    const std::size_t comma = u.find(',');
                    if (comma == std::string::npos ||
                        u.rfind(";base64", comma) == std::string::npos)
                        fail(at + "/uri", "a data: URI must be base64 (\"data:...;base64,...\")");
                    auto decoded = decodeBase64(std::string_view(u).substr(comma + 1));
                    if (!decoded) fail(at + "/uri", "invalid base64 in the data: URI");
                    decoded_.push_back(std::move(*decoded));
                    data = decoded_.back();
                } else {
                    // assimp opens the folder of the model (up to its last '/') + uri.
                    const std::size_t slash = path_.rfind('/');
                    const std::string file =
                        (slash == std::string::npos ? std::string() : path_.substr(0, slash + 1)) +
                        u;
                    if (!out_.files.count(file)) {
                        if (!fileExists(file)) fail(at + "/uri", "cannot read buffer file " + file);
                        out_.files.emplace(file, readFile(file));
                    }
                    data = out_.files.at(file);
                }
            }
            if (data.size() < length)
                fail(at, "byteLength is " + std::to_string(length) + " but the data has " +
                             std::to_string(data.size()) + " bytes");
            buffers_.push_back(data.substr(0, length));
        }
    }

    void readViews() {
        const json& views = array("bufferViews");
        for (std::size_t i = 0; i < views.size(); ++i) {
            const std::string at = "/bufferViews/" + std::to_string(i);
            const json& v = views[i];
            BufferView view;
            view.buffer = indexInto(v, "buffer", at, buffers_.size(), "buffer");
            view.offset = count(v, "byteOffset", at, 0);
            view.length = count(v, "byteLength", at);
            view.stride = count(v, "byteStride", at, 0);
            if (view.offset + view.length > buffers_[view.buffer].size())
                fail(at, "bytes " + std::to_string(view.offset) + " + " +
                             std::to_string(view.length) + " run past the end of buffer " +
                             std::to_string(view.buffer) + " (" +
                             std::to_string(buffers_[view.buffer].size()) + " bytes)");
            if (view.stride != 0 && (view.stride < 4 || view.stride > 252))
                fail(at + "/byteStride", "must be in [4, 252], got " + std::to_string(view.stride));
            views_.push_back(view);
        }
    }

    void readAccessors() {
        const json& accessors = array("accessors");
        for (std::size_t i = 0; i < accessors.size(); ++i) {
            const std::string at = "/accessors/" + std::to_string(i);
            const json& a = accessors[i];
            if (!a.is_object()) fail(at, "must be an object");
            Accessor acc;
            if (member(a, "bufferView"))
                acc.view = indexInto(a, "bufferView", at, views_.size(), "buffer view");
            acc.offset = count(a, "byteOffset", at, 0);
            acc.count = count(a, "count", at);
            if (member(a, "sparse")) fail(at + "/sparse", "sparse accessors are not supported");
            acc.componentType = int(count(a, "componentType", at));
            switch (acc.componentType) {
                case 5120:
                case 5121:
                    acc.componentSize = 1;
                    break;
                case 5122:
                case 5123:
                    acc.componentSize = 2;
                    break;
                case 5125:
                case 5126:
                    acc.componentSize = 4;
                    break;
                default:
                    fail(at + "/componentType",
                         "unknown component type " + std::to_string(acc.componentType));
            }
            const json* type = member(a, "type");
            const std::string t = type && type->is_string() ? type->get<std::string>() : "";
            acc.components = t == "SCALAR" ? 1
                             : t == "VEC2" ? 2
                             : t == "VEC3" ? 3
                             : t == "VEC4" ? 4
                             : t == "MAT2" ? 4
                             : t == "MAT3" ? 9
                             : t == "MAT4" ? 16
                                           : 0;
            if (acc.components == 0)
                fail(at + "/type", "must be SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4");
            if (acc.view && acc.count > 0) {
                const BufferView& view = views_[*acc.view];
                const std::size_t element = acc.componentSize * std::size_t(acc.components);
                const std::size_t stride = view.stride ? view.stride : element;
                const std::uint64_t end =
                    std::uint64_t(acc.offset) + std::uint64_t(stride) * (acc.count - 1) + element;
                if (end > view.length)
                    fail(at, std::to_string(acc.count) + " elements of " + std::to_string(element) +
                                 " bytes (stride " + std::to_string(stride) + ") from byte " +
                                 std::to_string(acc.offset) + " run past the end of buffer view " +
                                 std::to_string(*acc.view) + " (" + std::to_string(view.length) +
                                 " bytes)");
            }
            accessors_.push_back(acc);
        }
    }

    // Component k of element i as a double (no normalisation).
    double component(const Accessor& a, std::size_t i, int k) const {
        if (!a.view) return 0.0;  // no buffer view: all zeros
        const BufferView& view = views_[*a.view];
        const std::size_t element = a.componentSize * std::size_t(a.components);
        const std::size_t stride = view.stride ? view.stride : element;
        const char* p = buffers_[view.buffer].data() + view.offset + a.offset + stride * i +
                        a.componentSize * std::size_t(k);
        switch (a.componentType) {
            case 5120:
                return double(static_cast<std::int8_t>(*p));
            case 5121:
                return double(static_cast<std::uint8_t>(*p));
            case 5122: {
                std::int16_t v;
                std::memcpy(&v, p, 2);
                return v;
            }
            case 5123: {
                std::uint16_t v;
                std::memcpy(&v, p, 2);
                return v;
            }
            case 5125: {
                std::uint32_t v;
                std::memcpy(&v, p, 4);
                return v;
            }
            default: {
                float v;
                std::memcpy(&v, p, 4);
                return v;
            }
        }
    }

    const Accessor& attribute(const json& attributes, const char* name, const std::string& at,
                              int components) const {
        const std::size_t i = indexInto(attributes, name, at, accessors_.size(), "accessor");
        const Accessor& a = accessors_[i];
        if (a.components != components)
            fail(at + "/" + name, "accessor " + std::to_string(i) + " must have " +
                                      std::to_string(components) + " components per element");
        return a;
    }

    // Finite float VEC3 values; `what` names them ("position", "normal").
    void checkFinite(const Accessor& a, const std::string& at, const char* what) const {
        if (a.componentType != 5126 || !a.view) return;  // integers and zeros are finite
        for (std::size_t i = 0; i < a.count; ++i) {
            const double x = component(a, i, 0), y = component(a, i, 1), z = component(a, i, 2);
            if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
                fail(at, "vertex " + std::to_string(i) + " " + what + " " +
                             scan::formatVector(x, y, z) + " is not finite");
        }
    }

    void checkMeshes() {
        const json& meshes = array("meshes");
        const std::size_t materials = array("materials").size();
        out_.materials = materials;
        std::size_t skipped = 0;
        for (std::size_t m = 0; m < meshes.size(); ++m) {
            const std::string mat = "/meshes/" + std::to_string(m);
            const json* primitives = member(meshes[m], "primitives");
            if (!primitives || !primitives->is_array()) fail(mat, "has no \"primitives\" array");
            std::size_t triangles = 0, vertices = 0;
            for (std::size_t p = 0; p < primitives->size(); ++p) {
                const std::string at = mat + "/primitives/" + std::to_string(p);
                const json& prim = (*primitives)[p];
                const std::size_t mode = count(prim, "mode", at, 4);
                if (mode > 6) fail(at + "/mode", "unknown mode " + std::to_string(mode));
                if (member(prim, "material"))
                    indexInto(prim, "material", at, materials, "material");
                const json* attributes = member(prim, "attributes");
                if (!attributes || !attributes->is_object()) fail(at, "has no \"attributes\"");
                const std::string attrs = at + "/attributes";
                if (!member(*attributes, "POSITION")) fail(attrs, "has no POSITION");
                const Accessor& position = attribute(*attributes, "POSITION", attrs, 3);
                if (position.componentType != 5126)
                    fail(attrs + "/POSITION", "must be floats (componentType 5126)");
                checkFinite(position, attrs + "/POSITION", "position");
                if (member(*attributes, "NORMAL")) {
                    const Accessor& normal = attribute(*attributes, "NORMAL", attrs, 3);
                    if (normal.count != position.count)
                        fail(attrs + "/NORMAL", std::to_string(normal.count) + " normals for " +
                                                    std::to_string(position.count) + " positions");
                    checkFinite(normal, attrs + "/NORMAL", "normal");
                }
                if (member(*attributes, "TEXCOORD_0")) {
                    const Accessor& uv = attribute(*attributes, "TEXCOORD_0", attrs, 2);
                    if (uv.count != position.count)
                        fail(attrs + "/TEXCOORD_0",
                             std::to_string(uv.count) + " texture coordinates for " +
                                 std::to_string(position.count) + " positions");
                }
                std::size_t corners = position.count;
                if (member(prim, "indices")) {
                    const std::size_t ai =
                        indexInto(prim, "indices", at, accessors_.size(), "accessor");
                    const Accessor& idx = accessors_[ai];
                    if (idx.components != 1 || idx.componentType == 5120 ||
                        idx.componentType == 5122 || idx.componentType == 5126)
                        fail(at + "/indices", "accessor " + std::to_string(ai) +
                                                  " must be SCALAR unsigned bytes, shorts or ints");
                    if (!idx.view && idx.count > 0 && position.count == 0)
                        fail(at + "/indices",
                             "index 0 is out of range: the primitive has no vertices");
                    for (std::size_t i = 0; idx.view && i < idx.count; ++i) {
                        const double v = component(idx, i, 0);
                        if (v >= double(position.count))
                            fail(at + "/indices", "index " + scan::formatNumber(v) + " (element " +
                                                      std::to_string(i) + " of accessor " +
                                                      std::to_string(ai) +
                                                      ") is out of range: the primitive has " +
                                                      std::to_string(position.count) + " vertices");
                    }
                    corners = idx.count;
                }
                if (mode < 4) {
                    ++skipped;
                    continue;
                }
                triangles += mode == 4 ? corners / 3 : (corners >= 3 ? corners - 2 : 0);
                vertices += position.count;
            }
            meshTriangles_.push_back(triangles);
            meshVertices_.push_back(vertices);
        }
        if (skipped)
            out_.warnings.push_back(formatDiagnostic(
                SourceLocation{path_, 0, 0},
                std::to_string(skipped) + " point and line primitives ignored (not rendered)"));
    }

    void checkNodes() {
        const json& nodes = array("nodes");
        std::vector<std::optional<std::size_t>> parent(nodes.size());
        for (std::size_t n = 0; n < nodes.size(); ++n) {
            const std::string at = "/nodes/" + std::to_string(n);
            const json& node = nodes[n];
            if (!node.is_object()) fail(at, "must be an object");
            if (member(node, "mesh")) {
                const std::size_t m = indexInto(node, "mesh", at, meshTriangles_.size(), "mesh");
                out_.triangles += meshTriangles_[m];
                out_.vertices += meshVertices_[m];
            }
            for (const char* key : {"matrix", "translation", "rotation", "scale"}) {
                const json* v = member(node, key);
                if (!v) continue;
                const std::size_t want = key[0] == 'm' ? 16 : key[0] == 'r' ? 4 : 3;
                if (!v->is_array() || v->size() != want)
                    fail(at + "/" + key,
                         "must be an array of " + std::to_string(want) + " numbers");
                for (const json& x : *v)
                    if (!x.is_number() || !std::isfinite(x.get<double>()))
                        fail(at + "/" + key,
                             "must be finite numbers, got " + v->dump().substr(0, 60));
            }
            const json* children = member(node, "children");
            if (!children) continue;
            if (!children->is_array()) fail(at + "/children", "must be an array");
            for (std::size_t k = 0; k < children->size(); ++k) {
                const std::string ck = at + "/children/" + std::to_string(k);
                const json& c = (*children)[k];
                if (!c.is_number_unsigned() || c.get<std::uint64_t>() >= nodes.size())
                    fail(ck, "node " + c.dump().substr(0, 20) + " does not exist (" +
                                 std::to_string(nodes.size()) + " defined)");
                const std::size_t child = c.get<std::size_t>();
                if (parent[child] || child == n)
                    fail(ck, "node " + std::to_string(child) +
                                 " has two parents (the node hierarchy must be a forest)");
                parent[child] = n;
            }
        }
        // Depth of each node by following parents; a walk longer than the
        // node count is a cycle.
        for (std::size_t n = 0; n < nodes.size(); ++n) {
            std::size_t depth = 0;
            for (auto p = parent[n]; p; p = parent[*p]) {
                if (++depth > nodes.size())
                    fail("/nodes/" + std::to_string(n), "the node hierarchy has a cycle");
                if (depth > std::size_t(kMaxDepth))
                    fail("/nodes/" + std::to_string(n),
                         "nested deeper than " + std::to_string(kMaxDepth) + " nodes");
            }
        }
        const json& scenes = array("scenes");
        for (std::size_t s = 0; s < scenes.size(); ++s) {
            const json* roots = member(scenes[s], "nodes");
            if (!roots) continue;
            const std::string at = "/scenes/" + std::to_string(s) + "/nodes";
            if (!roots->is_array()) fail(at, "must be an array");
            for (const json& r : *roots)
                if (!r.is_number_unsigned() || r.get<std::uint64_t>() >= nodes.size())
                    fail(at, "node " + r.dump().substr(0, 20) + " does not exist");
        }
    }

    std::string path_;
    std::string bytes_;
    json doc_;
    std::optional<JsonLocations> where_;
    std::string_view bin_;
    bool hasBin_ = false;
    std::deque<std::string> decoded_;  // data: URIs decoded; a deque keeps buffers_' views valid
    std::vector<std::string_view> buffers_;
    std::vector<BufferView> views_;
    std::vector<Accessor> accessors_;
    std::vector<std::size_t> meshTriangles_, meshVertices_;
    ModelScan out_;
};

}  // namespace

ModelScan scanGltf(const std::string& path, std::string bytes) {
    return GltfScanner(path, std::move(bytes)).run();
}

}  // namespace shadediff
