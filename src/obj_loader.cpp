#include "src/obj_loader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <tiny_obj_loader.h>
#include <glm/glm.hpp>

#include "src/error.h"
#include "src/files.h"

// What tinyobjloader 2.0.0rc10 does by itself, and why this file checks first:
// - numbers: "nan" and malformed numbers ("1.5e", "0x10") silently become 0;
//   "inf", "1e999" and values beyond float range become inf;
// - face indices: index 0 is an error, but indices past the end or before the
//   start (too negative) are passed through unchecked (a warning naming the
//   last line of the file, not the face); quads with such indices are
//   silently dropped;
// - `mtllib a.mtl b.mtl` loads only the first file that exists;
// - `Kd 0.5` reads as (0.5, 0, 0), where MTL says (0.5, 0.5, 0.5).
// So the OBJ and MTL texts are scanned here first, and tinyobjloader only sees
// input that passed the scan; its output is checked again before use.

namespace shadediff {
namespace {

// A polygon with more vertices is refused: tinyobjloader's ear clipping takes
// O(n^2) time (measured: 0.03 s at 4,000 vertices, so about 0.2 s at this
// limit and 20 s at 100,000).
constexpr std::size_t kMaxPolygonVertices = 10000;

// A triangle is degenerate (zero-area) when |e1 x e2| <= kDegenerateSine *
// |e1| |e2|, computed in double from the float positions: this catches exactly
// collinear corners despite rounding in the cross product.
constexpr double kDegenerateSine = 1e-12;

// Normal of a vertex that touches only degenerate triangles.
constexpr glm::vec3 kFallbackNormal{0.0f, 1.0f, 0.0f};

// ---------------------------------------------------------------------------
// Lexing, shared by the OBJ and MTL scans.

// Calls f(line, number) for each line, number 1-based. Lines end at "\n",
// "\r\n" or "\r", as tinyobjloader's safeGetline splits them, so line numbers
// agree with tinyobjloader's.
template <typename F>
void forEachLine(std::string_view text, F&& f) {
    int number = 0;
    std::size_t i = 0;
    while (i < text.size()) {
        std::size_t j = i;
        while (j < text.size() && text[j] != '\n' && text[j] != '\r') ++j;
        f(text.substr(i, j - i), ++number);
        if (j + 1 < text.size() && text[j] == '\r' && text[j + 1] == '\n') ++j;
        i = j + 1;
    }
}

bool isBlank(char c) { return c == ' ' || c == '\t'; }

struct Token {
    std::string_view text;
    int column;  // 1-based byte column in the line
};

// Splits at spaces and tabs (the only separators tinyobjloader knows).
void tokenize(std::string_view line, std::vector<Token>& out) {
    out.clear();
    std::size_t i = 0;
    for (;;) {
        while (i < line.size() && isBlank(line[i])) ++i;
        if (i >= line.size()) return;
        std::size_t j = i;
        while (j < line.size() && !isBlank(line[j])) ++j;
        out.push_back({line.substr(i, j - i), static_cast<int>(i + 1)});
        i = j;
    }
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
    while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
    return s;
}

// `s` in double quotes, shortened if long, for messages.
std::string quoted(std::string_view s) {
    constexpr std::size_t kMax = 40;
    if (s.size() > kMax) return "\"" + std::string(s.substr(0, kMax)) + "...\"";
    return "\"" + std::string(s) + "\"";
}

[[noreturn]] void failAt(const std::string& file, int line, int column,
                         const std::string& message) {
    throwBadInput(SourceLocation{file, line, column}, message);
}

enum class NumberStatus { Ok, Malformed, NotFinite };

// Decimal exponent of the first significant digit of a decimal number token
// ("123" -> 2, "0.001" -> -3, "5e7" -> 7), saturated; only used to tell an
// overflowing token from an underflowing one.
long long decimalMagnitude(std::string_view s) {
    std::size_t i = 0;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    long long mag = 0;
    bool found = false;
    std::size_t intDigits = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
        if (!found && s[i] != '0') found = true;
        if (found) ++intDigits;
        ++i;
    }
    if (found) mag = static_cast<long long>(intDigits) - 1;
    if (i < s.size() && s[i] == '.') {
        ++i;
        long long place = -1;
        while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
            if (!found && s[i] != '0') {
                found = true;
                mag = place;
            }
            --place;
            ++i;
        }
    }
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        bool negative = i < s.size() && s[i] == '-';
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
        long long e = 0;
        while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
            e = std::min<long long>(e * 10 + (s[i] - '0'), 1'000'000'000);
            ++i;
        }
        mag += negative ? -e : e;
    }
    return mag;
}

