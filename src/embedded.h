// Files compiled into the binary (cmake/embed.cmake): the built-in scenes with
// their meshes, and the scene JSON schema.
#pragma once

#include <cstddef>
#include <string_view>

namespace shadediff {

struct EmbeddedFile {
    const char* path;  // relative to the embedded folder, '/'-separated
    const char* data;  // bytes, NUL-terminated for convenience (not counted in size)
    std::size_t size;  // bytes
};

}  // namespace shadediff
