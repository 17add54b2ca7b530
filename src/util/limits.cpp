#include "src/util/limits.h"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <regex>

#include "src/util/error.h"

namespace shadediff {

std::optional<std::uint64_t> environmentCount(const char* name, bool suffixes) {
    const char* text = std::getenv(name);
    if (!text || !*text) return std::nullopt;
    static const std::regex plain("([0-9]{1,19})"), withSuffix("([0-9]{1,19})([KMGT]?)i?B?");
    std::cmatch m;
    if (!std::regex_match(text, m, suffixes ? withSuffix : plain))
        throw Error(ExitCode::Usage,
                    std::string(name) + "=\"" + text + "\": expected a whole number" +
                        (suffixes ? " of bytes, optionally with K, M, G or T (x 1024^n)" : ""));
    std::uint64_t v = std::strtoull(m[1].str().c_str(), nullptr, 10);
    const std::string unit = suffixes ? m[2].str() : "";
    const int shift = unit == "K" ? 10 : unit == "M" ? 20 : unit == "G" ? 30 : unit == "T" ? 40 : 0;
    if (shift && v > (std::numeric_limits<std::uint64_t>::max() >> shift))
        throw Error(ExitCode::Usage, std::string(name) + "=\"" + text + "\": too large");
    return v << shift;
}

std::string formatBytes(std::uint64_t bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
    double v = double(bytes);
    int u = 0;
    while (v >= 1024.0 && u < 5) {
        v /= 1024.0;
        ++u;
    }
    char buf[48];
    std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", v, units[u]);
    return buf;
}

namespace {

std::uint64_t positiveSetting(const char* name, bool suffixes, std::uint64_t fallback) {
    const std::optional<std::uint64_t> v = environmentCount(name, suffixes);
    if (!v) return fallback;
    if (*v == 0) throw Error(ExitCode::Usage, std::string(name) + "=0: the limit must be >= 1");
    return *v;
}

}  // namespace

InputLimits inputLimits() {
    InputLimits l;
    l.maxTextBytes = positiveSetting("SHADEDIFF_MAX_TEXT_BYTES", true, l.maxTextBytes);
    l.maxFileBytes = positiveSetting("SHADEDIFF_MAX_FILE_BYTES", true, l.maxFileBytes);
    l.maxJsonDepth = positiveSetting("SHADEDIFF_MAX_JSON_DEPTH", false, l.maxJsonDepth);
    return l;
}

std::size_t jsonTooDeepAt(std::string_view text, std::uint64_t maxDepth) {
    std::uint64_t depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\')
                ++i;  // the escaped character, whatever it is
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth) return i;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return std::string_view::npos;
}

std::string jsonTooDeepMessage(std::uint64_t maxDepth) {
    return "nested too deep: more than " + std::to_string(maxDepth) +
           " levels of arrays and objects (SHADEDIFF_MAX_JSON_DEPTH raises the limit)";
}

}  // namespace shadediff
