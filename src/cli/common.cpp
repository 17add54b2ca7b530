#include "src/cli/common.h"

#include <iostream>
#include <regex>

#include "src/error.h"
#include "src/files.h"
#include "src/scene_loader.h"

namespace shadediff::cli {

Scene loadSceneArgument(const std::string& arg, const LoadOptions& options) {
    std::optional<std::string> path = resolveSceneArgument(arg);
    if (!path) {
        std::string names;
        for (const BuiltinScene& s : builtinScenes()) names += (names.empty() ? "" : ", ") + s.name;
        throw Error(ExitCode::BadInput,
                    "no scene file or built-in scene \"" + arg + "\" (built-in: " + names + ")");
    }
    Scene scene = loadScene(*path, options);
    for (const std::string& w : scene.warnings) std::cerr << "shadediff: warning: " << w << "\n";
    return scene;
}

void parseSize(const std::string& s, int& width, int& height) {
    static const std::regex re("([0-9]{1,5})x([0-9]{1,5})");
    std::smatch m;
    if (!std::regex_match(s, m, re) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1 ||
        std::stoi(m[1]) > 16384 || std::stoi(m[2]) > 16384)
        throw Error(ExitCode::Usage,
                    "--size: expected WxH with 1 <= W, H <= 16384, got \"" + s + "\"");
    width = std::stoi(m[1]);
    height = std::stoi(m[2]);
}

}  // namespace shadediff::cli
