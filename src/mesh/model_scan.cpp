// What the three scans share, and the STL scan (ASCII and binary).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include "src/mesh/model_scan.h"
#include "src/util/error.h"

namespace shadediff {

namespace scan {

Number parseReal(const char* begin, const char* end, double* out) {
    if (begin != end && *begin == '+') ++begin;  // from_chars takes no '+'
    if (begin == end) return Number::Malformed;
    auto [stop, ec] = std::from_chars(begin, end, *out, std::chars_format::general);
    if (stop != end) return Number::Malformed;
    if (ec == std::errc::result_out_of_range) {
        // Underflow reads as 0 (what strtod gives, near enough); overflow is infinite.
        const std::string text(begin, end);
        const double v = std::strtod(text.c_str(), nullptr);
        if (std::isinf(v)) return Number::NotFinite;
        *out = 0.0;
        return Number::Ok;
    }
    if (ec != std::errc()) return Number::Malformed;
    return std::isfinite(*out) ? Number::Ok : Number::NotFinite;
}

bool parseInteger(const char* begin, const char* end, long long* out) {
    if (begin != end && *begin == '+') ++begin;
    if (begin == end) return false;
    auto [stop, ec] = std::from_chars(begin, end, *out);
    return stop == end && ec == std::errc();
}

std::string formatNumber(double v) {
    char buf[32];
    // A whole number (an index, a count) in full, as long as that stays short:
    // 2147483650, not 2.14748365e+09; 1.79769313e+308, not 309 digits.
    if (v == std::floor(v) && std::abs(v) < 1e15)
        std::snprintf(buf, sizeof buf, "%.0f", v);
    else
        std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string formatVector(double x, double y, double z) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", x, y, z);
    return buf;
}

}  // namespace scan

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Splits one line at blanks.
void tokenize(std::string_view line, std::vector<std::string_view>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSpace(line[i])) ++i;
        std::size_t j = i;
        while (j < line.size() && !isSpace(line[j])) ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
}

std::uint32_t littleEndian32(const char* p) {
    const auto* u = reinterpret_cast<const unsigned char*>(p);
    return std::uint32_t(u[0]) | std::uint32_t(u[1]) << 8 | std::uint32_t(u[2]) << 16 |
           std::uint32_t(u[3]) << 24;
}

float littleEndianFloat(const char* p) {
    const std::uint32_t bits = littleEndian32(p);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}

// Binary STL: an 80-byte header, a little-endian uint32 facet count N, then N
// records of 50 bytes (normal, three vertices as 3 floats each, a 2-byte
// attribute). assimp takes a file as binary exactly when its size is 84 + 50 N.
bool isBinaryStl(const std::string& bytes) {
    if (bytes.size() < 84) return false;
    return 84 + 50 * std::uint64_t(littleEndian32(bytes.data() + 80)) == bytes.size();
}

void scanBinaryStl(const std::string& path, const std::string& bytes, ModelScan& out) {
    const std::uint32_t facets = littleEndian32(bytes.data() + 80);
    for (std::uint32_t f = 0; f < facets; ++f) {
        const char* record = bytes.data() + 84 + 50 * std::size_t(f);
        for (int k = 0; k < 3; ++k) {
            const char* v = record + 12 + 12 * k;
            const float x = littleEndianFloat(v), y = littleEndianFloat(v + 4),
                        z = littleEndianFloat(v + 8);
            if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
                throwBadInput(SourceLocation{path, 0, 0},
                              "facet " + std::to_string(f) + ": vertex " + std::to_string(k) +
                                  " position " + scan::formatVector(x, y, z) + " is not finite");
        }
    }
    out.triangles = facets;
    out.vertices = 3 * std::size_t(facets);
}

template <typename T>
void appendLittle(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof b);  // x86 and ARM: little-endian already
    out.append(b, sizeof b);
}