// A decimal real number as tinyobjloader reads it into a float. "nan", "inf"
// and anything that overflows float are NotFinite; hex floats, trailing junk
// and empty tokens are Malformed. Locale-independent.
NumberStatus parseReal(std::string_view s, float* out) {
    std::string_view body = s;
    if (body.size() >= 2 && body[0] == '+' && body[1] != '+' && body[1] != '-')
        body.remove_prefix(1);
    if (body.empty()) return NumberStatus::Malformed;
    double value = 0.0;
    auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), value);
    if (end != body.data() + body.size()) return NumberStatus::Malformed;
    if (ec == std::errc::result_out_of_range) {
        if (decimalMagnitude(body) > 0) return NumberStatus::NotFinite;
        value = 0.0;  // underflow
    } else if (ec != std::errc()) {
        return NumberStatus::Malformed;
    }
    // Values at or above this round to infinity as float.
    constexpr double kFloatOverflow = 0x1.ffffffp+127;
    if (!std::isfinite(value) || std::fabs(value) >= kFloatOverflow) return NumberStatus::NotFinite;
    *out = static_cast<float>(value);
    return NumberStatus::Ok;
}

// An optionally signed decimal integer; false when malformed, `overflow` set
// when it does not fit in long long.
bool parseInteger(std::string_view s, long long* out, bool* overflow) {
    *overflow = false;
    std::string_view body = s;
    if (body.size() >= 2 && body[0] == '+' && body[1] != '-') body.remove_prefix(1);
    if (body.empty()) return false;
    auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), *out);
    if (end != body.data() + body.size()) return false;
    if (ec == std::errc::result_out_of_range) {
        *overflow = true;
        return true;
    }
    return ec == std::errc();
}

// ---------------------------------------------------------------------------
// OBJ scan.

struct MtllibName {
    std::string name;  // as tinyobjloader passes it to the MaterialReader
    int line;
};

struct UsemtlRef {
    std::string name;
    int line;
};

struct ObjScan {
    std::size_t positions = 0;
    std::size_t texcoords = 0;
    std::size_t normals = 0;
    std::size_t expectedTriangles = 0;  // sum of (n - 2) over the faces
    bool hasSmoothingStatement = false;
    std::vector<MtllibName> mtllibs;  // every name of every mtllib, in file order
    std::vector<UsemtlRef> usemtls;
    std::vector<std::string> warnings;
};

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
        forEachLine(text, [&](std::string_view line, int number) { scanLine(line, number); });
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
        if (count >= 2 && !parts[1].empty())
            checkIndex(parts[1], columns[1], element, " texture coordinate", scan_.texcoords,
                       "texture coordinates");
        if (count == 3)
            checkIndex(parts[2], columns[2], element, " normal", scan_.normals, "normals");
    }

    // A 1-based index (negative: relative to the last one defined so far).
    void checkIndex(std::string_view text, int column, const char* element, const char* kind,
                    std::size_t defined, const char* plural) {
        long long index = 0;
        bool overflow = false;
        if (!parseInteger(text, &index, &overflow))
            fail(column, std::string("malformed ") + element + kind + " index " + quoted(text));
        if (!overflow && index == 0)
            fail(column,
                 std::string(element) + kind + " index 0 is invalid (OBJ indices start at 1)");
        long long n = static_cast<long long>(defined);
        if (overflow || index > n || index < -n)
            fail(column, std::string(element) + kind + " index " + std::string(text) +
                             " out of range (" + std::to_string(defined) + " " + plural +
                             " defined)");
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
    ObjScan scan_;
    int line_ = 0;
    std::vector<Token> tokens_;
};

