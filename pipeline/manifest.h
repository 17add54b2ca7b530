// shadediff::pipeline — suite manifests (JSON, version 1; schema
// pipeline/manifest.schema.json; docs/suite.md): the cases of a regression
// suite, each one render compared with one reference and one bound.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "compare/flip.h"
#include "pipeline/render.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

// What a case's render is compared with.
enum class Against {
    Exact,   // the ray tracer's exact shading (shading error: at the render's own sample
             // positions; pixel error: supersampled)
    Twin,    // the ray tracer in the same mode at the rasterizer's sample positions
    Golden,  // an EXR a previous run wrote (--update)
};
const char* toString(Against a);  // "exact", "twin", "golden"
inline constexpr Against kAgainst[] = {Against::Exact, Against::Twin, Against::Golden};

// Which error (docs/design.md, "two errors, never mixed").
enum class SuiteMetric { Shading, Pixel };
const char* toString(SuiteMetric m);  // "shading", "pixel"
inline constexpr SuiteMetric kSuiteMetrics[] = {SuiteMetric::Shading, SuiteMetric::Pixel};

// Which pixels the bound applies to.
enum class SuiteMask { Interior, All };
const char* toString(SuiteMask m);  // "interior", "all"
inline constexpr SuiteMask kSuiteMasks[] = {SuiteMask::Interior, SuiteMask::All};

// One case after defaults and expansion.
struct SuiteCase {
    std::string name;       // unique in the manifest; [A-Za-z0-9._+-]+
    std::string scene;      // as the manifest names it (a file or a built-in name)
    std::string sceneFile;  // resolved: a disk path or a "builtin:" path
    Renderer renderer = Renderer::Raster;
    Shading shading = Shading::Phong;
    Reflection reflection = Reflection::BlinnPhong;
    bool reflectionSet = false;  // false: the scene's own model (`reflection` unused)
    int width = 0, height = 0;   // pixels; 0 = the scene's
    int msaa = 0;                // rasterizer samples per pixel; 0 = the scene's
    int spp = 0;                 // ray tracer samples per pixel; 0 = the scene's
    Against against = Against::Exact;
    std::string golden;      // Golden: the EXR, resolved against the manifest's folder
    double fail = 1e-3;      // bound on the pixel error, linear units
    double failPercent = 0;  // % of the masked pixels allowed over `fail`
    SuiteMetric metric = SuiteMetric::Shading;
    SuiteMask mask = SuiteMask::Interior;
    // "flip": {"mean": T, "percentile": [P, T]}: HDR-FLIP of the test against
    // the reference over the same mask, failing by this rule too. Unset
    // (flipRule.any() false): no FLIP is computed.
    compare::FlipRule flipRule;
    int line = 0;  // the manifest line of the case (its "name")
    // Its place in Manifest::cases (0-based, expansions in key order): the
    // order one run reports and a merge of shards restores. -1: unknown (a
    // suite.json written before it was recorded).
    int order = -1;
};

struct Manifest {
    std::string file;
    std::string description;
    std::uint64_t fingerprint = 0;  // FNV-1a of the manifest's text
    std::vector<SuiteCase> cases;   // in manifest order, expansions in key order
};

// Reads, validates and expands `path`. Throws Error(BadInput)
// "FILE:LINE:COL: what" for JSON, schema and meaning errors (an unknown
// scene, twin of a ray tracer, a duplicate name naming both lines).
Manifest loadManifest(const std::string& path);
Manifest loadManifestFromText(const std::string& path, const std::string& text);

// "raster gouraud blinn-phong 96x72 msaa=4 vs exact (shading, interior) <= 0.02":
// the case as --list prints it.
std::string describeCase(const SuiteCase& c);

}  // namespace shadediff::pipeline
