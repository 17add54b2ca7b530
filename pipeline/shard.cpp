#include "pipeline/shard.h"

#include <algorithm>

#include <cstdlib>
#include <optional>
#include <regex>

#include "src/util/error.h"

namespace shadediff::pipeline {
namespace {

// A whole number of an environment variable, or nullopt when unset.
std::optional<int> environmentInt(const char* name) {
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (*end || n < 0 || n > 1000000)
        throw Error(ExitCode::Usage, std::string(name) + "=\"" + v + "\": expected a whole number");
    return int(n);
}

}  // namespace

Shard chooseShard(const std::string& flag) {
    Shard s;
    if (!flag.empty()) {
        static const std::regex form("([0-9]{1,6})/([0-9]{1,6})");
        std::smatch m;
        if (!std::regex_match(flag, m, form))
            throw Error(ExitCode::Usage, "--shard \"" + flag + "\": expected I/N, e.g. 2/4");
        s.index = std::stoi(m[1]);
        s.count = std::stoi(m[2]);
    } else {
        const std::optional<int> count = environmentInt("SLURM_ARRAY_TASK_COUNT");
        const std::optional<int> id = environmentInt("SLURM_ARRAY_TASK_ID");
        if (!count || !id) return s;
        const int min = environmentInt("SLURM_ARRAY_TASK_MIN").value_or(0);
        s.index = *id - min + 1;
        s.count = *count;
    }
    if (s.count < 1 || s.index < 1 || s.index > s.count)
        throw Error(ExitCode::Usage,
                    "--shard " + std::to_string(s.index) + "/" + std::to_string(s.count) +
                        (flag.empty() ? " (from Slurm's SLURM_ARRAY_TASK_*)" : "") +
                        ": expected I/N with 1 <= I <= N");
    return s;
}

std::string describeShards(const std::vector<int>& shards) {
    std::vector<int> s = shards;
    std::sort(s.begin(), s.end());
    std::string out;
    for (std::size_t i = 0; i < s.size();) {
        std::size_t j = i;
        while (j + 1 < s.size() && s[j + 1] == s[j] + 1) ++j;
        if (!out.empty()) out += ", ";
        out += std::to_string(s[i]);
        if (j > i) out += (j == i + 1 ? ", " : "-") + std::to_string(s[j]);
        i = j + 1;
    }
    return out;
}

}  // namespace shadediff::pipeline