// ---------------------------------------------------------------------------
// MTL scan: validates the statements shadediff uses and records where each
// material and field was defined.

struct MtlField {
    int line = 0;         // 0: absent
    bool single = false;  // colours: one value given, meaning r = g = b
};

struct MtlBlock {
    std::string name;
    int line = 0;  // of its newmtl
    MtlField ka, kd, ks, ns, d, tr, illum, pr;
};

std::vector<MtlBlock> scanMtl(const std::string& path, std::string_view text,
                              std::vector<std::string>& warnings) {
    std::vector<MtlBlock> blocks;
    std::vector<Token> tokens;
    forEachLine(text, [&](std::string_view line, int number) {
        tokenize(line, tokens);
        if (tokens.empty() || tokens[0].text.front() == '#') return;
        auto fail = [&](int column, const std::string& message) {
            failAt(path, number, column, message);
        };
        std::string_view keyword = tokens[0].text;
        if (keyword == "newmtl") {
            if (tokens.size() < 2) fail(tokens[0].column, "newmtl needs a material name");
            MtlBlock block;
            block.name =
                std::string(trim(line.substr(static_cast<std::size_t>(tokens[1].column - 1))));
            block.line = number;
            blocks.push_back(std::move(block));
            return;
        }
        if (blocks.empty()) return;  // tinyobjloader drops statements before the first newmtl
        MtlBlock& block = blocks.back();
        auto reals = [&](MtlField& field, bool colour) {
            std::size_t count = tokens.size() - 1;
            if (colour && count >= 1 && (tokens[1].text == "spectral" || tokens[1].text == "xyz")) {
                warnings.push_back(formatDiagnostic(SourceLocation{path, number, 0},
                                                    std::string(keyword) + " " +
                                                        std::string(tokens[1].text) +
                                                        " is not supported; the default is used"));
                return;
            }
            bool countOk = colour ? (count == 1 || count == 3) : count == 1;
            if (!countOk)
                fail(tokens[0].column, std::string(keyword) + " needs " +
                                           (colour ? "1 or 3 values" : "1 value") + ", got " +
                                           std::to_string(count));
            for (std::size_t i = 1; i < tokens.size(); ++i) {
                float value;
                switch (parseReal(tokens[i].text, &value)) {
                    case NumberStatus::Ok:
                        break;
                    case NumberStatus::Malformed:
                        failAt(path, number, tokens[i].column,
                               "malformed number " + quoted(tokens[i].text));
                    case NumberStatus::NotFinite:
                        failAt(path, number, tokens[i].column,
                               std::string(keyword) + " is not finite: " + quoted(tokens[i].text));
                }
            }
            field.line = number;
            field.single = count == 1;
        };
        if (keyword == "Ka") {
            reals(block.ka, true);
        } else if (keyword == "Kd") {
            reals(block.kd, true);
        } else if (keyword == "Ks") {
            reals(block.ks, true);
        } else if (keyword == "Ns") {
            reals(block.ns, false);
        } else if (keyword == "d") {
            reals(block.d, false);
        } else if (keyword == "Tr") {
            reals(block.tr, false);
        } else if (keyword == "Pr") {  // PBR roughness: Cook-Torrance's r, Oren-Nayar's sigma
            reals(block.pr, false);
        } else if (keyword == "illum") {
            long long value = 0;
            bool overflow = false;
            if (tokens.size() != 2 || !parseInteger(tokens[1].text, &value, &overflow) ||
                overflow || value < 0 || value > 10)
                fail(tokens[0].column, "illum needs one integer in [0, 10]");
            block.illum.line = number;
        }
    });
    return blocks;
}

