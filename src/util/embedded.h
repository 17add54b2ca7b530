// Files compiled into the binary (cmake/embed.cmake): the built-in scenes with
// their meshes, the JSON schemas, the shading model's GLSL, validate's shaders
// and the report templates. Each embedding defines, in its own namespace,
//   extern const EmbeddedFile kFiles[]; extern const std::size_t kFileCount;
// and is read through the one lookup below.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace shadediff {

struct EmbeddedFile {
    const char* path;  // relative to the embedded folder, '/'-separated
    const char* data;  // bytes, NUL-terminated for convenience (not counted in size)
    std::size_t size;  // bytes
};

// The file at `path` (relative, '/'-separated) among `files`, or nullptr.
const EmbeddedFile* findEmbedded(std::span<const EmbeddedFile> files, std::string_view path);

// Its bytes. A file the build did not embed is the build's fault, not the
// user's: Error(RenderFailure) "OWNER: PATH is not embedded".
std::string embeddedText(std::span<const EmbeddedFile> files, std::string_view path,
                         std::string_view owner);

}  // namespace shadediff
