#include "pipeline/scene_argument.h"

#include <optional>
#include <regex>

#include "src/load/scene_loader.h"
#include "src/mesh/model_loader.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::pipeline {

std::string sceneArgumentPath(const std::string& arg) {
    const std::optional<std::string> path = resolveSceneArgument(arg);
    if (path) return *path;
    if (modelFormatOf(arg))
        throw Error(ExitCode::BadInput, "cannot read model " + arg + ": no such file");
    std::string names;
    for (const BuiltinScene& s : builtinScenes()) names += (names.empty() ? "" : ", ") + s.name;
    throw Error(ExitCode::BadInput,
                "no scene file or built-in scene \"" + arg + "\" (built-in: " + names + ")");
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

}  // namespace shadediff::pipeline
