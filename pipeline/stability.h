// shadediff::pipeline — the shading model at its extremes (`shadediff
// stability`): each case of src/shading/stability.h in float, double and
// GLSL, with what the table and its JSON (schema shadediff-stability/1) say.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "raster/rasterizer.h"
#include "src/scene/scene.h"
#include "src/shading/stability.h"

namespace shadediff::pipeline {

// Relative error below which float output cannot differ visibly: a quarter
// of an 8-bit step (1/255) at full intensity.
inline constexpr double kFloatEnough = 1e-3;

struct StabilityRow {
    shading::ModelCase modelCase;
    glm::dvec3 dbl{0}, flt{0}, glsl{0};  // the model's result in each
    double floatError = 0;               // relativeError(float, double)
    bool haveGlsl = false;               // the GLSL column exists (a context was made)
    double glslError = 0;                // relativeError(GLSL, double) when haveGlsl
    bool nonFinite = false;              // any of the three is NaN or infinite
    // GLSL beyond float rounding: more than the case's float bound and more
    // than 10x what C++ float gets on the same inputs.
    bool finding = false;
};

struct StabilityResult {
    std::vector<StabilityRow> rows;  // extremeCases(), then the scene's cases
    std::string glslError;           // why the GLSL column is missing; empty when it is there
    std::string floatLimit;          // the first specular-exponent case over kFloatEnough
                                     // ("ns = 1e30 (float/double 0.12)"), or empty
    int findings = 0;                // rows with `finding`
};

// The extreme cases and, with `scene`, its materials and lights at their
// extremes; GLSL through `backend` (its failure is kept, not thrown).
StabilityResult stability(const Scene* scene, raster::Backend backend);

// The JSON `stability --json` writes.
nlohmann::json stabilityJson(const StabilityResult& result);

}  // namespace shadediff::pipeline
