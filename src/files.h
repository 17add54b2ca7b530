// Reading the files a scene names, from disk or from the built-in scenes
// compiled into the binary. A built-in file has a virtual path "builtin:REL",
// REL relative to the project's scenes/ folder; relative paths inside a
// built-in scene resolve to other built-in files, so the binary works anywhere.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shadediff {

inline constexpr const char* kBuiltinPrefix = "builtin:";

bool isBuiltinPath(const std::string& path);

// The whole file as bytes. Throws Error(BadInput) "cannot read PATH: reason".
std::string readFile(const std::string& path);
bool fileExists(const std::string& path);

// Writes `bytes` to `path` atomically: a temporary ".NAME.tmp-PID-N.EXT"
// beside it (created with O_EXCL, every write checked), then a rename. On
// failure nothing is left and an existing file is untouched; throws
// Error(BadInput) "cannot write PATH: reason".
void writeFileAtomically(const std::string& path, std::string_view bytes);

// Throws what writeFileAtomically would for a missing directory or a
// directory in the way, before any work is done.
void checkWritableLocation(const std::string& path);

// `relative` as seen from the folder holding `baseFile` (absolute paths and
// "builtin:" paths are returned as they are). The result is normalised.
std::string resolveRelative(const std::string& baseFile, const std::string& relative);

struct BuiltinScene {
    std::string name;  // e.g. "gouraud-highlight"
    std::string path;  // e.g. "builtin:gouraud-highlight.json"
};
// Every scenes/*.json compiled into the binary, sorted by name.
std::vector<BuiltinScene> builtinScenes();

// A scene argument as the CLI takes it: an existing file path wins; otherwise
// the name of a built-in scene (with or without ".json"); otherwise nullopt.
std::optional<std::string> resolveSceneArgument(const std::string& arg);

// The JSON schema of scene files (src/scene.schema.json, embedded).
const std::string& sceneSchemaText();

}  // namespace shadediff
