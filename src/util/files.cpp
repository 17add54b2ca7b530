#include "src/util/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "src/util/embedded.h"
#include "src/util/error.h"
#include "src/util/limits.h"

namespace shadediff {
namespace builtin {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace builtin
namespace schema {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace schema

namespace {

const EmbeddedFile* findBuiltin(const std::string& rel) {
    return findEmbedded({builtin::kFiles, builtin::kFileCount}, rel);
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool isBuiltinPath(const std::string& path) { return path.rfind(kBuiltinPrefix, 0) == 0; }

namespace {

// `path`'s bytes, at most `maxBytes` of them: more is Error(BadInput)
// "cannot read PATH: more than ..." followed by `raise` (how to raise it).
std::string readCapped(const std::string& path, std::uint64_t maxBytes, const std::string& raise) {
    if (isBuiltinPath(path)) {
        const EmbeddedFile* f = findBuiltin(path.substr(std::strlen(kBuiltinPrefix)));
        if (!f) throw Error(ExitCode::BadInput, "cannot read " + path + ": no such built-in file");
        return std::string(f->data, f->size);
    }
    const auto fail = [&path](const std::string& reason) {
        return Error(ExitCode::BadInput, "cannot read " + path + ": " + reason);
    };
    // `size`: what is known of the file's size ("120 MiB, ").
    const auto tooLarge = [&](const std::string& size) {
        return fail(size + "more than the limit of " + formatBytes(maxBytes) + raise);
    };
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw fail(std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const int error = errno;
        ::close(fd);
        throw fail(std::strerror(error));
    }
    if (S_ISDIR(st.st_mode)) {
        ::close(fd);
        throw fail("is a directory");
    }
    if (S_ISREG(st.st_mode) && std::uint64_t(st.st_size) > maxBytes) {
        ::close(fd);
        throw tooLarge(formatBytes(std::uint64_t(st.st_size)) + ", ");
    }
    std::string bytes;
    constexpr std::size_t kChunk = std::size_t(1) << 20;  // bytes read at a time
    // One allocation for a regular file: its size and room for the read that sees the end.
    if (S_ISREG(st.st_mode)) bytes.reserve(std::size_t(st.st_size) + kChunk);
    std::string reason;
    for (;;) {
        const std::size_t have = bytes.size();
        bytes.resize(have + kChunk);
        const ssize_t n = ::read(fd, bytes.data() + have, kChunk);
        if (n < 0 && errno == EINTR) {
            bytes.resize(have);
            continue;
        }
        bytes.resize(have + std::size_t(std::max<ssize_t>(n, 0)));
        if (n < 0) reason = std::strerror(errno);
        if (n <= 0) break;
        if (bytes.size() > maxBytes) {
            ::close(fd);
            throw tooLarge("");  // a device, a pipe or a growing file
        }
    }
    ::close(fd);
    if (!reason.empty()) throw fail(reason);
    return bytes;
}

}  // namespace

std::string readFile(const std::string& path) {
    return readCapped(path, inputLimits().maxFileBytes,
                      " for a model or image file; set SHADEDIFF_MAX_FILE_BYTES (bytes, e.g. 16G) "
                      "to raise it");
}

std::string readTextFile(const std::string& path) {
    return readCapped(path, inputLimits().maxTextBytes,
                      " for a text input; set SHADEDIFF_MAX_TEXT_BYTES (bytes, e.g. 256M) to "
                      "raise it");
}

bool fileExists(const std::string& path) {
    if (isBuiltinPath(path))
        return findBuiltin(path.substr(std::strlen(kBuiltinPrefix))) != nullptr;
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

// ---------------------------------------------------------------------------
// Outputs (see files.h for the rules).

namespace {

namespace fs = std::filesystem;

// Links followed before giving up, as Linux's own limit (ELOOP).
constexpr int kMaxLinks = 40;

Error writeError(const std::string& path, const std::string& reason) {
    return Error(ExitCode::BadInput, "cannot write " + path + ": " + reason);
}

// "PATH" or "PATH (link to TARGET)", for messages.
std::string describe(const std::string& path, const std::string& target) {
    return target == path ? path : path + " (link to " + target + ")";
}

std::string errnoText(int error) { return std::strerror(error); }

// N for this process's own descriptor paths: /dev/fd/N, /proc/self/fd/N,
// /proc/thread-self/fd/N, /proc/PID/fd/N with PID this process; else -1.
int ownDescriptor(const std::string& path) {
    std::string rest;
    for (const std::string& prefix :
         {std::string("/dev/fd/"), std::string("/proc/self/fd/"),
          std::string("/proc/thread-self/fd/"), "/proc/" + std::to_string(::getpid()) + "/fd/"}) {
        if (path.rfind(prefix, 0) == 0) {
            rest = path.substr(prefix.size());
            break;
        }
    }
    if (rest.empty() || rest.size() > 9) return -1;
    int fd = 0;
    for (char c : rest) {
        if (c < '0' || c > '9') return -1;
        fd = fd * 10 + (c - '0');
    }
    return fd;
}

std::string parentOf(const std::string& path) {
    const fs::path dir = fs::path(path).parent_path();
    return dir.empty() ? std::string(".") : dir.string();
}

// Writes every byte or returns the reason it could not.
std::string writeAll(int fd, std::string_view bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return errnoText(errno);
        if (n == 0) return "write made no progress";
        done += std::size_t(n);
    }
    return {};
}

void writeDescriptor(const std::string& path, const OutputTarget& target, std::string_view bytes) {
    // What the process already printed through stdio or iostreams comes first.
    if (target.descriptor == 1) {
        std::cout.flush();
        std::fflush(stdout);
    } else if (target.descriptor == 2) {
        std::cerr.flush();
        std::fflush(stderr);
    }
    const std::string reason = writeAll(target.descriptor, bytes);
    if (!reason.empty()) throw writeError(describe(path, target.path), reason);
}

void writeSpecial(const std::string& path, const OutputTarget& target, std::string_view bytes) {
    // No O_CREAT, no O_TRUNC: the thing is there and stays what it is.
    const int fd = ::open(target.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) throw writeError(describe(path, target.path), errnoText(errno));
    std::string reason = writeAll(fd, bytes);
    if (::close(fd) != 0 && reason.empty()) reason = errnoText(errno);
    if (!reason.empty()) throw writeError(describe(path, target.path), reason);
}

// Makes a directory entry durable. Filesystems that cannot sync a directory
// say EINVAL; that is not a failure of the write.
std::string syncDirectory(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return errnoText(errno);
    std::string reason;
    if (::fsync(fd) != 0 && errno != EINVAL) reason = errnoText(errno);
    ::close(fd);
    return reason;
}

void writeReplacing(const std::string& path, const OutputTarget& target, std::string_view bytes) {
    static std::atomic<unsigned long> counter{0};
    const fs::path final(target.path);
    const std::string dir = parentOf(target.path);
    // Hidden, unique within and across processes, keeping the extension.
    const std::string tmp =
        (fs::path(dir) / ("." + final.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                          "-" + std::to_string(counter++) + final.extension().string()))
            .string();
    const std::string shown = describe(path, target.path);
    // O_EXCL: never truncate a file that is not ours.
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) throw writeError(shown, errnoText(errno));
    std::string reason;
    struct stat old {};
    if (target.kind == OutputTarget::Kind::RegularFile && ::stat(target.path.c_str(), &old) == 0)
        (void)::fchmod(fd, old.st_mode & 07777);  // keep the old file's permissions
    reason = writeAll(fd, bytes);
    if (reason.empty() && ::fsync(fd) != 0) reason = errnoText(errno);
    if (::close(fd) != 0 && reason.empty()) reason = errnoText(errno);
    if (reason.empty() && ::rename(tmp.c_str(), target.path.c_str()) != 0)
        reason = errnoText(errno);
    if (!reason.empty()) {
        ::unlink(tmp.c_str());
        throw writeError(shown, reason);
    }
    reason = syncDirectory(dir);
    if (!reason.empty())
        throw writeError(shown, "written, but its directory could not be synced: " + reason);
}

}  // namespace

OutputTarget resolveOutput(const std::string& path, OutputKind kind) {
    using Kind = OutputTarget::Kind;
    if (path == "-") {
        if (kind != OutputKind::Text)
            throw Error(ExitCode::Usage,
                        "cannot write -: standard output takes text outputs only; name a file "
                        "(or /dev/stdout to stream an image)");
        return {Kind::Descriptor, "-", 1};
    }
    if (path.empty()) throw writeError(path, "empty path");
    std::string p = path;
    for (int links = 0;; ++links) {
        if (const int fd = ownDescriptor(p); fd >= 0) return {Kind::Descriptor, p, fd};
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0) {
            if (errno != ENOENT) throw writeError(describe(path, p), errnoText(errno));
            // Nothing there: its directory must exist.
            const std::string dir = parentOf(p);
            struct stat d {};
            if (::stat(dir.c_str(), &d) != 0 || !S_ISDIR(d.st_mode))
                throw writeError(describe(path, p), "no such directory " + dir);
            return {Kind::NewFile, p, -1};
        }
        if (S_ISLNK(st.st_mode)) {
            // Links under /proc (another process's descriptors) name things
            // that are not paths: open them as they are.
            if (p.rfind("/proc/", 0) == 0) return {Kind::Special, p, -1};
            if (links == kMaxLinks) throw writeError(path, "too many levels of symbolic links");
            std::error_code ec;
            const fs::path to = fs::read_symlink(p, ec);
            if (ec) throw writeError(describe(path, p), ec.message());
            p = to.is_absolute() ? to.string() : (fs::path(parentOf(p)) / to).string();
            continue;
        }
        if (S_ISDIR(st.st_mode)) throw writeError(describe(path, p), "is a directory");
        if (S_ISREG(st.st_mode)) {
            // A file its owner made read-only is not replaced, as a shell's
            // `>` would not write it (root may: access() lets it).
            if (::access(p.c_str(), W_OK) != 0 && errno == EACCES)
                throw writeError(describe(path, p), "the file is read-only");
            return {Kind::RegularFile, p, -1};
        }
        return {Kind::Special, p, -1};
    }
}

void writeOutput(const std::string& path, std::string_view bytes, OutputKind kind) {
    const OutputTarget target = resolveOutput(path, kind);
    switch (target.kind) {
        case OutputTarget::Kind::Descriptor:
            writeDescriptor(path, target, bytes);
            return;
        case OutputTarget::Kind::Special:
            writeSpecial(path, target, bytes);
            return;
        case OutputTarget::Kind::RegularFile:
        case OutputTarget::Kind::NewFile:
            writeReplacing(path, target, bytes);
            return;
    }
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
    writeOutput(path, bytes, OutputKind::Text);
}

void checkWritableLocation(const std::string& path) { resolveOutput(path, OutputKind::Text); }

std::string resolveRelative(const std::string& baseFile, const std::string& relative) {
    namespace fs = std::filesystem;
    if (isBuiltinPath(relative)) return relative;
    if (fs::path(relative).is_absolute()) return fs::path(relative).lexically_normal().string();
    if (isBuiltinPath(baseFile)) {
        fs::path base = fs::path(baseFile.substr(std::strlen(kBuiltinPrefix))).parent_path();
        return kBuiltinPrefix + (base / relative).lexically_normal().generic_string();
    }
    fs::path joined = fs::path(baseFile).parent_path() / relative;
    return joined.lexically_normal().string();
}

std::vector<BuiltinScene> builtinScenes() {
    std::vector<BuiltinScene> out;
    for (std::size_t i = 0; i < builtin::kFileCount; ++i) {
        std::string rel = builtin::kFiles[i].path;
        if (rel.find('/') != std::string::npos || !endsWith(rel, ".json")) continue;
        out.push_back({rel.substr(0, rel.size() - 5), kBuiltinPrefix + rel});
    }
    std::sort(out.begin(), out.end(),
              [](const BuiltinScene& a, const BuiltinScene& b) { return a.name < b.name; });
    return out;
}

std::optional<std::string> resolveSceneArgument(const std::string& arg) {
    if (isBuiltinPath(arg)) return fileExists(arg) ? std::optional<std::string>(arg) : std::nullopt;
    std::error_code ec;
    if (std::filesystem::exists(arg, ec)) return arg;
    std::string name = endsWith(arg, ".json") ? arg.substr(0, arg.size() - 5) : arg;
    for (const BuiltinScene& s : builtinScenes())
        if (s.name == name) return s.path;
    return std::nullopt;
}

const std::string& sceneSchemaText() {
    static const std::string text =
        embeddedText({schema::kFiles, schema::kFileCount}, "scene.schema.json", "scene schema");
    return text;
}

}  // namespace shadediff
