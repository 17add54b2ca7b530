// compare --aovs REF.exr: a shadediff render's AOVs (ids, depth, normals)
// lent to two images that lack them, e.g. a test image from another
// renderer drawn with `shadediff camera`'s matrices, so that compare's masks
// (coverage, edge, interior, background), attribution and per-object
// statistics apply.
#pragma once

#include <string>
#include <vector>

#include "src/frame.h"

namespace shadediff::cli {

// Reads `path` (an EXR shadediff wrote, with its id channels) and copies
// its AOVs into `ref` and `test`, replacing theirs; `objectNames` receives
// the file's object names (empty if it has none). Throws Error(BadInput)
// when the file has no ids, Error(SizeMismatch) when its size is not the
// images'.
void lendAovs(const std::string& path, Frame& ref, Frame& test,
              std::vector<std::string>& objectNames);

}  // namespace shadediff::cli
