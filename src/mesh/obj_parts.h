// The pieces of the OBJ + MTL loader (obj_loader.h), one concern per file:
//   obj_text.cpp   lexing shared by both scans: lines, tokens, numbers
//   obj_scan.cpp   the OBJ scan: every statement checked before tinyobjloader
//                  sees the text; face corners naming an attribute the file
//                  lacks are rewritten without it
//   obj_mtl.cpp    the MTL scan, the MaterialReader tinyobjloader calls, and
//                  tinyobjloader's material -> Material
//   obj_mesh.cpp   tinyobjloader's triangulated shapes -> the indexed Mesh,
//                  with normals computed where the file has none
//   obj_loader.cpp loadObj and loadMtl, which put them together
// Internal to core: only src/obj_*.cpp include this.
//
// What tinyobjloader 2.0.0rc10 does by itself, and why the scans come first:
// - numbers: "nan" and malformed numbers ("1.5e", "0x10") silently become 0;
//   "inf", "1e999" and values beyond float range become inf;
// - face indices: index 0 is an error, but indices past the end or before the
//   start (too negative) are passed through unchecked (a warning naming the
//   last line of the file, not the face); quads with such indices are
//   silently dropped; a relative index into an attribute with no entries
//   fails the whole file;
// - `mtllib a.mtl b.mtl` loads only the first file that exists;
// - `Kd 0.5` reads as (0.5, 0, 0), where MTL says (0.5, 0.5, 0.5).
// So tinyobjloader only sees text that passed the scans, and its output is
// checked again before use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_obj_loader.h>

#include "src/mesh/obj_loader.h"
#include "src/util/error.h"

namespace shadediff::obj {

// ---------------------------------------------------------------------------
// Lexing (obj_text.cpp).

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

struct Token {
    std::string_view text;  // a view into the scanned text
    int column;             // 1-based byte column in the line
};

// Splits at spaces and tabs (the only separators tinyobjloader knows).
void tokenize(std::string_view line, std::vector<Token>& out);
std::string_view trim(std::string_view s);
// `s` in double quotes, shortened if long, for messages.
std::string quoted(std::string_view s);
[[noreturn]] void failAt(const std::string& file, int line, int column, const std::string& message);

enum class NumberStatus { Ok, Malformed, NotFinite };

// A decimal real number as tinyobjloader reads it into a float. "nan", "inf"
// and anything that overflows float are NotFinite; hex floats, trailing junk
// and empty tokens are Malformed. Locale-independent.
NumberStatus parseReal(std::string_view s, float* out);
// An optionally signed decimal integer; false when malformed, `overflow` set
// when it does not fit in long long.
bool parseInteger(std::string_view s, long long* out, bool* overflow);

// ---------------------------------------------------------------------------
// OBJ scan (obj_scan.cpp).

struct MtllibName {
    std::string name;  // as tinyobjloader passes it to the MaterialReader
    int line;
};

struct UsemtlRef {
    std::string name;
    int line;
};

// A replacement of text[offset, offset + length) by `text`.
struct TextEdit {
    std::size_t offset;
    std::size_t length;
    std::string text;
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
    // Corners naming a texture coordinate or normal when the file has defined
    // none (so far): rewritten without that index, in text order.
    std::vector<TextEdit> edits;
};

// Refuses text that is not a text OBJ file (a NUL or another control byte),
// naming the line and column of the first such byte.
void checkIsText(const std::string& path, std::string_view text);

// Checks every statement of an OBJ file (throws Error(BadInput) at the first
// bad one, "FILE:LINE:COL: what") and counts what the file defines.
ObjScan scanObj(const std::string& path, std::string_view text);

// `text` with `edits` (sorted, not overlapping) applied.
std::string applyEdits(std::string_view text, const std::vector<TextEdit>& edits);

// ---------------------------------------------------------------------------
// MTL (obj_mtl.cpp).

struct MtlField {
    int line = 0;         // 0: absent
    bool single = false;  // colours: one value given, meaning r = g = b
};

struct MtlBlock {
    std::string name;
    int line = 0;  // of its newmtl
    MtlField ka, kd, ks, ns, d, tr, illum, pr;
};

// Validates the statements shadediff uses and records where each material
// and field was defined.
std::vector<MtlBlock> scanMtl(const std::string& path, std::string_view text,
                              std::vector<std::string>& warnings);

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
                    std::map<std::string, int>* matMap, std::string* warn,
                    std::string* err) override;

    std::exception_ptr failure;           // rethrown by the caller after LoadObj
    std::vector<MaterialOrigin> origins;  // parallel to tinyobjloader's materials

private:
    void load(const std::string& matId, std::vector<tinyobj::material_t>& materials,
              std::map<std::string, int>& matMap);
    // The mtllib line that named `matId`, or 0.
    int lineOf(const std::string& matId);

    const std::string& objPath_;
    const std::vector<MtllibName>& mtllibs_;
    std::vector<std::string>& warnings_;
    std::size_t cursor_ = 0;
    std::set<std::string> loaded_;
};

// One tinyobjloader material as shadediff's Material; absent fields keep the
// defaults of scene.h, out-of-range values are clamped with a warning.
Material toMaterial(const tinyobj::material_t& m, const MaterialOrigin& origin,
                    std::vector<std::string>& warnings);

// ---------------------------------------------------------------------------
// Mesh building (obj_mesh.cpp).

// Builds out.mesh from tinyobjloader's triangulated shapes, and appends
// out.warnings and out.degenerateTriangles. Every index is checked again: an
// out-of-range one is an error, never a read. `smoothByDefault`: every face
// is in smoothing group 1 (the file has no `s` statement).
void buildMesh(const std::string& path, const tinyobj::attrib_t& attrib,
               const std::vector<tinyobj::shape_t>& shapes, bool smoothByDefault,
               std::size_t materialCount, ObjMesh& out);

}  // namespace shadediff::obj
