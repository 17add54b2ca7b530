#include "cli/commands.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>

#include "pipeline/scene_argument.h"
#include "report/command_line.h"
#include "src/load/scene_loader.h"

namespace shadediff::cli {

Scene loadSceneArgument(const std::string& arg, const LoadOptions& options) {
    const std::string path = pipeline::sceneArgumentPath(arg);
    Scene scene = loadScene(path, withEnvironmentLimits(options));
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
    storedCommandLine() = report::commandLineText(argc, argv);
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

}  // namespace shadediff::cli
