#include "cli/idiff_flags.h"

#include <map>

namespace shadediff::cli {

std::vector<std::string> translateIdiffFlags(int argc, char** argv) {
    static const std::map<std::string, std::string> kAliases = {
        {"-fail", "--fail"},
        {"-failpercent", "--fail-percent"},
        {"-hardfail", "--hard-fail"},
        {"-warn", "--warn"},
        {"-warnpercent", "--warn-percent"},
        {"-hardwarn", "--hard-warn"},
        {"-abs", "--abs"},
        {"-scale", "--scale"},
        {"-od", "--diff-nonzero-only"},
    };
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] != "compare") return args;
    for (std::size_t i = 1; i < args.size(); ++i) {
        if (args[i] == "--") break;  // what follows is file names
        if (auto it = kAliases.find(args[i]); it != kAliases.end()) args[i] = it->second;
    }
    return args;
}

}  // namespace shadediff::cli
