// The OBJ scan (obj_parts.h): every statement is checked, with its line and
// column, before tinyobjloader sees the text.
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "src/mesh/obj_parts.h"

namespace shadediff::obj {
namespace {

// A polygon with more vertices is refused: tinyobjloader's ear clipping takes
// O(n^2) time (measured: 0.03 s at 4,000 vertices, so about 0.2 s at this
// limit and 20 s at 100,000).
constexpr std::size_t kMaxPolygonVertices = 10000;

// tinyobjloader's SplitString(s, ' ', '\\'), so that names match its calls.
std::vector<std::string> splitMtllibNames(std::string_view s) {
    std::vector<std::string> names;
    std::string name;
    bool escaping = false;
    for (char c : s) {
        if (escaping) {
            escaping = false;
        } else if (c == '\\') {
            escaping = true;
            continue;
        } else if (c == ' ') {
            if (!name.empty()) names.push_back(name);
            name.clear();
            continue;
        }
        name += c;
    }
    names.push_back(name);
    return names;
}

class ObjScanner {
public:
    explicit ObjScanner(const std::string& path) : path_(path) {}

    ObjScan scan(std::string_view text) {
        text_ = text;
        forEachLine(text, [&](std::string_view line, int number) { scanLine(line, number); });
        warnMissing(missingTexcoords_, "texture coordinates");
        warnMissing(missingNormals_, "normals");
        return std::move(scan_);
    }

private:
    [[noreturn]] void fail(int column, const std::string& message) const {
        throwBadInput(SourceLocation{path_, line_, column}, message);
    }

    void scanLine(std::string_view line, int number) {
        line_ = number;
        tokenize(line, tokens_);
        if (tokens_.empty() || tokens_[0].text.front() == '#') return;
        std::string_view keyword = tokens_[0].text;
        if (keyword == "v") {
            scanReals(3, 7, "vertex position");
            ++scan_.positions;
        } else if (keyword == "vt") {
            scanReals(1, 3, "texture coordinate");
            ++scan_.texcoords;
        } else if (keyword == "vn") {
            scanReals(3, 3, "vertex normal");
            ++scan_.normals;
        } else if (keyword == "f") {
            std::size_t n = tokens_.size() - 1;
            if (n < 3)
                fail(tokens_[0].column, "face needs at least 3 vertices, got " + std::to_string(n));
            if (n > kMaxPolygonVertices)
                fail(tokens_[0].column, "face has " + std::to_string(n) + " vertices; at most " +
                                            std::to_string(kMaxPolygonVertices) + " are supported");
            for (std::size_t i = 1; i < tokens_.size(); ++i) scanCorner(tokens_[i], "face");
            scan_.expectedTriangles += n - 2;
        } else if (keyword == "l" || keyword == "p") {
            // Lines and points are not rendered, but tinyobjloader stores them:
            // the same index rules apply.
            for (std::size_t i = 1; i < tokens_.size(); ++i)
                scanCorner(tokens_[i], keyword == "l" ? "line" : "point");
        } else if (keyword == "s") {
            scanSmoothing();
        } else if (keyword == "mtllib") {
            // tinyobjloader skips exactly one separator after the keyword.
            std::size_t start = static_cast<std::size_t>(tokens_[0].column - 1) + 7;
            std::string_view rest = start <= line.size() ? line.substr(start) : std::string_view();
            if (tokens_.size() < 2)
                scan_.warnings.push_back(
                    formatDiagnostic(SourceLocation{path_, number, 0}, "mtllib names no file"));
            for (std::string& name : splitMtllibNames(rest))
                scan_.mtllibs.push_back({std::move(name), number});
        } else if (keyword == "usemtl") {
            scan_.usemtls.push_back(
                {tokens_.size() > 1 ? std::string(tokens_[1].text) : std::string(), number});
        }
        // Anything else (o, g, comments, unknown statements) is ignored.
    }

    void scanReals(std::size_t minCount, std::size_t maxCount, const char* what) {
        std::size_t count = tokens_.size() - 1;
        if (count < minCount)
            fail(tokens_[0].column, std::string(what) + " needs " + std::to_string(minCount) +
                                        (minCount == 1 ? " value" : " values") + ", got " +
                                        std::to_string(count));
        if (count > maxCount)
            fail(tokens_[maxCount + 1].column, std::string("too many values for ") + what +
                                                   " (at most " + std::to_string(maxCount) + ")");
        for (std::size_t i = 1; i < tokens_.size(); ++i) {
            float value;
            switch (parseReal(tokens_[i].text, &value)) {
                case NumberStatus::Ok:
                    break;
                case NumberStatus::Malformed:
                    fail(tokens_[i].column, "malformed number " + quoted(tokens_[i].text));
                case NumberStatus::NotFinite:
                    fail(tokens_[i].column,
                         std::string(what) + " is not finite: " + quoted(tokens_[i].text));
            }
        }
    }