// ASCII STL: "solid NAME", then facets of "facet normal nx ny nz", "outer
// loop", three "vertex x y z" lines, "endloop", "endfacet"; "endsolid NAME".
// Returns the same facets as binary STL: assimp's ASCII parser leaks its
// mesh when it throws (found by fuzz_model: a facet without "normal"), so it
// is given the binary form, which the scan has already checked.
std::string scanAsciiStl(const std::string& path, const std::string& bytes, ModelScan& out) {
    static_assert(sizeof(float) == 4);
    std::string records;
    int line = 0;
    std::size_t facets = 0;
    int verticesInFacet = -1;  // -1: outside a facet
    int facetLine = 0;
    bool endsolid = false;  // seen "endsolid": the file is whole
    std::vector<std::string_view> tokens;
    auto fail = [&](const std::string& message) {
        throwBadInput(SourceLocation{path, line, 0}, message);
    };
    auto reals = [&](std::size_t first, const char* what, double* v) {
        if (tokens.size() != first + 3)
            fail(std::string(what) + " needs 3 numbers, got " +
                 std::to_string(tokens.size() >= first ? tokens.size() - first : 0));
        scan::Number worst = scan::Number::Ok;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::string_view t = tokens[first + k];
            const scan::Number n = scan::parseReal(t.data(), t.data() + t.size(), &v[k]);
            if (n == scan::Number::Malformed)
                fail(std::string("malformed number \"") + std::string(t.substr(0, 40)) + "\" in " +
                     what);
            if (n == scan::Number::NotFinite) {
                worst = n;
                v[k] = std::strtod(std::string(t).c_str(), nullptr);
            }
        }
        return worst == scan::Number::Ok;
    };
    std::size_t i = 0;
    while (i < bytes.size()) {
        std::size_t j = bytes.find('\n', i);
        if (j == std::string::npos) j = bytes.size();
        const std::string_view text(bytes.data() + i, j - i);
        ++line;
        i = j + 1;
        for (char c : text)
            if ((static_cast<unsigned char>(c) < 0x20 && !isSpace(c)) || c == 0x7f) {
                char hex[8];
                std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(c));
                fail(std::string("not a text STL file: byte ") + hex +
                     " (a binary STL is 84 + 50 x N bytes long)");
            }
        tokenize(text, tokens);
        if (tokens.empty()) continue;
        const std::string_view keyword = tokens[0];
        if (keyword == "facet") {
            if (verticesInFacet >= 0) fail("facet inside facet " + std::to_string(facets - 1));
            verticesInFacet = 0;
            facetLine = line;
            ++facets;
            for (int k = 0; k < 3; ++k) appendLittle(records, 0.0f);  // the normal: not used
            double n[3];
            if (tokens.size() > 1 && tokens[1] == "normal") reals(2, "the facet normal", n);
        } else if (keyword == "vertex") {
            if (verticesInFacet < 0) fail("vertex outside a facet");
            double v[3];
            if (!reals(1, "a vertex", v))
                fail("facet " + std::to_string(facets - 1) + ": vertex position " +
                     scan::formatVector(v[0], v[1], v[2]) + " is not finite");
            for (double x : v)
                if (!std::isfinite(float(x)))
                    fail("facet " + std::to_string(facets - 1) + ": vertex position " +
                         scan::formatVector(v[0], v[1], v[2]) + " is beyond float range");
            if (verticesInFacet < 3)
                for (double x : v) appendLittle(records, float(x));
            ++verticesInFacet;
        } else if (keyword == "endfacet") {
            if (verticesInFacet != 3)
                fail("facet " + std::to_string(facets - 1) + " has " +
                     std::to_string(std::max(verticesInFacet, 0)) +
                     " vertices (STL facets are triangles)");
            appendLittle(records, std::uint16_t(0));
            verticesInFacet = -1;
        } else if (keyword == "endsolid") {
            endsolid = true;
        }
        // solid, outer loop, endloop: nothing to check.
    }
    if (verticesInFacet >= 0) {
        line = facetLine;
        fail("the file ends inside facet " + std::to_string(facets - 1) + " (truncated?)");
    }
    if (!endsolid)
        out.warnings.push_back(formatDiagnostic(
            SourceLocation{path, line, 0},
            "no \"endsolid\" line: the file may be cut short after a facet; " +
                std::to_string(facets) + " facet" + (facets == 1 ? "" : "s") + " read"));
    out.triangles = facets;
    out.vertices = 3 * facets;
    if (facets > 0xFFFFFFFFu) fail("more than 2^32 facets");
    std::string binary = "shadediff: from ASCII STL";
    binary.resize(80, ' ');
    appendLittle(binary, std::uint32_t(facets));
    return binary + records;
}

}  // namespace

ModelScan scanStl(const std::string& path, std::string bytes) {
    ModelScan out;
    out.ignoreFileNormals = true;
    if (isBinaryStl(bytes)) {
        scanBinaryStl(path, bytes, out);
    } else {
        std::size_t start = 0;
        while (start < bytes.size() && (isSpace(bytes[start]) || bytes[start] == '\n')) ++start;
        if (bytes.compare(start, 5, "solid") == 0) {
            bytes = scanAsciiStl(path, bytes, out);
        } else if (bytes.size() >= 84) {
            const std::uint64_t facets = littleEndian32(bytes.data() + 80);
            throwBadInput(SourceLocation{path, 0, 0},
                          "not an STL file: it does not start with \"solid\", and as binary STL "
                          "its " +
                              std::to_string(facets) + " facets need 84 + 50 x " +
                              std::to_string(facets) + " = " + std::to_string(84 + 50 * facets) +
                              " bytes, the file has " + std::to_string(bytes.size()) +
                              " (truncated?)");
        } else {
            throwBadInput(SourceLocation{path, 0, 0},
                          "not an STL file: " + std::to_string(bytes.size()) +
                              " bytes, too short for binary STL (84 at least) and no ASCII "
                              "\"solid\" line");
        }
    }
    out.files.emplace(path, std::move(bytes));
    return out;
}

}  // namespace shadediff
