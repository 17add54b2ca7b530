// A fresh folder for one test, and whole-file reads and writes: what every
// test that writes files uses, so none writes outside the system temp folder.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <system_error>

namespace shadediff::testing {

namespace fs = std::filesystem;

// A fresh, empty folder under the system temp folder (mode 0755, so that an
// unprivileged child process can reach it), removed with everything in it,
// read-only subfolders included. `tag` names the test file in the folder's
// name, so a leftover says whose it is.
class TempDir {
public:
    explicit TempDir(const std::string& tag = "test") {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() / ("shadediff-" + tag + "-" + std::to_string(::getpid()) +
                                             "-" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
        fs::permissions(path_, fs::perms(0755));
    }
    ~TempDir() {
        std::error_code ignored;
        fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ignored);
        for (const auto& e : fs::recursive_directory_iterator(path_, ignored))
            if (e.is_directory(ignored) && !e.is_symlink(ignored))
                fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ignored);
        fs::remove_all(path_, ignored);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    // The path of `relative` in the folder, as given (nothing is created).
    std::string file(const std::string& relative) const { return (path_ / relative).string(); }
    // The same with "." and ".." resolved lexically (links are not followed).
    std::string path(const std::string& relative) const {
        return (path_ / relative).lexically_normal().string();
    }
    // Writes `bytes` to `relative`, creating its folders; returns its path.
    std::string write(const std::string& relative, const std::string& bytes) const {
        const fs::path to = path_ / relative;
        fs::create_directories(to.parent_path());
        std::ofstream(to, std::ios::binary) << bytes;
        return to.string();
    }
    // Names in `sub` (hidden ones included): a leftover temporary shows here.
    std::set<std::string> entries(const std::string& sub = "") const {
        std::set<std::string> out;
        for (const auto& e : fs::directory_iterator(sub.empty() ? path_ : path_ / sub))
            out.insert(e.path().filename().string());
        return out;
    }

private:
    fs::path path_;
};

inline std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace shadediff::testing
