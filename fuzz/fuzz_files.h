// Scratch files for the fuzz targets whose entry point reads a path.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace shadediff::fuzz {

// A private folder under $TMPDIR (else /tmp), created once per process and
// removed at exit.
inline const std::string& scratchDirectory() {
    static const std::string dir = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/shadediff-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) {
            std::perror("shadediff fuzz: mkdtemp");
            std::abort();
        }
        static const std::string removeAtExit = pattern;
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(removeAtExit, ec);
        });
        return pattern;
    }();
    return dir;
}

// Replaces `path` with `bytes`; aborts if that fails (the harness's fault, not
// a finding in the product).
inline void writeScratchFile(const std::string& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) {
        std::perror(("shadediff fuzz: cannot write " + path).c_str());
        std::abort();
    }
}

}  // namespace shadediff::fuzz
