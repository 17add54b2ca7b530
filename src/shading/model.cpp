#include "src/shading/model.h"

#include <cmath>
#include <cstdio>
#include <string_view>

#include "src/util/embedded.h"
#include "src/util/error.h"

namespace shadediff {
namespace shaders {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace shaders

namespace shading {
namespace {

std::string embedded(std::string_view path) {
    return embeddedText({shaders::kFiles, shaders::kFileCount}, path, "shading");
}

// ---- One field's value as GLSL, as packed floats, and read back in GLSL.

std::string glslLiteral(float v) { return glslFloat(v); }
std::string glslLiteral(int v) { return std::to_string(v); }
std::string glslLiteral(glm::vec3 v) {
    return "vec3(" + glslLiteral(v.x) + ", " + glslLiteral(v.y) + ", " + glslLiteral(v.z) + ")";
}

void pack(std::vector<float>& out, float v) { out.push_back(v); }
void pack(std::vector<float>& out, int v) { out.push_back(float(v)); }
void pack(std::vector<float>& out, glm::vec3 v) { out.insert(out.end(), {v.x, v.y, v.z}); }

// The floats a field of type T packs into (T as the field lists name it).
int width(const float*) { return 1; }
int width(const int*) { return 1; }
int width(const glm::vec3*) { return 3; }

std::string at(const std::string& array, const std::string& base, int k) {
    return array + "[" + base + " + " + std::to_string(k) + "]";
}
std::string read(const float*, const std::string& a, const std::string& b, int k) {
    return at(a, b, k);
}
std::string read(const int*, const std::string& a, const std::string& b, int k) {
    return "int(" + at(a, b, k) + ")";
}
std::string read(const glm::vec3*, const std::string& a, const std::string& b, int k) {
    return "vec3(" + at(a, b, k) + ", " + at(a, b, k + 1) + ", " + at(a, b, k + 2) + ")";
}

}  // namespace

std::string glslFloat(float v) {
    if (std::isinf(v)) return v > 0 ? "(1.0 / 0.0)" : "(-1.0 / 0.0)";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(v));
    std::string s = buf;
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
}

const std::string& modelSource() {
    static const std::string text = embedded("model.glsl");
    return text;
}
const std::string& textureSource() {
    static const std::string text = embedded("texture.glsl");
    return text;
}
const std::string& glslPrelude() {
    static const std::string text = "#define Real float\n#define Vec3 vec3\n";
    return text;
}

// Each expansion below visits the fields of one list in order; the field
// lists themselves are in model.glsl.
using f32::Real;
using f32::Vec3;

#define SD_CONVERT(T, name) out.name = decltype(out.name)(in.name);
f32::ShadingMaterial toFloat(const f64::ShadingMaterial& in) {
    f32::ShadingMaterial out;
    SD_MATERIAL_FIELDS(SD_CONVERT)
    return out;
}
f32::ShadingLight toFloat(const f64::ShadingLight& in) {
    f32::ShadingLight out;
    SD_LIGHT_FIELDS(SD_CONVERT)
    return out;
}
#undef SD_CONVERT

#define SD_ASSIGN(T, name) s += "    " + var + "." #name " = " + glslLiteral(in.name) + ";\n";
std::string glslAssignments(const f32::ShadingMaterial& in, const std::string& var) {
    std::string s;
    SD_MATERIAL_FIELDS(SD_ASSIGN)
    return s;
}
std::string glslAssignments(const f32::ShadingLight& in, const std::string& var) {
    std::string s;
    SD_LIGHT_FIELDS(SD_ASSIGN)
    return s;
}
#undef SD_ASSIGN

#define SD_PACK(T, name) pack(out, in.name);
void packFloats(const f32::ShadingMaterial& in, std::vector<float>& out) {
    SD_MATERIAL_FIELDS(SD_PACK)
}
void packFloats(const f32::ShadingLight& in, std::vector<float>& out) { SD_LIGHT_FIELDS(SD_PACK) }
#undef SD_PACK

#define SD_WIDTH(T, name) n += width(static_cast<const T*>(nullptr));
int packedMaterialFloats() {
    int n = 0;
    SD_MATERIAL_FIELDS(SD_WIDTH)
    return n;
}
int packedLightFloats() {
    int n = 0;
    SD_LIGHT_FIELDS(SD_WIDTH)
    return n;
}
#undef SD_WIDTH

#define SD_READ(T, name)                                                                         \
    s += "    " + var + "." #name " = " + read(static_cast<const T*>(nullptr), array, base, k) + \
         ";\n";                                                                                  \
    k += width(static_cast<const T*>(nullptr));
std::string glslUnpackMaterial(const std::string& var, const std::string& array,
                               const std::string& base) {
    std::string s;
    int k = 0;
    SD_MATERIAL_FIELDS(SD_READ)
    return s;
}
std::string glslUnpackLight(const std::string& var, const std::string& array,
                            const std::string& base) {
    std::string s;
    int k = 0;
    SD_LIGHT_FIELDS(SD_READ)
    return s;
}
#undef SD_READ

}  // namespace shading
}  // namespace shadediff

glm::vec4 shadediff::sampleBilinear(const Texture& t, glm::vec2 uv) {
    return shading::f32::sampleTexture(&t, uv);
}
