// Internal to shadediff::compare: atomic file output, as src/frame.cpp does
// it for frames (a temporary beside the target, renamed onto it).
#pragma once

#include <string>
#include <string_view>

namespace shadediff::compare::detail {

// Writes `bytes` to a hidden temporary beside `path` and renames it onto
// `path`. On any failure nothing is left behind and an existing file is kept.
// Throws Error(BadInput) "cannot write PATH: reason".
void writeFileAtomically(const std::string& path, std::string_view bytes);

// Throws Error(BadInput) "cannot write PATH: ..." when the directory of
// `path` does not exist or `path` is a directory.
void checkOutputDirectory(const std::string& path);

}  // namespace shadediff::compare::detail
