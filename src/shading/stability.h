// The shading model at its extremes: named cases, evaluated by the same
// source in float (the renderers' precision) and in double (the oracle).
// The rasterizer evaluates the same cases in GLSL (raster/model_eval.h).
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "src/scene/scene.h"
#include "src/shading/model.h"

namespace shadediff::shading {

// One evaluation of shadeSurface with one light at a point, with its inputs
// in double: the model's own structs (model.glsl's field lists), so a new
// model field needs nothing here. N is normalised the way the renderers do
// it (safeNormalize, fallback +Z) before the model sees it.
struct ModelCase {
    std::string name;                           // e.g. "ns = 1e30"
    std::string behaviour;                      // the documented behaviour, in words
    glm::dvec3 P{0.0}, N{0, 0, 1}, V{0, 0, 1};  // world space; V unit
    glm::dvec3 ambient{0.05};                   // Ia
    int reflection = SD_REFLECTION_BLINN;       // SD_REFLECTION_*
    // ka 0.2, kd 0.6, ks 0.4, ns 32, illum 2, roughness 0.3.
    f64::ShadingMaterial material = defaultCaseMaterial();
    // A point light at (0, 0, 1), Id = Is = 1, inverse-square falloff; its
    // spot fields (direction (0, 0, -1), hard cone of 60 deg) unused.
    f64::ShadingLight light = defaultCaseLight();
    // What the case expects of the double result (checked by tests).
    enum class Expect { Finite, Zero, Positive } expect = Expect::Finite;
    // Largest relative float-vs-double error the case allows, and why.
    double floatBound = 1e-5;

    static f64::ShadingMaterial defaultCaseMaterial();
    static f64::ShadingLight defaultCaseLight();
};

// The named extremes of issue 7: ns, N.L, L = -V, light distance, intensity,
// attenuation, spot cutoff/inner, denormals, unnormalised/zero normals; and
// of issue 15: Cook-Torrance and Oren-Nayar at roughness near 0 and 1, N.V
// -> 0, VH -> 0, grazing L and V, theta = 90 deg, L = V, L = N.
std::vector<ModelCase> extremeCases();

// For a scene: each (material, light) pair facing the light at distance 1,
// at grazing incidence (N.L = 1e-8) and with the light almost on the surface
// (d = 1e-20), with the scene's ambient and reflection model.
std::vector<ModelCase> sceneCases(const Scene& scene);

glm::dvec3 evaluateDouble(const ModelCase& c);
glm::vec3 evaluateFloat(const ModelCase& c);

// max over RGB of |a - b| / max(|b|, 1e-6): relative where the reference is
// above 1e-6, absolute below (a lobe of 1e-151 that float flushes to 0 is
// not an error anyone can see); infinite when `a` is not finite.
double relativeError(glm::dvec3 a, glm::dvec3 b);

}  // namespace shadediff::shading