// Where each tinyobjloader material came from.
struct MaterialOrigin {
    std::string file;  // the MTL file (resolved)
    int mtllibLine = 0;
    MtlBlock block;
};

// Loads each mtllib through readFile(), relative to the OBJ file. Always
// returns false, so that tinyobjloader goes on to the next name of the same
// mtllib statement (it stops at the first success); repeats are skipped here.
class MtlReader : public tinyobj::MaterialReader {
public:
    MtlReader(const std::string& objPath, const std::vector<MtllibName>& mtllibs,
              std::vector<std::string>& warnings)
        : objPath_(objPath), mtllibs_(mtllibs), warnings_(warnings) {}

    bool operator()(const std::string& matId, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* matMap, std::string* /*warn*/,
                    std::string* /*err*/) override {
        if (failure) return false;
        try {
            load(matId, *materials, *matMap);
        } catch (...) {
            // tinyobjloader is not written for exceptions: rethrown after LoadObj.
            failure = std::current_exception();
        }
        return false;
    }

    std::exception_ptr failure;
    std::vector<MaterialOrigin> origins;  // parallel to tinyobjloader's materials

private:
    void load(const std::string& matId, std::vector<tinyobj::material_t>& materials,
              std::map<std::string, int>& matMap) {
        int line = 0;
        for (std::size_t i = cursor_; i < mtllibs_.size(); ++i) {
            if (mtllibs_[i].name == matId) {
                line = mtllibs_[i].line;
                cursor_ = i + 1;
                break;
            }
        }
        if (matId.empty()) return;
        std::string path = resolveRelative(objPath_, matId);
        if (!loaded_.insert(path).second) return;
        std::string text;
        try {
            text = readFile(path);
        } catch (const Error& e) {
            // readFile says "cannot read PATH: reason".
            std::string reason = e.message();
            std::string prefix = "cannot read " + path + ": ";
            if (reason.rfind(prefix, 0) == 0) reason = reason.substr(prefix.size());
            warnings_.push_back(
                formatDiagnostic(SourceLocation{objPath_, line, 0},
                                 "cannot read material library " + path + ": " + reason));
            return;
        }
        std::vector<MtlBlock> blocks = scanMtl(path, text, warnings_);

        std::vector<tinyobj::material_t> parsed;
        std::map<std::string, int> parsedMap;
        std::istringstream in(text);
        std::string warn, err;
        tinyobj::LoadMtl(&parsedMap, &parsed, &in, &warn, &err);
        // A file without newmtl yields one nameless material: dropped.
        if (blocks.empty()) return;
        if (parsed.size() != blocks.size())
            throwBadInput(SourceLocation{path, 0, 0},
                          "tinyobjloader read " + std::to_string(parsed.size()) +
                              " materials where newmtl defines " + std::to_string(blocks.size()));
        for (std::size_t k = 0; k < parsed.size(); ++k) {
            tinyobj::material_t& m = parsed[k];
            const MtlBlock& block = blocks[k];
            m.name = block.name;  // tinyobjloader keeps extra leading blanks
            auto expand = [](const MtlField& field, tinyobj::real_t* rgb) {
                if (field.line && field.single) rgb[1] = rgb[2] = rgb[0];
            };
            expand(block.ka, m.ambient);
            expand(block.kd, m.diffuse);
            expand(block.ks, m.specular);
            auto [it, inserted] = matMap.emplace(m.name, static_cast<int>(materials.size()));
            if (!inserted) {
                const MaterialOrigin& first = origins[static_cast<std::size_t>(it->second)];
                warnings_.push_back(formatDiagnostic(
                    SourceLocation{path, block.line, 0},
                    "material " + quoted(m.name) + " defined again; usemtl uses the first, " +
                        first.file + ":" + std::to_string(first.block.line)));
            }
            materials.push_back(std::move(m));
            origins.push_back({path, line, block});
        }
    }

