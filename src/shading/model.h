// The shading model (model.glsl) as C++: once in float (what the ray tracer
// renders with) and once in double (the oracle that numerical tests compare
// against). Both come from the same source text as the rasterizer's GLSL.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "src/scene.h"

namespace shadediff::shading {

// GLSL built-ins the model uses, taken from GLM by using-declarations so that
// unqualified calls inside model.glsl find them before the C library's.
#define SHADEDIFF_SHADING_BUILTINS \
    using glm::dot;                \
    using glm::length;             \
    using glm::max;                \
    using glm::min;                \
    using glm::pow;                \
    using glm::smoothstep;

#define SD_INLINE inline

namespace f32 {
using Real = float;
using Vec3 = glm::vec3;
SHADEDIFF_SHADING_BUILTINS
#include "src/shading/model.glsl"
}  // namespace f32

namespace f64 {
using Real = double;
using Vec3 = glm::dvec3;
SHADEDIFF_SHADING_BUILTINS
#include "src/shading/model.glsl"
}  // namespace f64

#undef SHADEDIFF_SHADING_BUILTINS
#undef SD_INLINE

// Scene data in the model's terms. ShadingType is f32::ShadingLight or
// f64::ShadingLight (likewise for materials).
template <typename ShadingLight>
ShadingLight toShadingLight(const Light& l) {
    using Vec3 = decltype(ShadingLight::position);
    using Real = decltype(ShadingLight::exponent);
    ShadingLight s;
    s.type = l.type == LightType::Point         ? SD_LIGHT_POINT
             : l.type == LightType::Directional ? SD_LIGHT_DIRECTIONAL
                                                : SD_LIGHT_SPOT;
    s.position = Vec3(l.position);
    s.direction = Vec3(l.direction);
    s.diffuse = Vec3(l.diffuse);
    s.specular = Vec3(l.specular);
    s.attenuation = Vec3(l.attenuation);
    s.falloff = l.falloff == SpotFalloff::Hard         ? SD_SPOT_HARD
                : l.falloff == SpotFalloff::Smoothstep ? SD_SPOT_SMOOTHSTEP
                                                       : SD_SPOT_EXPONENT;
    s.cosCutoff = std::cos(glm::radians(Real(l.cutoffDeg)));
    s.cosInner = std::cos(glm::radians(Real(l.innerDeg)));
    s.exponent = Real(l.exponent);
    return s;
}

template <typename ShadingMaterial>
ShadingMaterial toShadingMaterial(const Material& m) {
    using Vec3 = decltype(ShadingMaterial::ka);
    using Real = decltype(ShadingMaterial::ns);
    ShadingMaterial s;
    s.ka = Vec3(m.ka);
    s.kd = Vec3(m.kd);
    s.ks = Vec3(m.ks);
    s.ns = Real(m.ns);
    s.illum = m.illum;
    return s;
}

inline int reflectionId(Reflection r) {
    return r == Reflection::Phong ? SD_REFLECTION_PHONG : SD_REFLECTION_BLINN;
}

// The text of model.glsl (embedded at build time), for the rasterizer and
// the GLSL validation test. Prepend "#define Real float\n#define Vec3 vec3\n".
const std::string& modelSource();

}  // namespace shadediff::shading
