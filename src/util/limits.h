// Limits on what shadediff reads from users' files, in one place
// (docs/scene-format.md, "Limits", lists them all and how to raise them).
// The scene's own limits (image pixels, memory) are LoadOptions fields
// (scene_loader.h); the limits here guard every parser of user text
// before it starts: how many bytes a text input may have and how deeply a
// JSON document may nest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace shadediff {

// Default InputLimits::maxTextBytes: 64 MiB. The largest text shadediff
// ships (the suite manifest, the biggest built-in scene) is under 20 KiB.
inline constexpr std::uint64_t kDefaultMaxTextBytes = std::uint64_t(64) << 20;
// Default InputLimits::maxFileBytes: 4 GiB. A model of kMaxModelElements
// (2^26) triangles is 3.2 GiB as binary STL, the largest of the formats.
inline constexpr std::uint64_t kDefaultMaxFileBytes = std::uint64_t(4) << 30;
// Default InputLimits::maxJsonDepth: arrays and objects inside each other.
// Scene files and manifests nest at most 5 deep, glTF files about 8.
inline constexpr std::uint64_t kDefaultMaxJsonDepth = 256;

struct InputLimits {
    // Most bytes of a text input: a scene file, a suite manifest or result,
    // a material library, a shader. A regular file is measured before it is
    // read; a device or FIFO (a link to /dev/zero) is read up to the limit.
    // Environment: SHADEDIFF_MAX_TEXT_BYTES (bytes, K/M/G/T suffixes).
    std::uint64_t maxTextBytes = kDefaultMaxTextBytes;
    // Most bytes of a model file (OBJ, PLY, STL, glTF and its buffers) or an
    // image file, which are read whole before they are parsed: measured before
    // reading, so a file too large is refused before anything is allocated.
    // Environment: SHADEDIFF_MAX_FILE_BYTES (bytes, K/M/G/T suffixes).
    std::uint64_t maxFileBytes = kDefaultMaxFileBytes;
    // Most levels of arrays and objects in any JSON document read from a
    // user (scene, manifest, suite.json, glTF). Checked on the text before
    // it is parsed, in constant memory. Environment: SHADEDIFF_MAX_JSON_DEPTH.
    std::uint64_t maxJsonDepth = kDefaultMaxJsonDepth;
};

// The defaults with the environment's overrides, read at each call (cheap).
// Throws Error(Usage) naming the variable when its value is not a number
// >= 1.
InputLimits inputLimits();

// `name`'s value as a count, with an optional K, M, G or T (powers of 1024)
// when `suffixes`; nullopt when unset or empty. Throws Error(Usage) naming
// the variable and its value when it is not such a number.
std::optional<std::uint64_t> environmentCount(const char* name, bool suffixes);

// "1.5 GiB", "320 MiB", "12 KiB", "100 bytes".
std::string formatBytes(std::uint64_t bytes);

// The byte offset of the first '[' or '{' in JSON `text` that opens more
// than `maxDepth` levels (strings skipped, escapes honoured), or npos when
// none does. Linear, constant memory; for any text, valid JSON or not.
std::size_t jsonTooDeepAt(std::string_view text, std::uint64_t maxDepth);

// The message for such a place: "nested too deep: more than N levels of
// arrays and objects (SHADEDIFF_MAX_JSON_DEPTH raises the limit)".
std::string jsonTooDeepMessage(std::uint64_t maxDepth);

}  // namespace shadediff
