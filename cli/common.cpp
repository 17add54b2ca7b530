#include "cli/common.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <regex>

#include "src/error.h"
#include "src/files.h"
#include "src/model_loader.h"
#include "src/scene_loader.h"

namespace shadediff::cli {

Scene loadSceneArgument(const std::string& arg, const LoadOptions& options) {
    std::optional<std::string> path = resolveSceneArgument(arg);
    if (!path && modelFormatOf(arg))
        throw Error(ExitCode::BadInput, "cannot read model " + arg + ": no such file");
    if (!path) {
        std::string names;
        for (const BuiltinScene& s : builtinScenes()) names += (names.empty() ? "" : ", ") + s.name;
        throw Error(ExitCode::BadInput,
                    "no scene file or built-in scene \"" + arg + "\" (built-in: " + names + ")");
    }
    Scene scene = loadScene(*path, withEnvironmentLimits(options));
    for (const std::string& w : scene.warnings) std::cerr << "shadediff: warning: " << w << "\n";
    return scene;
}

namespace {
std::string& storedCommandLine() {
    static std::string line;
    return line;
}
}  // namespace

void setCommandLine(int argc, char** argv) {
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
    storedCommandLine() = line;
}

const std::string& commandLine() { return storedCommandLine(); }

CLI::Validator namedValues(const std::vector<std::pair<std::string, long long>>& names) {
    std::string list, description;
    for (const auto& [name, value] : names) {
        list += (list.empty() ? "" : ", ") + name;
        description += (description.empty() ? "{" : ",") + name;
    }
    description += "}";
    return CLI::Validator(
        [names, list](std::string& s) -> std::string {
            for (const auto& [name, value] : names)
                if (s == name) {
                    s = std::to_string(value);  // what CLI11 converts into the enum
                    return {};
                }
            return "\"" + s + "\" is not one of " + list;
        },
        description);
}

CLI::Validator numberIn(double lo, double hi, bool openLow, bool allowInfinity) {
    char range[96];
    const double big = std::numeric_limits<double>::max();
    if (hi == big)
        std::snprintf(range, sizeof range, "%s%g", openLow ? ">" : ">=", lo);
    else if (lo == -big)
        std::snprintf(range, sizeof range, "<=%g", hi);
    else
        std::snprintf(range, sizeof range, "%s%g..%g]", openLow ? "(" : "[", lo, hi);
    const std::string description = lo == -big && hi == big ? "NUMBER" : std::string(range);
    return CLI::Validator(
        [=](std::string& s) -> std::string {
            const char* begin = s.c_str();
            char* end = nullptr;
            const double x = std::strtod(begin, &end);
            if (s.empty() || end != begin + s.size() ||
                std::isspace(static_cast<unsigned char>(s[0])))
                return "expected a number, got \"" + s + "\"";
            if (std::isnan(x)) return "expected a number, got " + s;
            if (std::isinf(x)) {
                if (!allowInfinity) return "must be finite, got " + s;
                if (x > 0 ? hi < big : lo > -big) return "must be " + description + ", got " + s;
                return {};
            }
            if (x < lo || (openLow && x == lo) || x > hi)
                return "must be " + description + ", got " + s;
            return {};
        },
        description);
}

CLI::Validator positiveNumber() {
    return numberIn(0.0, std::numeric_limits<double>::max(), /*openLow=*/true);
}

CLI::Validator nonNegativeNumber(bool allowInfinity) {
    return numberIn(0.0, std::numeric_limits<double>::max(), false, allowInfinity);
}

CLI::Validator finiteNumber() {
    return numberIn(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
}

void parseSize(const std::string& s, int& width, int& height) {
    static const std::regex re("([0-9]{1,7})x([0-9]{1,7})");
    const LoadOptions limits = withEnvironmentLimits();
    std::smatch m;
    if (!std::regex_match(s, m, re) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1)
        throw Error(ExitCode::Usage, "--size: expected WxH with W, H >= 1, got \"" + s + "\"");
    const std::uint64_t limit = limits.maxImagePixels;
    const std::uint64_t pixels = std::stoull(m[1]) * std::stoull(m[2]);
    if (pixels > limit)
        throw Error(ExitCode::Usage,
                    "--size " + s + ": " + std::to_string(pixels) +
                        " pixels is more than the limit of " + std::to_string(limit) + " pixels" +
                        (limit == kDefaultMaxImagePixels ? " (16384 x 16384)" : "") +
                        "; set SHADEDIFF_MAX_IMAGE_PIXELS to raise it");
    width = std::stoi(m[1]);
    height = std::stoi(m[2]);
    if (const std::string problem = imageMemoryProblem(width, height, limits); !problem.empty())
        throw Error(ExitCode::Usage, "--size " + s + ": " + problem);
}

}  // namespace shadediff::cli
