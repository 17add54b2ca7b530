#include "cli/common.h"

#include <iostream>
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

void parseSize(const std::string& s, int& width, int& height) {
    static const std::regex re("([0-9]{1,7})x([0-9]{1,7})");
    std::smatch m;
    if (!std::regex_match(s, m, re) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1)
        throw Error(ExitCode::Usage, "--size: expected WxH with W, H >= 1, got \"" + s + "\"");
    const std::uint64_t limit = withEnvironmentLimits().maxImagePixels;
    const std::uint64_t pixels = std::stoull(m[1]) * std::stoull(m[2]);
    if (pixels > limit)
        throw Error(ExitCode::Usage,
                    "--size " + s + ": " + std::to_string(pixels) +
                        " pixels is more than the limit of " + std::to_string(limit) + " pixels" +
                        (limit == kDefaultMaxImagePixels ? " (16384 x 16384)" : "") +
                        "; set SHADEDIFF_MAX_IMAGE_PIXELS to raise it");
    width = std::stoi(m[1]);
    height = std::stoi(m[2]);
}

}  // namespace shadediff::cli
