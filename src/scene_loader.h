// Scene files (JSON, version 1; src/scene.schema.json, docs/scene-format.md):
// parse, validate against the schema, check what a schema cannot say, build
// every object's world-space mesh.
#pragma once

#include <string>

#include "src/scene.h"

namespace shadediff {

// `path`: a disk path or a "builtin:" path (files.h). Throws Error(BadInput)
// with file, line and column of the first problem; warnings go to
// Scene::warnings.
Scene loadScene(const std::string& path);

// The same from text already in memory; `path` names it in messages and
// anchors relative paths.
Scene loadSceneFromText(const std::string& path, const std::string& text);

// Most triangles one object may have (memory guard: about 3 GiB of mesh).
inline constexpr std::size_t kMaxObjectTriangles = std::size_t(1) << 26;

}  // namespace shadediff
