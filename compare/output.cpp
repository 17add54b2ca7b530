#include "compare/output.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "src/error.h"

namespace shadediff::compare::detail {

namespace fs = std::filesystem;

namespace {
Error writeError(const std::string& path, const std::string& reason) {
    return Error(ExitCode::BadInput, "cannot write " + path + ": " + reason);
}
}  // namespace

void checkOutputDirectory(const std::string& path) {
    std::error_code ec;
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    if (!fs::is_directory(dir, ec)) throw writeError(path, "no such directory " + dir.string());
    if (fs::is_directory(path, ec)) throw writeError(path, "is a directory");
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
    static std::atomic<unsigned long> counter{0};
    const fs::path target(path);
    // ".NAME.tmp-PID-COUNTER.EXT": hidden, unique, keeping the extension.
    std::string name = ".";
    name += target.filename().string();
    name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    name += target.extension().string();
    const fs::path tmp = target.parent_path() / name;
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

}  // namespace shadediff::compare::detail
