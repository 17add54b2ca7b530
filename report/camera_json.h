// shadediff::report — `shadediff camera`: the view of a scene as matrices and
// pixel conventions (schema shadediff-camera/1), so that another renderer can
// draw the very image shadediff compares against (one function in core,
// makeCameraModel, makes the GL matrices and the primary rays).
#pragma once

#include <string>

#include "src/scene/scene.h"

namespace shadediff::report {

// The document's text (indented JSON, a newline at the end) for `scene`'s
// camera at width x height pixels.
std::string cameraJson(const Scene& scene, int width, int height);

}  // namespace shadediff::report
