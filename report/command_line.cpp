#include "report/command_line.h"

namespace shadediff::report {

std::string commandLineText(int argc, const char* const* argv) {
    std::string line;
    for (int i = 0; i < argc; ++i) {
        std::string a = i == 0 ? "shadediff" : argv[i];
        if (a.empty() || a.find_first_of(" \t'\"\\$") != std::string::npos) {
            std::string quoted = "'";
            for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
            a = quoted + "'";
        }
        line += (i ? " " : "") + a;
    }
    return line;
}

}  // namespace shadediff::report
