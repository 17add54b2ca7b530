// Scene files (JSON, version 1; src/scene.schema.json, docs/scene-format.md):
// parse, validate against the schema, check what a schema cannot say, build
// every object's world-space mesh.
#pragma once

#include <string>

#include "src/scene.h"

namespace shadediff {

// How a scene is built from its file, beyond what the file says.
struct LoadOptions {
    // The tessellation knob: multiplies every procedural primitive's
    // tessellation count (sphere segments and rings, plane subdivisions,
    // cylinder and torus segments and rings, teapot level), each rounded to the
    // nearest integer and kept at its minimum (sphere 3 x 2, torus 3 x 3,
    // cylinder 3, plane and teapot 1). 1 = as written; > 0. Meshes from OBJ
    // files and cubes are not affected.
    double tessellation = 1.0;
};

// `path`: a disk path or a "builtin:" path (files.h). Throws Error(BadInput)
// with file, line and column of the first problem; warnings go to
// Scene::warnings.
Scene loadScene(const std::string& path, const LoadOptions& options = {});

// The same from text already in memory; `path` names it in messages and
// anchors relative paths.
Scene loadSceneFromText(const std::string& path, const std::string& text,
                        const LoadOptions& options = {});

// `count` scaled by the tessellation knob: round(count * factor), at least `minimum`.
int scaledTessellation(int count, double factor, int minimum);

// Most triangles one object may have (memory guard: about 3 GiB of mesh).
inline constexpr std::size_t kMaxObjectTriangles = std::size_t(1) << 26;

}  // namespace shadediff
