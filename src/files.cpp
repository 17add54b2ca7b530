#include "src/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/embedded.h"
#include "src/error.h"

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
    for (std::size_t i = 0; i < builtin::kFileCount; ++i)
        if (rel == builtin::kFiles[i].path) return &builtin::kFiles[i];
    return nullptr;
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool isBuiltinPath(const std::string& path) { return path.rfind(kBuiltinPrefix, 0) == 0; }

std::string readFile(const std::string& path) {
    if (isBuiltinPath(path)) {
        const EmbeddedFile* f = findBuiltin(path.substr(std::strlen(kBuiltinPrefix)));
        if (!f) throw Error(ExitCode::BadInput, "cannot read " + path + ": no such built-in file");
        return std::string(f->data, f->size);
    }
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw Error(ExitCode::BadInput, "cannot read " + path + ": is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(ExitCode::BadInput, "cannot read " + path + ": " + std::strerror(errno));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(ExitCode::BadInput, "cannot read " + path + ": read error");
    return ss.str();
}

bool fileExists(const std::string& path) {
    if (isBuiltinPath(path))
        return findBuiltin(path.substr(std::strlen(kBuiltinPrefix))) != nullptr;
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

namespace {
Error writeError(const std::string& path, const std::string& reason) {
    return Error(ExitCode::BadInput, "cannot write " + path + ": " + reason);
}
}  // namespace

void checkWritableLocation(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    if (!fs::is_directory(dir, ec)) throw writeError(path, "no such directory " + dir.string());
    if (fs::is_directory(path, ec)) throw writeError(path, "is a directory");
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
    namespace fs = std::filesystem;
    static std::atomic<unsigned long> counter{0};
    const fs::path target(path);
    // Hidden, unique within and across processes, keeping the extension.
    const fs::path tmp = target.parent_path() /
                         ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                          "-" + std::to_string(counter++) + target.extension().string());
    // O_EXCL: never truncate a file that is not ours.
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) throw writeError(path, std::strerror(errno));
    std::string reason;
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            reason = n < 0 ? std::strerror(errno) : "write made no progress";
            break;
        }
        done += std::size_t(n);
    }
    if (::close(fd) != 0 && reason.empty()) reason = std::strerror(errno);
    std::error_code ec;
    if (reason.empty()) {
        fs::rename(tmp, target, ec);
        if (ec) reason = ec.message();
    }
    if (!reason.empty()) {
        fs::remove(tmp, ec);
        throw writeError(path, reason);
    }
}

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
    static const std::string text(schema::kFiles[0].data, schema::kFiles[0].size);
    return text;
}

}  // namespace shadediff
