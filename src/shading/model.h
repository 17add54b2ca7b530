// The shading model (model.glsl) as C++: once in float (what the ray tracer
// renders with) and once in double (the oracle that numerical tests compare
// against). Both come from the same source text as the rasterizer's GLSL.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "src/scene/scene.h"
#include "src/scene/texture.h"

namespace shadediff::shading {

// GLSL built-ins the model uses, taken from GLM by using-declarations so that
// unqualified calls inside model.glsl find them before the C library's.
#define SHADEDIFF_SHADING_BUILTINS \
    using glm::cross;              \
    using glm::dot;                \
    using glm::exp;                \
    using glm::floor;              \
    using glm::length;             \
    using glm::max;                \
    using glm::min;                \
    using glm::mix;                \
    using glm::pow;                \
    using glm::smoothstep;         \
    using glm::ivec2;              \
    using glm::vec2;               \
    using glm::vec3;               \
    using glm::vec4;

#define SD_INLINE inline
#define SD_CPP 1

namespace f32 {
using Real = float;
using Vec3 = glm::vec3;
SHADEDIFF_SHADING_BUILTINS
#include "src/shading/model.glsl"

// Texture sampling (texture.glsl) on a Texture of core, in float only.
#define SD_TEXTURE const Texture*
#define SD_TEXEL(t, i, j) t->texels[std::size_t(j) * std::size_t(t->width) + std::size_t(i)]
#define SD_TEXTURE_SIZE(t) glm::ivec2(t->width, t->height)
#include "src/shading/texture.glsl"
#undef SD_TEXTURE
#undef SD_TEXEL
#undef SD_TEXTURE_SIZE
}  // namespace f32

namespace f64 {
using Real = double;
using Vec3 = glm::dvec3;
SHADEDIFF_SHADING_BUILTINS
#include "src/shading/model.glsl"
}  // namespace f64

#undef SHADEDIFF_SHADING_BUILTINS
#undef SD_INLINE

// Scene data in the model's terms: the one conversion from the scene's
// Light and Material to the model's structs. ShadingLight is
// f32::ShadingLight or f64::ShadingLight (likewise for materials).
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
    s.roughness = Real(m.roughness);
    return s;
}

inline int reflectionId(Reflection r) {
    switch (r) {
        case Reflection::Phong:
            return SD_REFLECTION_PHONG;
        case Reflection::BlinnPhong:
            return SD_REFLECTION_BLINN;
        case Reflection::CookTorrance:
            return SD_REFLECTION_COOK_TORRANCE;
        case Reflection::OrenNayar:
            return SD_REFLECTION_OREN_NAYAR;
    }
    return SD_REFLECTION_BLINN;
}

// The model's name for it in GLSL ("SD_REFLECTION_COOK_TORRANCE"), what a
// raster program defines SD_REFLECTION_IN_USE to.
inline const char* reflectionMacro(Reflection r) {
    switch (r) {
        case Reflection::Phong:
            return "SD_REFLECTION_PHONG";
        case Reflection::BlinnPhong:
            return "SD_REFLECTION_BLINN";
        case Reflection::CookTorrance:
            return "SD_REFLECTION_COOK_TORRANCE";
        case Reflection::OrenNayar:
            return "SD_REFLECTION_OREN_NAYAR";
    }
    return "SD_REFLECTION_BLINN";
}

// A scene's lights as the model sums them: converted once, kept alive by
// this object; lights() is what shadeSurface takes.
template <typename ShadingLight, typename ShadingLights, typename Vec3>
class SceneLights {
public:
    SceneLights(const Scene& scene, Reflection reflection) : ambient_(scene.ambient) {
        for (const Light& l : scene.lights) lights_.push_back(toShadingLight<ShadingLight>(l));
        reflection_ = reflectionId(reflection);
    }
    ShadingLights lights() const {
        return {ambient_, reflection_, int(lights_.size()), lights_.data()};
    }

private:
    Vec3 ambient_;
    int reflection_ = 0;
    std::vector<ShadingLight> lights_;
};
using SceneLightsF = SceneLights<f32::ShadingLight, f32::ShadingLights, glm::vec3>;
using SceneLightsD = SceneLights<f64::ShadingLight, f64::ShadingLights, glm::dvec3>;

// The model's structs from one precision to the other, field by field
// (expanded from the field lists of model.glsl).
f32::ShadingMaterial toFloat(const f64::ShadingMaterial& m);
f32::ShadingLight toFloat(const f64::ShadingLight& l);

// The field lists as GLSL source (raster/, the stability compute shader):
// `var.field = literal;` for every field, values that read back to the same
// float bits...
std::string glslAssignments(const f32::ShadingMaterial& m, const std::string& var);
std::string glslAssignments(const f32::ShadingLight& l, const std::string& var);
// ... every field as floats, in field-list order (ints as exact floats), and
// how many floats that is ...
void packFloats(const f32::ShadingMaterial& m, std::vector<float>& out);
void packFloats(const f32::ShadingLight& l, std::vector<float>& out);
int packedMaterialFloats();
int packedLightFloats();
// ... and the GLSL that reads them back: `var.field = vec3(array[base + k],
// ...);` for every field, `base` a GLSL integer expression.
std::string glslUnpackMaterial(const std::string& var, const std::string& array,
                               const std::string& base);
std::string glslUnpackLight(const std::string& var, const std::string& array,
                            const std::string& base);

// The text of model.glsl and texture.glsl (embedded at build time), for the
// rasterizer and the GLSL validation test. Prepend glslPrelude().
const std::string& modelSource();
const std::string& textureSource();
// A float as GLSL source that reads back to the same bits (9 significant
// digits; infinities as 1.0 / 0.0).
std::string glslFloat(float v);
// "#define Real float" and "#define Vec3 vec3", what the GLSL build of the
// model needs ahead of it.
const std::string& glslPrelude();

}  // namespace shadediff::shading

namespace shadediff {
// The texel lookup both renderers use (src/scene/texture.h: bilinear, repeat
// wrap): the text of src/shading/texture.glsl compiled in C++.
glm::vec4 sampleBilinear(const Texture& t, glm::vec2 uv);
}  // namespace shadediff
