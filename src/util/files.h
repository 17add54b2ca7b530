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
// For model and image files, whose callers check that they are regular files
// and budget their memory (scene_loader.h, LoadOptions::maxMemoryBytes): at
// most InputLimits::maxFileBytes (src/util/limits.h), checked as
// readTextFile checks its limit, before anything is read.
std::string readFile(const std::string& path);
// The same for a text input (a scene, a manifest, suite.json, a material
// library, a shader): more than InputLimits::maxTextBytes (src/util/limits.h) is
// Error(BadInput) naming the limit, found before reading a regular file and
// after reading that much of a device or FIFO (a link to /dev/zero ends).
std::string readTextFile(const std::string& path);
bool fileExists(const std::string& path);

// ---------------------------------------------------------------------------
// Outputs. Every file shadediff writes (text, JSON, images, heatmaps, plots)
// goes through writeOutput, which never destroys what a path names:
// - "-" is standard output, for text outputs (OutputKind::Text).
// - A symbolic link is written through to its final target (links to links
//   are followed, up to 40); the link itself is kept. A dangling link creates
//   its target, as a shell's `>` does, when the target's directory exists.
// - The process's own descriptors, /dev/stdout, /dev/stderr, /dev/fd/N and
//   /proc/self/fd/N (also reached through a link), are written to the open
//   descriptor itself: the bytes join that stream where it stands.
// - A FIFO, a device or another file that is not regular is opened for
//   writing (no create, no truncate) and written directly: no temporary, no
//   rename. A FIFO waits for its reader, as any writer does.
// - A directory (or a link to one) is an error; nothing is written.
// - A regular file, or a new one: a temporary ".NAME.tmp-PID-N.EXT" in the
//   same directory as the (link's) target, created with O_EXCL and the old
//   file's permission bits, every write checked, fsync, rename onto the
//   target, then fsync of the directory. On any failure (a full disk, a
//   read-only directory) the temporary is removed and the old file is left
//   byte for byte as it was. A hard-linked target gets a new inode: its other
//   names keep the old contents.
// Errors: Error(BadInput) "cannot write PATH: reason" (PATH as given, with
// " (link to TARGET)" when a link was followed); "-" for a binary output is
// Error(Usage).

// What an output holds; it decides what "-" means.
enum class OutputKind {
    Text,    // "-" is standard output
    Binary,  // images: "-" is refused (use /dev/stdout to stream one)
};

// Where writeOutput would put a path's bytes, resolved now.
struct OutputTarget {
    enum class Kind {
        Descriptor,   // an open descriptor of this process: `descriptor`
        Special,      // FIFO, device, socket, /proc link: opened and written
        RegularFile,  // an existing regular file: replaced atomically
        NewFile,      // nothing there yet: created atomically
    };
    Kind kind = Kind::NewFile;
    std::string path;     // the final target ("-" for standard output)
    int descriptor = -1;  // for Kind::Descriptor: 1 for "-" and /dev/stdout
};

// Resolves `path` as writeOutput does, without writing anything; throws what
// writeOutput would for a directory, a missing directory, a link loop or "-"
// for a binary output. Lets a command fail before a long render.
OutputTarget resolveOutput(const std::string& path, OutputKind kind = OutputKind::Text);

// Writes `bytes` to `path` by the rules above.
void writeOutput(const std::string& path, std::string_view bytes,
                 OutputKind kind = OutputKind::Text);

// The names earlier code calls: writeFileAtomically is writeOutput for a
// text output; checkWritableLocation is resolveOutput for a text output.
void writeFileAtomically(const std::string& path, std::string_view bytes);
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

// The JSON schema of scene files (src/load/scene.schema.json, embedded).
const std::string& sceneSchemaText();

}  // namespace shadediff