    const std::string& objPath_;
    const std::vector<MtllibName>& mtllibs_;
    std::vector<std::string>& warnings_;
    std::size_t cursor_ = 0;
    std::set<std::string> loaded_;
};

// ---------------------------------------------------------------------------
// Material conversion.

Material toMaterial(const tinyobj::material_t& m, const MaterialOrigin& origin,
                    std::vector<std::string>& warnings) {
    const MtlBlock& b = origin.block;
    auto warn = [&](int line, const std::string& text) {
        warnings.push_back(formatDiagnostic(SourceLocation{origin.file, line, 0}, text));
    };
    auto colour = [&](const MtlField& field, const tinyobj::real_t* rgb, const char* name,
                      glm::vec3& out) {
        if (!field.line) return;
        glm::vec3 c(rgb[0], rgb[1], rgb[2]);
        if (glm::any(glm::lessThan(c, glm::vec3(0.0f)))) {
            warn(field.line, std::string(name) + " has a negative component; clamped to 0");
            c = glm::max(c, glm::vec3(0.0f));
        }
        out = c;
    };

    Material out;  // absent fields keep the defaults of scene.h
    out.name = m.name;
    colour(b.kd, m.diffuse, "Kd", out.kd);
    out.ka = out.kd;  // as in scene files: Ka defaults to Kd
    colour(b.ka, m.ambient, "Ka", out.ka);
    colour(b.ks, m.specular, "Ks", out.ks);
    if (b.ns.line) {
        out.ns = m.shininess;
        if (out.ns < 0.0f) {
            warn(b.ns.line, "Ns is negative; clamped to 0");
            out.ns = 0.0f;
        }
    }
    if (b.d.line || b.tr.line) {  // tinyobjloader: d wins; Tr alone gives d = 1 - Tr
        out.d = m.dissolve;
        if (out.d < 0.0f || out.d > 1.0f) {
            warn(b.d.line ? b.d.line : b.tr.line,
                 std::string(b.d.line ? "d" : "1 - Tr") + " is outside [0, 1]; clamped");
            out.d = std::clamp(out.d, 0.0f, 1.0f);
        }
    }
    if (b.pr.line) {
        out.roughness = m.roughness;
        // Scene files require (0, 1]; exporters write Pr 0 for a perfect mirror.
        if (!(out.roughness > 0.0f) || out.roughness > 1.0f) {
            const float clamped = std::clamp(out.roughness, 0.001f, 1.0f);
            char text[96];
            std::snprintf(text, sizeof text, "Pr %g is outside (0, 1]; %g is used",
                          double(out.roughness), double(clamped));
            warn(b.pr.line, text);
            out.roughness = clamped;
        }
    }
    if (b.illum.line) {
        out.illum = m.illum;
        // The lecture's model has illum 0, 1 and 2; 3..10 add ray-traced
        // reflection, glass and shadows, which a local model does not have.
        if (out.illum > 2) {
            warn(b.illum.line, "illum " + std::to_string(out.illum) + " of \"" + m.name +
                                   "\" is not modelled (shadediff has 0, 1 and 2); treated as 2");
            out.illum = 2;
        }
    }
    if (!m.diffuse_texname.empty()) {
        out.mapKd = resolveRelative(origin.file, m.diffuse_texname);
        // Downloaded OBJs often lack their textures: a warning, not an error;
        // the material renders untextured.
        if (!fileExists(out.mapKd)) {
            warn(b.line, "cannot read texture " + out.mapKd + " (map_Kd of \"" + m.name +
                             "\"); the material is used without it");
            out.mapKd.clear();
        }
    }
    out.where = SourceLocation{origin.file, b.line, 0};
    return out;
}

// ---------------------------------------------------------------------------
// Mesh building.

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

