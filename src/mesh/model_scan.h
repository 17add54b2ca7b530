// The checks a model file passes before assimp reads it (model_loader.cpp).
// assimp 5.2 leaves them to its caller, and worse (measured on Debian's
// 5.2.5 while writing this):
// - PLY: a face index past the last vertex is passed through unchecked; "nan"
//   and "inf" coordinates are read as such; a binary body shorter than its
//   header says is read past its end (garbage vertices, no error); a header
//   claiming 10^9 faces in a 200-byte file took 449 s and 15 GiB to refuse.
// - glTF: faces with out-of-range indices are dropped with a log line that
//   names neither file nor element; NaN positions pass.
// - STL: NaN and infinite coordinates pass.
// So each scan walks the whole file (cheap next to parsing it) and throws
// Error(BadInput) naming the file, and the element (and line, in text
// formats) where there is one. assimp then only sees files that passed, and
// only the bytes the scan read (ModelScan::files).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace shadediff {

struct ModelScan {
    // What assimp will allocate, instances counted (a glTF mesh used by three
    // nodes counts three times): the faces' triangles (n - 2 per polygon) and
    // the vertices. The memory guard looks at these before assimp runs.
    std::size_t triangles = 0;
    std::size_t vertices = 0;
    std::vector<std::string> warnings;  // "FILE[:LINE]: text"
    // Faces with fewer than 3 vertices, which `warnings` already names (PLY):
    // the mesh builder, which sees them as points and lines, does not again.
    std::size_t shortFaces = 0;
    // Every file assimp may open, by the path it will ask for: the model
    // itself and, for glTF, its external buffers. Anything else is refused.
    std::map<std::string, std::string> files;
    // STL: the facet normals are face normals by definition (and often zero);
    // the loader computes smooth normals instead (docs/scene-format.md).
    bool ignoreFileNormals = false;
    // glTF: how many materials the file defines. assimp appends a stand-in
    // of its own after them for primitives without one.
    std::size_t materials = 0;
};

// `path` names the file in messages; `bytes` is its content.
ModelScan scanPly(const std::string& path, std::string bytes);
ModelScan scanStl(const std::string& path, std::string bytes);
// glTF 2.0 JSON (.gltf, buffers as data: URIs or files beside it) or GLB
// (binary container, told apart by its "glTF" magic).
ModelScan scanGltf(const std::string& path, std::string bytes);

namespace scan {

enum class Number { Ok, Malformed, NotFinite };

// A decimal real number (C locale, as strtod reads it, no hex): NotFinite for
// "nan", "inf" and values beyond double's range; Malformed for anything else
// that is not exactly one number.
Number parseReal(const char* begin, const char* end, double* out);
// An optionally signed decimal integer that fits in long long.
bool parseInteger(const char* begin, const char* end, long long* out);
// "7", "1.5", "nan" for messages.
std::string formatNumber(double v);
// "(1, nan, 0)" for messages.
std::string formatVector(double x, double y, double z);

}  // namespace scan

}  // namespace shadediff
