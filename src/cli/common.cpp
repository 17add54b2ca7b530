#include "src/cli/common.h"

#include <iostream>

#include "src/error.h"
#include "src/files.h"
#include "src/scene_loader.h"

namespace shadediff::cli {

Scene loadSceneArgument(const std::string& arg) {
    std::optional<std::string> path = resolveSceneArgument(arg);
    if (!path) {
        std::string names;
        for (const BuiltinScene& s : builtinScenes()) names += (names.empty() ? "" : ", ") + s.name;
        throw Error(ExitCode::BadInput,
                    "no scene file or built-in scene \"" + arg + "\" (built-in: " + names + ")");
    }
    Scene scene = loadScene(*path);
    for (const std::string& w : scene.warnings) std::cerr << "shadediff: warning: " << w << "\n";
    return scene;
}

}  // namespace shadediff::cli
