// Wavefront OBJ + MTL through tinyobjloader, with the checks tinyobjloader
// leaves to its caller: non-finite positions and out-of-range indices are
// errors naming the file and line; missing normals are computed from
// area-weighted face normals, respecting smoothing groups. A face that names
// a normal or texture coordinate index when the file defines none (before
// it) loads as tinyobjloader and Blender load it: that index is dropped, with
// one warning per attribute naming the first such line; an index past the
// end of normals that do exist stays an error. The pieces: obj_parts.h.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "src/scene/scene.h"

namespace shadediff {

// Mesh::materials value of a face that named no (known) material.
inline constexpr std::uint32_t kNoMaterial = 0xFFFFFFFFu;

struct ObjMesh {
    Mesh mesh;                            // object space; materials index into `materials`
    std::vector<Material> materials;      // from the MTL files, in file order
    std::vector<std::string> warnings;    // "FILE:LINE: text" (line 0 when unknown)
    std::size_t degenerateTriangles = 0;  // zero-area faces left out of normal averaging
};

// `path` may be a disk path or a "builtin:" path (files.h). Polygons are
// triangulated. Smoothing: faces with the file's own normals keep them;
// otherwise faces in the same non-zero smoothing group share averaged
// normals, `s off`/`s 0` faces are faceted, and a file with no `s` statement
// at all is treated as one smooth group (most scanned meshes have none).
// `checkTriangles`, when given, is called with the number of triangles the
// file's faces make (from a scan of its lines) before the mesh is parsed and
// built, so a caller can refuse a mesh too large for memory by throwing.
ObjMesh loadObj(const std::string& path,
                const std::function<void(std::size_t triangles)>& checkTriangles = {});

// The materials of one MTL file (disk or "builtin:" path), in file order,
// with the same checks and warnings as an OBJ's mtllib (appended to
// `warnings`). Used by scene files' top-level "mtllib".
std::vector<Material> loadMtl(const std::string& path, std::vector<std::string>& warnings);

}  // namespace shadediff
