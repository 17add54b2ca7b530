#include "cli/stability_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "raster/model_eval.h"
#include "src/error.h"
#include "src/files.h"
#include "src/shading/stability.h"

namespace shadediff::cli {
namespace {

struct StabilityArgs {
    std::string scene;
    std::string json;
    raster::Backend backend = raster::Backend::OSMesa;
};

// Relative error below which float output cannot differ visibly: a quarter
// of an 8-bit step (1/255) at full intensity.
constexpr double kFloatEnough = 1e-3;

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

int stability(const StabilityArgs& a) {
    // With the JSON on standard output (--json -), stdout is that document
    // alone: the table goes to stderr.
    std::FILE* out = stdout;
    if (!a.json.empty()) {
        const OutputTarget json = resolveOutput(a.json, OutputKind::Text);
        if (json.kind == OutputTarget::Kind::Descriptor && json.descriptor == 1) out = stderr;
    }
    std::vector<shading::ModelCase> cases = shading::extremeCases();
    if (!a.scene.empty()) {
        Scene scene = loadSceneArgument(a.scene);
        for (shading::ModelCase& c : shading::sceneCases(scene)) cases.push_back(std::move(c));
    }
    std::vector<glm::vec3> glsl;
    std::string glslNote;
    try {
        glsl = raster::evaluateCasesGlsl(cases, a.backend);
    } catch (const Error& e) {
        glslNote = e.what();  // the C++ columns still stand; the table says why GLSL is missing
    }
    nlohmann::json rows = nlohmann::json::array();
    int width = 4;
    for (const shading::ModelCase& c : cases) width = std::max(width, int(c.name.size()));
    std::fprintf(out, "%-*s %12s %12s %8s  %s\n", width, "case", "float/double", "GLSL/double",
                 "NaN/Inf", "documented behaviour");
    std::string floatLimit;
    int findings = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const shading::ModelCase& c = cases[i];
        const glm::dvec3 d = shading::evaluateDouble(c);
        const glm::dvec3 f(shading::evaluateFloat(c));
        const double ef = shading::relativeError(f, d);
        const bool haveGlsl = i < glsl.size();
        const glm::dvec3 g = haveGlsl ? glm::dvec3(glsl[i]) : glm::dvec3(0.0);
        const double eg = haveGlsl ? shading::relativeError(g, d) : 0.0;
        const bool nonFinite = !finite(d) || !finite(f) || (haveGlsl && !finite(g));
        // GLSL beyond float rounding: more than the case's float bound and
        // more than 10x what C++ float gets on the same inputs.
        const bool finding = haveGlsl && eg > std::max(c.floatBound, 10.0 * ef);
        findings += finding;
        char fcol[32], gcol[32];
        std::snprintf(fcol, sizeof fcol, "%.3g", ef);
        std::snprintf(gcol, sizeof gcol, haveGlsl ? "%.3g%s" : "n/a", eg, finding ? " *" : "");
        std::fprintf(out, "%-*s %12s %12s %8s  %s\n", width, c.name.c_str(), fcol, gcol,
                     nonFinite ? "YES" : "no", c.behaviour.c_str());
        // The specular exponent rows say where float stops being enough.
        if (c.name.rfind("ns = ", 0) == 0 && ef > kFloatEnough && floatLimit.empty())
            floatLimit = c.name + " (float/double " + fcol + ")";
        rows.push_back({{"case", c.name},
                        {"behaviour", c.behaviour},
                        {"double", {d.x, d.y, d.z}},
                        {"float", {f.x, f.y, f.z}},
                        {"glsl", haveGlsl ? nlohmann::json{g.x, g.y, g.z} : nlohmann::json()},
                        {"float_vs_double", ef},
                        {"glsl_vs_double", haveGlsl ? nlohmann::json(eg) : nlohmann::json()},
                        {"float_bound", c.floatBound},
                        {"non_finite", nonFinite},
                        {"glsl_beyond_float_rounding", finding}});
    }
    std::fprintf(out, "\nerrors: max over RGB of |x - double| / max(|double|, 1e-6)\n");
    std::fprintf(out,
                 "float is enough while its error stays under %g (a quarter of an 8-bit step at "
                 "full intensity): %s\n",
                 kFloatEnough,
                 floatLimit.empty() ? "in every specular-exponent case above"
                                    : ("it is not from " + floatLimit +
                                       " on: distrust a rasterizer's highlights at such exponents")
                                          .c_str());
    if (findings)
        std::fprintf(out,
                     "* %d case(s) where the GLSL implementation differs from double by more than "
                     "float rounding (see the column)\n",
                     findings);
    if (!glslNote.empty()) std::fprintf(out, "GLSL column missing: %s\n", glslNote.c_str());
    if (!a.json.empty()) {
        nlohmann::json doc = {{"schema", "shadediff-stability/1"},
                              {"glsl_available", glslNote.empty()},
                              {"glsl_error", glslNote},
                              {"cases", rows}};
        writeFileAtomically(a.json, doc.dump(2) + "\n");
    }
    return 0;
}

}  // namespace

std::vector<Command> registerStabilityCommands(CLI::App& app) {
    auto a = std::make_shared<StabilityArgs>();
    CLI::App* cmd = app.add_subcommand(
        "stability", "The shading model at its extremes in float, double and GLSL, as a table");
    cmd->add_option("SCENE", a->scene, "Also the scene's materials and lights at their extremes");
    cmd->add_option("--json", a->json,
                    "Write the table as JSON (- is stdout, the table then on stderr)");
    addEnumOption(cmd, "--gl-backend", a->backend, raster::kBackends,
                  "GL context for the GLSL column")
        ->default_str("osmesa");
    return {{cmd, [a] { return stability(*a); }}};
}

}  // namespace shadediff::cli
