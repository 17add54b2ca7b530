// Running a command line from a test: its exit code and output.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace shadediff::testing_support {

struct Process {
    int code;         // exit status; -1 when killed by a signal
    std::string out;  // stdout and stderr together, or stderr alone with errOnly
};

inline Process shell(const std::string& command, bool errOnly = false) {
    const std::string cmd = command + (errOnly ? " 2>&1 >/dev/null" : " 2>&1");
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace shadediff::testing_support
