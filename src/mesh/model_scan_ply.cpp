// The PLY scan: the header, then every element of the body (ASCII or
// binary, either byte order) walked as the header declares it. Positions
// (x, y, z) and normals (nx, ny, nz) of the "vertex" element must be finite;
// the "face" element's vertex_indices (or vertex_index) must name vertices
// that exist; the body must hold every element the header counts.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

#include "src/mesh/model_loader.h"
#include "src/mesh/model_scan.h"
#include "src/util/error.h"

namespace shadediff {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<Type> typeNamed(std::string_view s) {
    if (s == "char" || s == "int8") return Type::Int8;
    if (s == "uchar" || s == "uint8") return Type::UInt8;
    if (s == "short" || s == "int16") return Type::Int16;
    if (s == "ushort" || s == "uint16") return Type::UInt16;
    if (s == "int" || s == "int32") return Type::Int32;
    if (s == "uint" || s == "uint32") return Type::UInt32;
    if (s == "float" || s == "float32") return Type::Float32;
    if (s == "double" || s == "float64") return Type::Float64;
    return std::nullopt;
}

std::size_t sizeOf(Type t) {
    switch (t) {
        case Type::Int8:
        case Type::UInt8:
            return 1;
        case Type::Int16:
        case Type::UInt16:
            return 2;
        case Type::Int32:
        case Type::UInt32:
        case Type::Float32:
            return 4;
        case Type::Float64:
            return 8;
    }
    return 1;
}

// The largest value of an integer type (list lengths).
double maxOf(Type t) {
    switch (t) {
        case Type::Int8:
            return 127.0;
        case Type::UInt8:
            return 255.0;
        case Type::Int16:
            return 32767.0;
        case Type::UInt16:
            return 65535.0;
        case Type::Int32:
            return 2147483647.0;
        default:
            return 4294967295.0;
    }
}

struct Property {
    std::string name;
    bool list = false;
    Type count = Type::UInt8;  // list: type of the length
    Type value = Type::Float32;
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
    int line = 0;  // of its header line
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Header {
    Format format = Format::Ascii;
    std::vector<Element> elements;
    std::size_t bodyOffset = 0;  // first byte after "end_header\n"
    int bodyLine = 1;            // line number of that byte (ASCII)
};

void splitBlanks(std::string_view line, std::vector<std::string_view>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
}

Header readHeader(const std::string& path, const std::string& bytes) {
    Header h;
    bool sawFormat = false;
    int line = 0;
    std::size_t i = 0;
    std::vector<std::string_view> t;
    auto fail = [&](const std::string& message) {
        throwBadInput(SourceLocation{path, line, 0}, message);
    };
    while (i < bytes.size()) {
        std::size_t j = bytes.find('\n', i);
        if (j == std::string::npos) j = bytes.size();
        const std::string_view text(bytes.data() + i, j - i);
        ++line;
        i = j + 1;
        splitBlanks(text, t);
        if (line == 1) {
            if (t.size() != 1 || t[0] != "ply")
                fail("not a PLY file: the first line is not \"ply\"");
            continue;
        }
        if (t.empty()) continue;
        if (t[0] == "format") {
            if (t.size() != 3 || (t[2] != "1.0" && t[2] != "1"))
                fail("expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
            if (t[1] == "ascii")
                h.format = Format::Ascii;
            else if (t[1] == "binary_little_endian")
                h.format = Format::BinaryLittle;
            else if (t[1] == "binary_big_endian")
                h.format = Format::BinaryBig;
            else
                fail("unknown PLY format \"" + std::string(t[1].substr(0, 40)) + "\"");
            sawFormat = true;
        } else if (t[0] == "comment" || t[0] == "obj_info") {
            continue;
        } else if (t[0] == "element") {
            Element e;
            long long count = 0;
            if (t.size() != 3 ||
                !scan::parseInteger(t[2].data(), t[2].data() + t[2].size(), &count) || count < 0)
                fail("expected \"element NAME COUNT\" with COUNT >= 0");
            e.name = std::string(t[1]);
            e.count = std::uint64_t(count);
            // Refused from the header, before the body is walked.
            if ((e.name == "vertex" || e.name == "face") && e.count > kMaxModelElements)
                fail("element " + e.name + " " + std::to_string(e.count) + ": more than the " +
                     std::to_string(kMaxModelElements) + " " +
                     (e.name == "vertex" ? "vertices" : "faces") + " a model may have");
            e.line = line;
            h.elements.push_back(std::move(e));
        } else if (t[0] == "property") {
            if (h.elements.empty()) fail("property before any element");
            Property p;
            if (t.size() == 5 && t[1] == "list") {
                auto count = typeNamed(t[2]), value = typeNamed(t[3]);
                if (!count || !value) fail("unknown type in list property");
                if (*count == Type::Float32 || *count == Type::Float64)
                    fail("a list's length must have an integer type, got \"" + std::string(t[2]) +
                         "\"");
                p.list = true;
                p.count = *count;
                p.value = *value;
                p.name = std::string(t[4]);
            } else if (t.size() == 3) {
                auto value = typeNamed(t[1]);
                if (!value)
                    fail("unknown property type \"" + std::string(t[1].substr(0, 40)) + "\"");
                p.value = *value;
                p.name = std::string(t[2]);
            } else {
                fail("expected \"property TYPE NAME\" or \"property list TYPE TYPE NAME\"");
            }
            h.elements.back().properties.push_back(std::move(p));
        } else if (t[0] == "end_header") {
            if (!sawFormat) fail("the header has no format line");
            h.bodyOffset = std::min(i, bytes.size());
            h.bodyLine = line + 1;
            return h;
        } else {
            fail("unknown header line \"" + std::string(t[0].substr(0, 40)) + "\"");
        }
    }
    throwBadInput(SourceLocation{path, line, 0}, "the PLY header has no end_header line");
}

// Binary body: values in the header's byte order.
class BinaryReader {
public:
    BinaryReader(const std::string& bytes, std::size_t offset, bool bigEndian)
        : bytes_(bytes), pos_(offset), big_(bigEndian) {}

    // False at the end of the file.
    bool read(Type t, double& v) {
        const std::size_t n = sizeOf(t);
        if (bytes_.size() - pos_ < n) return false;
        unsigned char b[8];
        std::memcpy(b, bytes_.data() + pos_, n);
        if (big_) std::reverse(b, b + n);
        pos_ += n;
        switch (t) {
            case Type::Int8:
                v = static_cast<std::int8_t>(b[0]);
                break;
            case Type::UInt8:
                v = b[0];
                break;
            case Type::Int16:
                v = get<std::int16_t>(b);
                break;
            case Type::UInt16:
                v = get<std::uint16_t>(b);
                break;
            case Type::Int32:
                v = get<std::int32_t>(b);
                break;
            case Type::UInt32:
                v = get<std::uint32_t>(b);
                break;
            case Type::Float32:
                v = get<float>(b);
                break;
            case Type::Float64:
                v = get<double>(b);
                break;
        }
        return true;
    }
    int line() const { return 0; }
    static constexpr bool kLines = false;  // elements follow each other, byte after byte

private:
    template <typename T>
    static T get(const unsigned char* b) {
        T x;
        std::memcpy(&x, b, sizeof x);
        return x;
    }
    const std::string& bytes_;
    std::size_t pos_;
    bool big_;
};

// ASCII body: whitespace-separated numbers, lines counted for messages.
class AsciiReader {
public:
    AsciiReader(const std::string& path, const std::string& bytes, std::size_t offset, int line)
        : path_(path), bytes_(bytes), pos_(offset), line_(line) {}

    bool read(Type, double& v) {
        while (pos_ < bytes_.size() && isBlank(bytes_[pos_])) {
            if (bytes_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ >= bytes_.size()) return false;
        const std::size_t start = pos_;
        while (pos_ < bytes_.size() && !isBlank(bytes_[pos_])) ++pos_;
        tokenLine_ = line_;
        const char* b = bytes_.data() + start;
        const char* e = bytes_.data() + pos_;
        switch (scan::parseReal(b, e, &v)) {
            case scan::Number::Ok:
                break;
            case scan::Number::NotFinite:
                v = std::strtod(std::string(b, e).c_str(), nullptr);
                break;
            case scan::Number::Malformed:
                throwBadInput(SourceLocation{path_, line_, 0},
                              "malformed number \"" +
                                  std::string(b, std::min<std::size_t>(e - b, 40)) + "\"");
        }
        return true;
    }
    int line() const { return tokenLine_; }
    static constexpr bool kLines = true;  // one element a line
    // Only blanks are left; else line() is the line of what is.
    bool atEnd() {
        while (pos_ < bytes_.size() && isBlank(bytes_[pos_])) {
            if (bytes_[pos_] == '\n') ++line_;
            ++pos_;
        }
        tokenLine_ = line_;
        return pos_ >= bytes_.size();
    }

private:
    static bool isBlank(char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
    }
    const std::string& path_;
    const std::string& bytes_;
    std::size_t pos_;
    int line_;
    int tokenLine_ = 0;
};

int indexOf(const Element& e, const char* name) {
    for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (!e.properties[i].list && e.properties[i].name == name) return int(i);
    return -1;
}

template <typename Reader>
void walkBody(const std::string& path, const Header& h, Reader& r, ModelScan& out) {
    std::uint64_t vertexCount = 0;
    for (const Element& e : h.elements)
        if (e.name == "vertex") vertexCount = e.count;
    std::size_t shortFaces = 0;
    int previousLine = 0;  // ASCII: the line of the last element read
    for (const Element& e : h.elements) {
        if (e.count > 0 && e.properties.empty())
            throwBadInput(SourceLocation{path, e.line, 0},
                          "element \"" + e.name + "\" has no properties");
        const bool isVertex = e.name == "vertex", isFace = e.name == "face";
        const int position[3] = {indexOf(e, "x"), indexOf(e, "y"), indexOf(e, "z")};
        const int normal[3] = {indexOf(e, "nx"), indexOf(e, "ny"), indexOf(e, "nz")};
        if (isVertex && e.count > 0 && (position[0] < 0 || position[1] < 0 || position[2] < 0))
            throwBadInput(SourceLocation{path, e.line, 0},
                          "the vertex element has no x, y and z properties");
        const std::string plural = e.name == "vertex" ? "vertices" : e.name + " elements";
        std::vector<double> scalars(e.properties.size());
        for (std::uint64_t i = 0; i < e.count; ++i) {
            const std::string which = e.name + " " + std::to_string(i);
            auto truncated = [&] {
                throwBadInput(SourceLocation{path, r.line(), 0},
                              which + " of " + std::to_string(e.count) + " " + plural +
                                  " ends past the end of the file (truncated?)");
            };
            // ASCII: an element is a line of its own (assimp reads them so, and
            // a row with a value too many or too few would shift every one after).
            int elementLine = 0;
            auto onItsLine = [&] {
                if constexpr (Reader::kLines) {
                    if (elementLine == 0) {
                        elementLine = r.line();
                        if (elementLine <= previousLine)
                            throwBadInput(
                                SourceLocation{path, r.line(), 0},
                                which + " starts on the line where the " +
                                    (i ? e.name + " before" : std::string("element before")) +
                                    " ends: a value too many there (an ASCII PLY element "
                                    "is a line of its own)");
                    } else if (r.line() != elementLine) {
                        throwBadInput(SourceLocation{path, elementLine, 0},
                                      which + " runs on to line " + std::to_string(r.line()) +
                                          ": a value too few (an ASCII PLY element is a line of "
                                          "its own)");
                    }
                }
            };
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const Property& p = e.properties[k];
                if (!p.list) {
                    if (!r.read(p.value, scalars[k])) truncated();
                    onItsLine();
                    continue;
                }
                double length = 0.0;
                if (!r.read(p.count, length)) truncated();
                onItsLine();
                // ASCII reads any number: the length must also fit its type
                // (binary lengths do by construction).
                if (!(length >= 0.0) || length != std::floor(length) || length > maxOf(p.count))
                    throwBadInput(SourceLocation{path, r.line(), 0},
                                  which + ": list \"" + p.name + "\" has length " +
                                      scan::formatNumber(length) + " (a count from 0 to " +
                                      scan::formatNumber(maxOf(p.count)) + " expected)");
                const bool indices =
                    isFace && (p.name == "vertex_indices" || p.name == "vertex_index");
                const std::uint64_t n = std::uint64_t(length);
                for (std::uint64_t j = 0; j < n; ++j) {
                    double v = 0.0;
                    if (!r.read(p.value, v)) truncated();
                    onItsLine();
                    if (indices && !(v >= 0.0 && v < double(vertexCount) && v == std::floor(v)))
                        throwBadInput(SourceLocation{path, r.line(), 0},
                                      which + ": vertex index " + scan::formatNumber(v) +
                                          " out of range (" + std::to_string(vertexCount) +
                                          " vertices)");
                }
                if (indices) {
                    if (n >= 3)
                        out.triangles += n - 2;
                    else
                        ++shortFaces;
                }
            }
            if (elementLine) previousLine = elementLine;
            if (isVertex) {
                const double x = scalars[position[0]], y = scalars[position[1]],
                             z = scalars[position[2]];
                // assimp stores floats: a double beyond float range is infinite.
                const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
                if (!std::isfinite(float(x)) || !std::isfinite(float(y)) ||
                    !std::isfinite(float(z)))
                    throwBadInput(SourceLocation{path, r.line(), 0},
                                  which + ": position " + scan::formatVector(x, y, z) +
                                      (finite ? " is beyond float range" : " is not finite"));
                if (normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0) {
                    const double nx = scalars[normal[0]], ny = scalars[normal[1]],
                                 nz = scalars[normal[2]];
                    if (!std::isfinite(float(nx)) || !std::isfinite(float(ny)) ||
                        !std::isfinite(float(nz)))
                        throwBadInput(SourceLocation{path, r.line(), 0},
                                      which + ": normal " + scan::formatVector(nx, ny, nz) +
                                          " is not finite");
                }
            }
        }
        if (e.name == "tristrips" && e.count > 0)
            throwBadInput(SourceLocation{path, e.line, 0},
                          "PLY tristrips elements are not supported (use faces)");
    }
    if constexpr (Reader::kLines) {
        if (!r.atEnd())
            throwBadInput(SourceLocation{path, r.line(), 0},
                          "data after the last element the header declares (an ASCII PLY "
                          "element is a line of its own: a count or a row wrong above?)");
    }
    out.vertices = vertexCount;
    out.shortFaces = shortFaces;
    if (shortFaces)
        out.warnings.push_back(formatDiagnostic(
            SourceLocation{path, 0, 0},
            std::to_string(shortFaces) + " faces with fewer than 3 vertices ignored"));
    if (out.triangles == 0)
        out.warnings.push_back(formatDiagnostic(SourceLocation{path, 0, 0}, "no faces"));
}

}  // namespace

ModelScan scanPly(const std::string& path, std::string bytes) {
    ModelScan out;
    const Header h = readHeader(path, bytes);
    if (h.format == Format::Ascii) {
        AsciiReader r(path, bytes, h.bodyOffset, h.bodyLine);
        walkBody(path, h, r, out);
    } else {
        BinaryReader r(bytes, h.bodyOffset, h.format == Format::BinaryBig);
        walkBody(path, h, r, out);
    }
    out.files.emplace(path, std::move(bytes));
    return out;
}

}  // namespace shadediff