// Builds the indexed mesh from tinyobjloader's triangulated shapes. Every
// index is checked again here: an out-of-range one is an error, never a read.
void buildMesh(const std::string& path, const tinyobj::attrib_t& attrib,
               const std::vector<tinyobj::shape_t>& shapes, bool smoothByDefault,
               std::size_t materialCount, ObjMesh& out) {
    auto internal = [&](const std::string& what) {
        throwBadInput(SourceLocation{path, 0, 0}, "tinyobjloader returned " + what);
    };
    if (attrib.vertices.size() % 3 || attrib.normals.size() % 3 || attrib.texcoords.size() % 2)
        internal("attribute arrays of odd length");
    const std::size_t nv = attrib.vertices.size() / 3;
    const std::size_t nn = attrib.normals.size() / 3;
    const std::size_t nt = attrib.texcoords.size() / 2;
    for (float x : attrib.vertices)
        if (!std::isfinite(x)) internal("a non-finite vertex position");
    for (float x : attrib.normals)
        if (!std::isfinite(x)) internal("a non-finite normal");
    for (float x : attrib.texcoords)
        if (!std::isfinite(x)) internal("a non-finite texture coordinate");

    std::vector<std::array<Corner, 3>> triangles;
    std::vector<std::uint32_t> groups;
    Mesh& mesh = out.mesh;
    bool hasTexcoords = false;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& m = shape.mesh;
        const std::size_t faces = m.num_face_vertices.size();
        if (m.indices.size() != 3 * faces || m.material_ids.size() != faces ||
            m.smoothing_group_ids.size() != faces)
            internal("inconsistent face arrays");
        for (std::size_t f = 0; f < faces; ++f) {
            if (m.num_face_vertices[f] != 3) internal("a non-triangle after triangulation");
            std::array<Corner, 3> tri;
            for (int k = 0; k < 3; ++k) {
                const tinyobj::index_t& i = m.indices[3 * f + static_cast<std::size_t>(k)];
                if (i.vertex_index < 0 || static_cast<std::size_t>(i.vertex_index) >= nv)
                    internal("vertex index " + std::to_string(i.vertex_index) + " out of range");
                if (i.normal_index < -1 ||
                    (i.normal_index >= 0 && static_cast<std::size_t>(i.normal_index) >= nn))
                    internal("normal index " + std::to_string(i.normal_index) + " out of range");
                if (i.texcoord_index < -1 ||
                    (i.texcoord_index >= 0 && static_cast<std::size_t>(i.texcoord_index) >= nt))
                    internal("texcoord index " + std::to_string(i.texcoord_index) +
                             " out of range");
                tri[static_cast<std::size_t>(k)] = {static_cast<std::uint32_t>(i.vertex_index),
                                                    i.texcoord_index, i.normal_index};
                hasTexcoords |= i.texcoord_index >= 0;
            }
            int material = m.material_ids[f];
            if (material < -1 ||
                (material >= 0 && static_cast<std::size_t>(material) >= materialCount))
                internal("material id " + std::to_string(material) + " out of range");
            triangles.push_back(tri);
            groups.push_back(smoothByDefault ? 1u : m.smoothing_group_ids[f]);
            mesh.materials.push_back(material < 0 ? kNoMaterial
                                                  : static_cast<std::uint32_t>(material));
        }
    }

    auto position = [&](std::uint32_t i) {
        return glm::vec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1],
                         attrib.vertices[3 * i + 2]);
    };

    // Face normals: the unnormalised edge cross product, |c| = twice the area.
    std::vector<glm::dvec3> faceCross(triangles.size());
    std::vector<bool> degenerate(triangles.size());
    std::unordered_map<std::uint64_t, glm::dvec3> smoothSum;  // (position, group) -> sum
    std::vector<glm::dvec3> largestNormal(nv);  // unit normal of the largest face at a position
    std::vector<double> largestArea(nv, 0.0);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const auto& tri = triangles[t];
        glm::dvec3 p0 = position(tri[0].position), p1 = position(tri[1].position),
                   p2 = position(tri[2].position);
        glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
        glm::dvec3 c = glm::cross(e1, e2);
        double len = glm::length(c);
        bool bad =
            !std::isfinite(len) || !(len > kDegenerateSine * glm::length(e1) * glm::length(e2));
        degenerate[t] = bad;
        faceCross[t] = c;
        if (bad) {
            ++out.degenerateTriangles;
            continue;
        }
        for (const Corner& corner : tri) {
            if (groups[t] != 0) smoothSum[smoothKey(corner.position, groups[t])] += c;
            if (len > largestArea[corner.position]) {
                largestArea[corner.position] = len;
                largestNormal[corner.position] = c / len;
            }
        }
    }

    // File normals, normalised; zero-length ones are not usable.
    std::vector<glm::vec3> fileNormals(nn);
    std::vector<bool> fileNormalOk(nn);
    for (std::size_t i = 0; i < nn; ++i) {
        glm::dvec3 n(attrib.normals[3 * i], attrib.normals[3 * i + 1], attrib.normals[3 * i + 2]);
        double len = glm::length(n);
        fileNormalOk[i] = len > 0.0;
        if (fileNormalOk[i]) fileNormals[i] = glm::vec3(n / len);
    }

    std::size_t zeroFileNormals = 0, isolated = 0;
    auto fallback = [&](std::uint32_t p) {
        if (largestArea[p] > 0.0) return glm::vec3(largestNormal[p]);
        ++isolated;
        return kFallbackNormal;
    };
    std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> vertexIds;
    vertexIds.reserve(nv * 2);
    mesh.triangles.reserve(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        glm::uvec3 ids;
        for (int k = 0; k < 3; ++k) {
            const Corner& c = triangles[t][static_cast<std::size_t>(k)];
            VertexKey key{c.position, hasTexcoords ? c.texcoord : -1, NormalSource::Facet,
                          static_cast<std::uint32_t>(t)};
            bool fileNormal = c.normal >= 0 && fileNormalOk[static_cast<std::size_t>(c.normal)];
            if (c.normal >= 0 && !fileNormal) ++zeroFileNormals;
            if (fileNormal) {
                key.source = NormalSource::File;
                key.id = static_cast<std::uint32_t>(c.normal);
            } else if (groups[t] != 0) {
                key.source = NormalSource::Smooth;
                key.id = groups[t];
            }
            auto [it, inserted] =
                vertexIds.emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
            if (inserted) {
                glm::vec3 normal;
                if (key.source == NormalSource::File) {
                    normal = fileNormals[static_cast<std::size_t>(c.normal)];
                } else if (key.source == NormalSource::Smooth) {
                    glm::dvec3 sum = smoothSum[smoothKey(c.position, key.id)];
                    double len = glm::length(sum);
                    normal = len > 0.0 ? glm::vec3(sum / len) : fallback(c.position);
                } else {
                    normal = degenerate[t] ? fallback(c.position)
                                           : glm::vec3(faceCross[t] / glm::length(faceCross[t]));
                }
                mesh.positions.push_back(position(c.position));
                mesh.normals.push_back(normal);
                if (hasTexcoords) {
                    std::size_t i = static_cast<std::size_t>(c.texcoord);
                    mesh.texcoords.push_back(
                        c.texcoord >= 0
                            ? glm::vec2(attrib.texcoords[2 * i], attrib.texcoords[2 * i + 1])
                            : glm::vec2(0.0f));
                }
            }
            ids[k] = it->second;
        }
        mesh.triangles.push_back(ids);
    }

    auto warn = [&](const std::string& text) {
        out.warnings.push_back(formatDiagnostic(SourceLocation{path, 0, 0}, text));
    };
    if (out.degenerateTriangles)
        warn(std::to_string(out.degenerateTriangles) +
             " degenerate (zero-area) triangles ignored for normals");
    if (zeroFileNormals)
        warn(std::to_string(zeroFileNormals) +
             " face corners have zero-length file normals; computed normals used instead");
    if (isolated)
        warn(std::to_string(isolated) +
             " vertices touch only degenerate triangles; their normal is (0, 1, 0)");
}

}  // namespace

