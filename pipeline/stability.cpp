#include "pipeline/stability.h"

#include <cmath>
#include <cstdio>

#include "raster/model_eval.h"
#include "src/util/error.h"

namespace shadediff::pipeline {
namespace {

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

StabilityRow row(const shading::ModelCase& c, const std::vector<glm::vec3>& glsl, std::size_t i) {
    StabilityRow r;
    r.modelCase = c;
    r.dbl = shading::evaluateDouble(c);
    r.flt = glm::dvec3(shading::evaluateFloat(c));
    r.floatError = shading::relativeError(r.flt, r.dbl);
    r.haveGlsl = i < glsl.size();
    r.glsl = r.haveGlsl ? glm::dvec3(glsl[i]) : glm::dvec3(0.0);
    r.glslError = r.haveGlsl ? shading::relativeError(r.glsl, r.dbl) : 0.0;
    r.nonFinite = !finite(r.dbl) || !finite(r.flt) || (r.haveGlsl && !finite(r.glsl));
    r.finding = r.haveGlsl && r.glslError > std::max(c.floatBound, 10.0 * r.floatError);
    return r;
}

}  // namespace

StabilityResult stability(const Scene* scene, raster::Backend backend) {
    std::vector<shading::ModelCase> cases = shading::extremeCases();
    if (scene)
        for (shading::ModelCase& c : shading::sceneCases(*scene)) cases.push_back(std::move(c));
    StabilityResult result;
    std::vector<glm::vec3> glsl;
    try {
        glsl = raster::evaluateCasesGlsl(cases, backend);
    } catch (const Error& e) {
        result.glslError = e.what();  // the C++ columns still stand
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
        StabilityRow r = row(cases[i], glsl, i);
        result.findings += r.finding;
        // The specular exponent rows say where float stops being enough.
        if (r.modelCase.name.rfind("ns = ", 0) == 0 && r.floatError > kFloatEnough &&
            result.floatLimit.empty()) {
            char e[32];
            std::snprintf(e, sizeof e, "%.3g", r.floatError);
            result.floatLimit = r.modelCase.name + " (float/double " + e + ")";
        }
        result.rows.push_back(std::move(r));
    }
    return result;
}

nlohmann::json stabilityJson(const StabilityResult& result) {
    nlohmann::json rows = nlohmann::json::array();
    for (const StabilityRow& r : result.rows) {
        const glm::dvec3 d = r.dbl, f = r.flt, g = r.glsl;
        rows.push_back(
            {{"case", r.modelCase.name},
             {"behaviour", r.modelCase.behaviour},
             {"double", {d.x, d.y, d.z}},
             {"float", {f.x, f.y, f.z}},
             {"glsl", r.haveGlsl ? nlohmann::json{g.x, g.y, g.z} : nlohmann::json()},
             {"float_vs_double", r.floatError},
             {"glsl_vs_double", r.haveGlsl ? nlohmann::json(r.glslError) : nlohmann::json()},
             {"float_bound", r.modelCase.floatBound},
             {"non_finite", r.nonFinite},
             {"glsl_beyond_float_rounding", r.finding}});
    }
    return {{"schema", "shadediff-stability/1"},
            {"glsl_available", result.glslError.empty()},
            {"glsl_error", result.glslError},
            {"cases", rows}};
}

}  // namespace shadediff::pipeline