    // One "v", "v/t", "v//n" or "v/t/n" of a face, line or point.
    void scanCorner(const Token& token, const char* element) {
        std::string_view s = token.text;
        std::array<std::string_view, 3> parts;
        std::array<int, 3> columns{};
        std::size_t count = 0, start = 0;
        for (;;) {
            std::size_t slash = s.find('/', start);
            if (count == 3)
                fail(token.column, std::string("malformed ") + element + " vertex " + quoted(s) +
                                       " (expected v, v/vt, v//vn or v/vt/vn)");
            parts[count] = s.substr(start, slash == std::string_view::npos ? slash : slash - start);
            columns[count] = token.column + static_cast<int>(start);
            ++count;
            if (slash == std::string_view::npos) break;
            start = slash + 1;
        }
        bool ok = !parts[0].empty() && (count < 2 || !parts[1].empty() || count == 3) &&
                  (count < 3 || !parts[2].empty());
        if (!ok)
            fail(token.column, std::string("malformed ") + element + " vertex " + quoted(s) +
                                   " (expected v, v/vt, v//vn or v/vt/vn)");
        checkIndex(parts[0], columns[0], element, "", scan_.positions, "vertices");
        bool keepTexcoord = count >= 2 && !parts[1].empty();
        bool keepNormal = count == 3;
        if (keepTexcoord)
            keepTexcoord = checkIndex(parts[1], columns[1], element, " texture coordinate",
                                      scan_.texcoords, "texture coordinates", &missingTexcoords_);
        if (keepNormal)
            keepNormal = checkIndex(parts[2], columns[2], element, " normal", scan_.normals,
                                    "normals", &missingNormals_);
        const bool hadTexcoord = count >= 2 && !parts[1].empty();
        if (keepTexcoord != hadTexcoord || keepNormal != (count == 3)) {
            // Rewritten without the missing index: "v", "v/vt" or "v//vn".
            std::string kept(parts[0]);
            if (keepTexcoord) kept += "/" + std::string(parts[1]);
            if (keepNormal) kept += (keepTexcoord ? "/" : "//") + std::string(parts[2]);
            scan_.edits.push_back({std::size_t(s.data() - text_.data()), s.size(), kept});
        }
    }

    // A corner's index into an attribute the file has none of (yet).
    struct Missing {
        int line = 0;  // the first such corner's line; 0: none
        int column = 0;
        std::size_t corners = 0;
    };

    // A 1-based index (negative: relative to the last one defined so far).
    // Returns false for an index into an attribute with none defined so far,
    // when `missing` is given: that index is dropped and counted there.
    bool checkIndex(std::string_view text, int column, const char* element, const char* kind,
                    std::size_t defined, const char* plural, Missing* missing = nullptr) {
        long long index = 0;
        bool overflow = false;
        if (!parseInteger(text, &index, &overflow))
            fail(column, std::string("malformed ") + element + kind + " index " + quoted(text));
        if (!overflow && index == 0)
            fail(column,
                 std::string(element) + kind + " index 0 is invalid (OBJ indices start at 1)");
        if (defined == 0 && missing) {
            if (!missing->line) {
                missing->line = line_;
                missing->column = column;
            }
            ++missing->corners;
            return false;
        }
        long long n = static_cast<long long>(defined);
        if (overflow || index > n || index < -n)
            fail(column, std::string(element) + kind + " index " + std::string(text) +
                             " out of range (" + std::to_string(defined) + " " + plural +
                             " defined)");
        return true;
    }

    // One warning per dropped attribute, at its first corner.
    void warnMissing(const Missing& missing, const char* plural) {
        if (!missing.line) return;
        scan_.warnings.push_back(formatDiagnostic(
            SourceLocation{path_, missing.line, missing.column},
            std::to_string(missing.corners) +
                (missing.corners == 1 ? " face vertex names " : " face vertices name ") + plural +
                " but the file defines none before them; those indices are ignored" +
                (std::string(plural) == "normals" ? " and normals computed" : "")));
    }

    void scanSmoothing() {
        if (tokens_.size() != 2)
            fail(tokens_[0].column,
                 "smoothing group statement needs one value (\"off\" or a "
                 "non-negative integer)");
        std::string_view value = tokens_[1].text;
        long long group = 0;
        bool overflow = false;
        if (value != "off" && (!parseInteger(value, &group, &overflow) || overflow || group < 0 ||
                               group > 0x7fffffff))
            fail(tokens_[1].column, "malformed smoothing group " + quoted(value) +
                                        " (expected \"off\" or a non-negative integer)");
        scan_.hasSmoothingStatement = true;
    }

    const std::string& path_;
    std::string_view text_;
    ObjScan scan_;
    int line_ = 0;
    std::vector<Token> tokens_;
    Missing missingTexcoords_, missingNormals_;
};

}  // namespace

void checkIsText(const std::string& path, std::string_view text) {
    for (std::size_t i = 0, line = 1, column = 1; i < text.size(); ++i, ++column) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            ++line;
            column = 0;
        } else if (c < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
            throwBadInput(SourceLocation{path, int(line), int(column)},
                          "not a text OBJ file: control byte 0x" +
                              std::string(1, "0123456789abcdef"[c >> 4]) +
                              std::string(1, "0123456789abcdef"[c & 15]));
        }
    }
}

ObjScan scanObj(const std::string& path, std::string_view text) {
    return ObjScanner(path).scan(text);
}

std::string applyEdits(std::string_view text, const std::vector<TextEdit>& edits) {
    std::string out;
    out.reserve(text.size());
    std::size_t at = 0;
    for (const TextEdit& e : edits) {
        out.append(text.substr(at, e.offset - at));
        out += e.text;
        at = e.offset + e.length;
    }
    out.append(text.substr(at));
    return out;
}

}  // namespace shadediff::obj