ObjMesh loadObj(const std::string& path,
                const std::function<void(std::size_t triangles)>& checkTriangles) {
    const std::string text = readFile(path);
    // OBJ is text: a NUL or another control byte means this is not an OBJ
    // (a binary file, a wrong path) — say so instead of reading "no faces".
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
    const ObjScan scan = ObjScanner(path).scan(text);
    if (checkTriangles) checkTriangles(scan.expectedTriangles);

    ObjMesh out;
    out.warnings = scan.warnings;
    MtlReader reader(path, scan.mtllibs, out.warnings);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::istringstream in(text);
    // tinyobjloader's own warnings are dropped: the scan reports each of those
    // cases, with its line, before tinyobjloader sees the file.
    bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &reader,
                               /*triangulate=*/true, /*default_vcols_fallback=*/false);
    if (reader.failure) std::rethrow_exception(reader.failure);
    if (!ok) {  // only its extensions get here (e.g. a negative joint id on a `vw` line)
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        int line = 0;
        std::size_t at = err.rfind("line ");
        if (at != std::string::npos) line = std::atoi(err.c_str() + at + 5);
        throwBadInput(SourceLocation{path, std::max(line, 0), 0}, "tinyobjloader: " + err);
    }
    if (attrib.vertices.size() != 3 * scan.positions || attrib.normals.size() != 3 * scan.normals ||
        attrib.texcoords.size() != 2 * scan.texcoords || materials.size() != reader.origins.size())
        throwBadInput(SourceLocation{path, 0, 0},
                      "tinyobjloader read a different number of vertices or materials than "
                      "the file defines");

    // usemtl: a name is known when an earlier mtllib loaded it. One warning per
    // unknown name, at its first use; tinyobjloader gives those faces no material.
    std::set<std::string> reported;
    for (const UsemtlRef& use : scan.usemtls) {
        bool known =
            std::any_of(reader.origins.begin(), reader.origins.end(), [&](const MaterialOrigin& o) {
                return o.block.name == use.name && o.mtllibLine < use.line;
            });
        if (!known && reported.insert(use.name).second)
            out.warnings.push_back(formatDiagnostic(
                SourceLocation{path, use.line, 0},
                "unknown material " + quoted(use.name) + "; its faces get no material"));
    }

    for (std::size_t i = 0; i < materials.size(); ++i)
        out.materials.push_back(toMaterial(materials[i], reader.origins[i], out.warnings));

    // A file without any `s` statement is one smooth group (see obj_loader.h).
    buildMesh(path, attrib, shapes, !scan.hasSmoothingStatement, out.materials.size(), out);

    const std::size_t triangles = out.mesh.triangles.size();
    if (triangles < scan.expectedTriangles)
        out.warnings.push_back(formatDiagnostic(
            SourceLocation{path, 0, 0},
            std::to_string(scan.expectedTriangles - triangles) +
                " triangles lost in triangulating non-simple or degenerate polygons"));
    if (triangles == 0)
        out.warnings.push_back(formatDiagnostic(SourceLocation{path, 0, 0}, "no faces"));
    return out;
}

}  // namespace shadediff

namespace shadediff {

std::vector<Material> loadMtl(const std::string& path, std::vector<std::string>& warnings) {
    const std::string name = path.substr(path.find_last_of('/') + 1);  // relative to itself
    const std::vector<MtllibName> names{{name, 0}};
    MtlReader reader(path, names, warnings);
    std::vector<tinyobj::material_t> parsed;
    std::map<std::string, int> map;
    reader(name, &parsed, &map, nullptr, nullptr);
    if (reader.failure) std::rethrow_exception(reader.failure);
    std::vector<Material> out;
    for (std::size_t i = 0; i < parsed.size(); ++i)
        out.push_back(toMaterial(parsed[i], reader.origins[i], warnings));
    return out;
}

}  // namespace shadediff
