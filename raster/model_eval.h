// The shading model's stability cases evaluated in GLSL on the GL context: a
// compute shader runs the very model.glsl the renderers use, once per case,
// and writes the colours back (shadediff stability's third column).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "raster/rasterizer.h"
#include "src/shading/stability.h"

namespace shadediff::raster {

// One colour per case, in order. Inputs are rounded to float on upload.
// Throws Error(RenderFailure) when no context can be made or the shader fails.
std::vector<glm::vec3> evaluateCasesGlsl(const std::vector<shading::ModelCase>& cases,
                                         Backend backend);

}  // namespace shadediff::raster
