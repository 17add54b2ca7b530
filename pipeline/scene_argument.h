// shadediff::pipeline — the arguments most commands take: what a SCENE
// argument names (the CLI's and the Python module's), an existing scene or
// model file, else a built-in scene's name; and an image size, --size WxH.
#pragma once

#include <string>

namespace shadediff::pipeline {

// The path to load for `arg` (resolveSceneArgument, src/util/files.h). Throws
// Error(BadInput) "cannot read model ARG: no such file" for a model name
// that is not a file, and "no scene file or built-in scene \"ARG\"
// (built-in: ...)" for anything else.
std::string sceneArgumentPath(const std::string& arg);

// --size WxH (W, H >= 1, W x H at most SHADEDIFF_MAX_IMAGE_PIXELS, default
// 16384 x 16384, and the image's memory estimate within SHADEDIFF_MAX_MEMORY,
// imageMemoryProblem); throws Error(Usage) for anything else. Commands call
// it before they load or render anything.
void parseSize(const std::string& s, int& width, int& height);

}  // namespace shadediff::pipeline
