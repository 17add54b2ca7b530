#include "raster/program.h"

#include <glad/gl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "raster/gl_check.h"
#include "src/shading/model.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace shadediff::raster {

bool singleMaterialObjects(const Scene& scene) {
    for (const Object& o : scene.objects)
        for (std::uint32_t m : o.mesh.materials)
            if (m != o.mesh.materials.front()) return false;
    return true;
}

bool transparentObject(const Scene& scene, const Object& o) {
    for (std::uint32_t m : o.mesh.materials)
        if (m < scene.materials.size() && scene.materials[m].d < 1.0f) return true;
    return false;
}

namespace {

// The one material every triangle of the scene uses, or -1 (several, or no
// triangles): the program then has its values as literals (no storage
// buffer reads; ns a literal that pow can specialise on).
long sceneMaterial(const Scene& scene) {
    long only = -1;
    for (const Object& o : scene.objects)
        for (std::uint32_t m : o.mesh.materials) {
            if (only >= 0 && m != std::uint32_t(only)) return -1;
            only = long(m);
        }
    return only < long(scene.materials.size()) ? only : -1;
}

bool anyTransparent(const Scene& scene) {
    for (const Object& o : scene.objects)
        if (transparentObject(scene, o)) return true;
    return false;
}

// The texel lookup: texture.glsl (the text sampleBilinear compiles in C++)
// on texelFetch of RGBA32F textures whose row 0 is the image's top row. One
// sampler per texture, chosen by a switch (an index into a sampler array
// must be dynamically uniform; a material index per triangle is not).
std::string textureSource(const Scene& scene) {
    std::ostringstream s;
    const std::size_t n = scene.textures.size();
    for (std::size_t i = 0; i < n; ++i) s << "uniform sampler2D sd_texture" << i << ";\n";
    s << "vec4 sdFetch(int t, int i, int j) {\n    switch (t) {\n";
    for (std::size_t i = 0; i < n; ++i)
        s << "        case " << i << ": return texelFetch(sd_texture" << i
          << ", ivec2(i, j), 0);\n";
    s << "    }\n    return vec4(1.0);\n}\n";
    s << "ivec2 sdTextureSize(int t) {\n    switch (t) {\n";
    for (std::size_t i = 0; i < n; ++i)
        s << "        case " << i << ": return ivec2(" << scene.textures[i].width << ", "
          << scene.textures[i].height << ");\n";
    s << "    }\n    return ivec2(1, 1);\n}\n";
    s << "#define SD_TEXTURE int\n#define SD_TEXEL(t, i, j) sdFetch(t, i, j)\n"
         "#define SD_TEXTURE_SIZE(t) sdTextureSize(t)\n"
      << shading::textureSource() << R"(
// The texel multiplying kd; 1 untextured.
vec3 sdTexel(int t, vec2 uv) {
    if (t < 0) return vec3(1.0);
    return sampleTexture(t, uv).rgb;
}
)";
    return s.str();
}

}  // namespace

bool lightsInBuffer(const Scene& scene, bool live) {
    return live || scene.lights.size() > kInlineLights;
}

std::vector<float> lightRecords(const Scene& scene) {
    std::vector<float> records;
    records.reserve(scene.lights.size() * std::size_t(shading::packedLightFloats()));
    for (const Light& l : scene.lights)
        shading::packFloats(shading::toShadingLight<shading::f32::ShadingLight>(l), records);
    return records;
}

namespace {

// sdLight(i) and sdSceneLights(): the scene's lights, ambient light and
// reflection model as compile-time constants, field by field from the same
// conversion the ray tracer uses (toShadingLight). shadeSurface's loop over
// them unrolls, and each light's type, cone and attenuation fold away. Past
// kInlineLights, sdLight(i) reads light i's record from storage buffer 2.
std::string lightSource(const Scene& scene, const RenderSettings& settings, bool live) {
    std::ostringstream s;
    if (lightsInBuffer(scene, live)) {
        const std::string stride = std::to_string(shading::packedLightFloats());
        s << "layout(std430, binding = 2) readonly buffer Lights { float sd_lightData[]; };\n"
          << "ShadingLight sdLight(int i) {\n    int b = i * " << stride
          << ";\n    ShadingLight l;\n"
          << shading::glslUnpackLight("l", "sd_lightData", "b") << "    return l;\n}\n";
    } else {
        s << "ShadingLight sdLight(int i) {\n    ShadingLight l;\n";
        for (std::size_t i = 0; i < scene.lights.size(); ++i)
            s << "    if (i == " << i << ") {\n"
              << shading::glslAssignments(
                     shading::toShadingLight<shading::f32::ShadingLight>(scene.lights[i]), "    l")
              << "    }\n";
        s << "    return l;\n}\n";
    }
    s << "ShadingLights sdSceneLights() {\n    ShadingLights s;\n"
      << "    s.ambient = vec3(" << shading::glslFloat(scene.ambient.x) << ", "
      << shading::glslFloat(scene.ambient.y) << ", " << shading::glslFloat(scene.ambient.z)
      << ");\n    s.reflection = " << shading::reflectionMacro(settings.reflection)
      << ";\n    s.count = " << scene.lights.size() << ";\n    return s;\n}\n";
    return s.str();
}

// The part every stage shares: the model, the scene's constants, the
// material and light data, and sdShade, the twin of the ray tracer's
// Shader::shade (ambient first, then each light in scene order).
std::string commonSource(const Scene& scene, const RenderSettings& settings, bool shadeHere,
                         bool live) {
    std::ostringstream s;
    // Only the reflection model in use is compiled: model.glsl leaves out the
    // others' code where SD_REFLECTION_IN_USE is defined.
    s << shading::glslPrelude() << "#define SD_REFLECTION_IN_USE "
      << shading::reflectionMacro(settings.reflection) << "\n"
      << shading::modelSource() << "\n// ---- generated for scene \"" << scene.name << "\"\n"
      << "const bool SD_TWO_SIDED = " << (settings.twoSided ? "true" : "false") << ";\n"
      << lightSource(scene, settings, live);
    if (!shadeHere) return s.str();
    // Where every object has one material, it is a per-draw uniform: no
    // per-fragment lookup by the triangle (2 ms a frame on the bunny).
    s << (singleMaterialObjects(scene)
              ? "#define SD_TRIANGLE_MATERIAL(primitive) u_objectMaterial\n"
              : "#define SD_TRIANGLE_MATERIAL(primitive) "
                "sd_triangleMaterial[u_triangleBase + uint(primitive)]\n");
    // Material records (raster/rasterizer.cpp packs them): the model's
    // material fields in field-list order, then the texture index (-1:
    // untextured) and the opacity d.
    const int fields = shading::packedMaterialFloats();
    s << "const int SD_MATERIAL_STRIDE = " << fields + 2 << ";\n"
      << R"(uniform vec3 u_eye;
layout(std430, binding = 0) readonly buffer Materials { float sd_materialData[]; };
layout(std430, binding = 1) readonly buffer TriangleMaterials { uint sd_triangleMaterial[]; };
uniform uint u_triangleBase;
uniform uint u_objectMaterial;
)";
    if (const long only = live ? -1 : sceneMaterial(scene); only >= 0) {
        // One material in the whole scene: its values as literals, from the
        // same conversion the records below (and the ray tracer) use.
        const Material& material = scene.materials[std::size_t(only)];
        s << "ShadingMaterial sdMaterial(uint index) {\n    ShadingMaterial m;\n"
          << shading::glslAssignments(
                 shading::toShadingMaterial<shading::f32::ShadingMaterial>(material), "    m")
          << "    return m;\n}\n"
          << "int sdMaterialTexture(uint index) { return " << material.texture << "; }\n"
          << "float sdMaterialOpacity(uint index) { return " << shading::glslFloat(material.d)
          << "; }\n";
    } else {
        s << R"(ShadingMaterial sdMaterial(uint index) {
    int b = int(index) * SD_MATERIAL_STRIDE;
    ShadingMaterial m;
)" << shading::glslUnpackMaterial("m", "sd_materialData", "b")
          << "    return m;\n}\n"
          << "int sdMaterialTexture(uint index) {\n"
             "    return int(sd_materialData[int(index) * SD_MATERIAL_STRIDE + "
          << fields << "]);\n}\n"
          << "float sdMaterialOpacity(uint index) {\n"
             "    return sd_materialData[int(index) * SD_MATERIAL_STRIDE + "
          << fields + 1 << "];\n}\n";
    }
    s << R"(// The model at P seen from the eye: shadeSurface over the scene's lights.
vec3 sdShade(vec3 P, vec3 N, ShadingMaterial m) {
    return shadeSurface(P, N, viewVector(u_eye, P, N), m, sdSceneLights());
}
)";
    if (!scene.textures.empty()) s << textureSource(scene);
    return s.str();
}

// a_triangle: the triangle the vertex is the provoking (last) vertex of
// (rasterizer.cpp gives every triangle one of its own), which reaches the
// fragment stage as the flat v_triangle: gl_PrimitiveID there costs
// llvmpipe more than a flat input (bench/raster_bench).
const char* kVertexInputs = R"(layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uint a_material;
layout(location = 3) in vec2 a_texcoord;
layout(location = 4) in uint a_triangle;
uniform mat4 u_clipFromWorld;
)";

// SD_AOV_IDS, SD_AOV_ID_IN_ALPHA, SD_AOV_DEPTH, SD_AOV_NORMAL: defined 0 or 1
// ahead (ProgramOutputs); SD_PRIMITIVE: the fragment's triangle in its
// object (v_triangle, or gl_PrimitiveID where a geometry stage sets it).
// sdWriteAovs comes after o_colour is written.
const char* kFragmentOutputs = R"(layout(location = 0) out vec4 o_colour;
#if SD_TRIANGLE_INPUT
flat in uint v_triangle;
#endif
#if SD_AOV_IDS && !SD_AOV_ID_IN_ALPHA
layout(location = 1) out uint o_id;
#endif
#if SD_AOV_IDS
uniform uint u_idBase;
#endif
#if SD_AOV_DEPTH && !SD_AOV_NORMAL
layout(location = 2) out float o_depth;
#endif
#if SD_AOV_DEPTH
uniform mat4 u_viewFromWorld;
#endif
#if SD_AOV_NORMAL
layout(location = 3) out vec4 o_normal;
#endif
void sdWriteAovs(vec3 P, vec3 N) {
#if SD_AOV_IDS && SD_AOV_ID_IN_ALPHA
    o_colour.a = float(u_idBase + SD_PRIMITIVE);  // exact below 2^24
#elif SD_AOV_IDS
    o_id = u_idBase + SD_PRIMITIVE;
#endif
#if SD_AOV_DEPTH
    float depth = -(u_viewFromWorld * vec4(P, 1.0)).z;
#else
    float depth = 0.0;
#endif
#if SD_AOV_NORMAL
    o_normal = vec4(N, depth);  // one target for both (ProgramOutputs)
#elif SD_AOV_DEPTH
    o_depth = depth;
#endif
}
)";

// Flat and gouraud fragments: the front or back colour; on a textured
// material, the texel multiplies its kd part (rest + texel * (full - rest)).
const char* kSplitColour =
    R"(    vec3 colour = gl_FrontFacing ? SD_COLOUR(v_front) : SD_COLOUR(v_back);
#if SD_TEXTURED
    int t = sdMaterialTexture(SD_TRIANGLE_MATERIAL(SD_PRIMITIVE));
    if (t >= 0) {
        vec3 rest = gl_FrontFacing ? SD_COLOUR(v_frontRest) : SD_COLOUR(v_backRest);
        colour = texturedColour(rest, colour, sdTexel(t, SD_AT_SAMPLE(v_texcoord)));
    }
#endif
    o_colour = vec4(colour, SD_ALPHA);)";

// Per-sample interpolation under MSAA (docs/msaa.md). With sample shading,
// llvmpipe (Mesa 22.3) interpolates a perspective-correct input as the
// numerator a/w at the sample position divided by 1/w at the pixel centre,
// so every input is off by the factor W(sample) / W(centre) (W = 1/w, linear
// in the window): up to tens of pixels' worth of position on a floor seen at
// a grazing angle, while gl_FragCoord and noperspective inputs sit exactly
// at the sample. The remedy: one more perspective-correct input, v_one,
// written as 1 at every vertex, comes out as exactly that factor, and the
// fragment divides the others by it. Where the GL interpolates correctly,
// v_one is 1 and the division changes nothing. The 1 is computed from the
// vertex position (1 for any position above -FLT_MAX) so the linker cannot
// fold the input into a constant. Single-sample programs leave it out.
struct SampleFix {
    std::string lastStage;   // the stage feeding the fragment: declares and writes v_one
    std::string otherStage;  // the vertex stage ahead of a geometry stage: nothing
    std::string fragment;    // reads v_one; SD_AT_SAMPLE(v) = v at the sample
};

SampleFix sampleFix(const RenderSettings& settings) {
    SampleFix f;
    f.otherStage = "#define SD_ONE_OUT\n#define SD_ONE_WRITE(x)\n";
    if (settings.msaa <= 1) {
        f.lastStage = f.otherStage;
        f.fragment = "#define SD_ONE_IN\n#define SD_AT_SAMPLE(v) (v)\n";
        return f;
    }
    f.lastStage =
        "#define SD_ONE_OUT out float v_one;\n#define SD_ONE_WRITE(x) v_one = step(-3.4e38, x);\n";
    f.fragment = "#define SD_ONE_IN in float v_one;\n#define SD_AT_SAMPLE(v) ((v) / v_one)\n";
    return f;
}

std::string fnv1a(const std::string& text) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

// "0:123(45): error: ..." (Mesa) -> the generated line 123, quoted.
std::string offendingLine(const std::string& log, const std::string& source) {
    static const std::regex re(R"(^\s*\d+:(\d+)\(\d+\))");
    std::smatch m;
    if (!std::regex_search(log, m, re)) return "";
    int line = std::stoi(m[1]);
    std::istringstream in(source);
    std::string text;
    for (int i = 1; std::getline(in, text); ++i)
        if (i == line) return "\n  generated line " + std::to_string(line) + ": " + text;
    return "";
}

}  // namespace

unsigned tryCompileShader(unsigned stage, const std::string& body, std::string& log) {
    const std::string source = "#version 450 core\n" + body;
    GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok) return shader;
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    log.assign(std::size_t(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return 0;
}

unsigned compileShader(unsigned stage, const std::string& body, const char* name) {
    std::string log;
    const unsigned shader = tryCompileShader(stage, body, log);
    if (!shader)
        throw Error(ExitCode::RenderFailure, std::string("raster: ") + name +
                                                 " shader failed to compile:\n" + log +
                                                 offendingLine(log, "#version 450 core\n" + body));
    return shader;
}

ProgramSource generateProgram(const Scene& scene, const RenderSettings& settings,
                              const ProgramOutputs& outputs, bool live) {
    ProgramSource p;
    // Gouraud colours: perspective-correct by default, `noperspective` for the
    // historic screen-space variant. Texture coordinates are always
    // perspective-correct.
    const std::string interp =
        settings.interpolation == Interpolation::Screen ? "noperspective " : "";
    const bool textured = !scene.textures.empty();
    // Fragment stages that do not shade still read materials for textures or opacity.
    const bool fragmentMaterials = textured || anyTransparent(scene);
    // Alpha = d where a scene has transparency (drawn blended, rasterizer.cpp);
    // else 1 and no lookup.
    const std::string alpha =
        anyTransparent(scene) ? "sdMaterialOpacity(SD_TRIANGLE_MATERIAL(SD_PRIMITIVE))" : "1.0";
    switch (settings.shading) {
        case Shading::Flat:
            // The model once per triangle, at its centroid, with the face normal
            // (both sides; the fragment picks by gl_FrontFacing). Textured: the
            // colour without kd ("rest") too, and the texel multiplies the kd
            // part per fragment (the model is linear in kd).
            p.vertex = commonSource(scene, settings, false, live) + kVertexInputs + R"(
out vec3 g_position;
out vec2 g_texcoord;
void main() {
    g_position = a_position;
    g_texcoord = a_texcoord;
    gl_Position = u_clipFromWorld * vec4(a_position, 1.0);
}
)";
            p.geometry = commonSource(scene, settings, true, live) + R"(
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 g_position[];
in vec2 g_texcoord[];
out vec3 v_position;
out vec2 v_texcoord;
flat out vec3 v_front;
flat out vec3 v_back;
flat out vec3 v_frontRest;
flat out vec3 v_backRest;
flat out vec3 v_face;
SD_ONE_OUT
void main() {
    vec3 a = g_position[0], b = g_position[1], c = g_position[2];
    vec3 centre = (a + b + c) / 3.0;  // ("centroid" is a GLSL keyword)
    vec3 n = faceNormal(a, b, c, vec3(0.0, 1.0, 0.0));
    uint material = SD_TRIANGLE_MATERIAL(gl_PrimitiveIDIn);
    ShadingMaterial m = sdMaterial(material);
    vec3 front = sdShade(centre, facingNormal(n, false, SD_TWO_SIDED), m);
    vec3 back = sdShade(centre, facingNormal(n, true, SD_TWO_SIDED), m);
    vec3 frontRest = front, backRest = back;
#if SD_TEXTURED
    if (sdMaterialTexture(material) >= 0) {
        ShadingMaterial noKd = m;
        noKd.kd = vec3(0.0);
        frontRest = sdShade(centre, facingNormal(n, false, SD_TWO_SIDED), noKd);
        backRest = sdShade(centre, facingNormal(n, true, SD_TWO_SIDED), noKd);
    }
#endif
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        v_position = g_position[i];
        v_texcoord = g_texcoord[i];
        v_front = front;
        v_back = back;
        v_frontRest = frontRest;
        v_backRest = backRest;
        v_face = n;
        SD_ONE_WRITE(g_position[i].x)
        EmitVertex();
    }
    EndPrimitive();
}
)";
            p.fragment = commonSource(scene, settings, fragmentMaterials, live) + kFragmentOutputs +
                         R"(
in vec3 v_position;
in vec2 v_texcoord;
flat in vec3 v_front;
flat in vec3 v_back;
flat in vec3 v_frontRest;
flat in vec3 v_backRest;
flat in vec3 v_face;
SD_ONE_IN
void main() {
)" + kSplitColour + R"(
    sdWriteAovs(SD_AT_SAMPLE(v_position), facingNormal(v_face, !gl_FrontFacing, SD_TWO_SIDED));
}
)";
            break;
        case Shading::Gouraud:
            // The model at each vertex, front and back; colours interpolated.
            // Textured: also the colour without kd, and the texel multiplies
            // the interpolated kd part per fragment.
            p.vertex = commonSource(scene, settings, true, live) + kVertexInputs +
                       "out vec3 v_position;\nout vec3 v_normal;\nout vec2 v_texcoord;\n" + interp +
                       "out vec3 v_front;\n" + interp + "out vec3 v_back;\n" + interp +
                       "out vec3 v_frontRest;\n" + interp +
                       "out vec3 v_backRest;\nflat out uint v_triangle;\nSD_ONE_OUT\n" +
                       R"(
void main() {
    v_triangle = a_triangle;
    ShadingMaterial m = sdMaterial(a_material);
    v_front = sdShade(a_position, facingNormal(a_normal, false, SD_TWO_SIDED), m);
    v_back = sdShade(a_position, facingNormal(a_normal, true, SD_TWO_SIDED), m);
    v_frontRest = v_front;
    v_backRest = v_back;
#if SD_TEXTURED
    if (sdMaterialTexture(a_material) >= 0) {
        ShadingMaterial noKd = m;
        noKd.kd = vec3(0.0);
        v_frontRest = sdShade(a_position, facingNormal(a_normal, false, SD_TWO_SIDED), noKd);
        v_backRest = sdShade(a_position, facingNormal(a_normal, true, SD_TWO_SIDED), noKd);
    }
#endif
    v_position = a_position;
    v_normal = a_normal;
    v_texcoord = a_texcoord;
    SD_ONE_WRITE(a_position.x)
    gl_Position = u_clipFromWorld * vec4(a_position, 1.0);
}
)";
            p.fragment = commonSource(scene, settings, fragmentMaterials, live) + kFragmentOutputs +
                         "in vec3 v_position;\nin vec3 v_normal;\nin vec2 v_texcoord;\n" + interp +
                         "in vec3 v_front;\n" + interp + "in vec3 v_back;\n" + interp +
                         "in vec3 v_frontRest;\n" + interp + "in vec3 v_backRest;\nSD_ONE_IN\n" +
                         R"(
void main() {
)" + kSplitColour + R"(
    vec3 position = SD_AT_SAMPLE(v_position);
    vec3 face = safeNormalize(cross(dFdx(position), dFdy(position)), vec3(0.0, 1.0, 0.0));
    sdWriteAovs(position, facingNormal(safeNormalize(SD_AT_SAMPLE(v_normal), face),
                                       !gl_FrontFacing, SD_TWO_SIDED));
}
)";
            break;
        case Shading::Phong:
        case Shading::Exact:
            // The model at every fragment with the interpolated, renormalised normal.
            p.vertex = commonSource(scene, settings, false, live) + kVertexInputs + R"(
out vec3 v_position;
out vec3 v_normal;
out vec2 v_texcoord;
flat out uint v_triangle;
SD_ONE_OUT
void main() {
    v_triangle = a_triangle;
    v_position = a_position;
    v_normal = a_normal;
    v_texcoord = a_texcoord;
    SD_ONE_WRITE(a_position.x)
    gl_Position = u_clipFromWorld * vec4(a_position, 1.0);
}
)";
            p.fragment = commonSource(scene, settings, true, live) + kFragmentOutputs + R"(
in vec3 v_position;
in vec3 v_normal;
in vec2 v_texcoord;
SD_ONE_IN
void main() {
    vec3 position = SD_AT_SAMPLE(v_position);
    vec3 face = safeNormalize(cross(dFdx(position), dFdy(position)), vec3(0.0, 1.0, 0.0));
    vec3 N = facingNormal(safeNormalize(SD_AT_SAMPLE(v_normal), face), !gl_FrontFacing,
                          SD_TWO_SIDED);
    uint material = SD_TRIANGLE_MATERIAL(SD_PRIMITIVE);
    ShadingMaterial m = sdMaterial(material);
#if SD_TEXTURED
    m.kd *= sdTexel(sdMaterialTexture(material), SD_AT_SAMPLE(v_texcoord));
#endif
    o_colour = vec4(sdShade(position, N, m), SD_ALPHA);
    sdWriteAovs(position, N);
}
)";
            break;
    }
    // Compile-time switches, defined ahead of every stage's body.
    const std::string defines =
        std::string("#define SD_TEXTURED ") + (textured ? "1" : "0") + "\n#define SD_ALPHA " +
        alpha + "\n#define SD_AOV_IDS " + (outputs.ids ? "1" : "0") +
        "\n#define SD_AOV_ID_IN_ALPHA " + (outputs.ids && outputs.idInAlpha ? "1" : "0") +
        "\n#define SD_AOV_DEPTH " + (outputs.depth ? "1" : "0") + "\n#define SD_AOV_NORMAL " +
        (outputs.normal ? "1" : "0") +
        (settings.shading == Shading::Flat ? "\n#define SD_TRIANGLE_INPUT 0\n#define SD_PRIMITIVE "
                                             "uint(gl_PrimitiveID)\n"
                                           : "\n#define SD_TRIANGLE_INPUT 1\n#define SD_PRIMITIVE "
                                             "v_triangle\n");
    // Where the fragment stage reads its triangle: the ids, a per-triangle
    // material (phong's model, a texture) or the opacity.
    p.triangleInput =
        settings.shading != Shading::Flat &&
        (outputs.ids || anyTransparent(scene) ||
         (!singleMaterialObjects(scene) && (settings.shading != Shading::Gouraud || textured)));
    const SampleFix fix = sampleFix(settings);
    const bool gouraudColours =
        settings.shading == Shading::Gouraud && settings.interpolation != Interpolation::Screen;
    p.vertex = defines + (p.geometry.empty() ? fix.lastStage : fix.otherStage) + p.vertex;
    if (!p.geometry.empty()) p.geometry = defines + fix.lastStage + p.geometry;
    p.fragment = defines + fix.fragment + "#define SD_COLOUR(v) " +
                 (gouraudColours ? "SD_AT_SAMPLE(v)" : "(v)") + "\n" + p.fragment;
    p.key = fnv1a(p.vertex + "\x1f" + p.geometry + "\x1f" + p.fragment);
    return p;
}

std::string programCacheDir(const std::string& option) {
    if (option == "none") return "";
    if (!option.empty()) return option;
    if (const char* d = std::getenv("SHADEDIFF_CACHE_DIR"); d && *d) return d;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
        return std::string(x) + "/shadediff/programs";
    if (const char* h = std::getenv("HOME"); h && *h)
        return std::string(h) + "/.cache/shadediff/programs";
    return "";
}

LinkedProgram buildProgram(const ProgramSource& source, const std::string& cacheDir) {
    namespace fs = std::filesystem;
    const auto start = std::chrono::steady_clock::now();
    LinkedProgram out;
    // The binary depends on the driver too: its name and version join the key.
    const std::string driver =
        std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) +
        reinterpret_cast<const char*>(glGetString(GL_VERSION));
    const std::string key = fnv1a(source.key + driver);
    const fs::path cacheFile = cacheDir.empty() ? fs::path() : fs::path(cacheDir) / (key + ".bin");
    out.id = glCreateProgram();
    if (!cacheFile.empty()) {
        std::ifstream in(cacheFile, std::ios::binary);
        GLenum format = 0;
        if (in.read(reinterpret_cast<char*>(&format), sizeof format)) {
            std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
            glProgramBinary(out.id, format, bytes.data(), GLsizei(bytes.size()));
            GLint ok = GL_FALSE;
            glGetProgramiv(out.id, GL_LINK_STATUS, &ok);
            glGetError();  // a stale binary is refused with an error: compile instead
            if (ok) {
                out.fromCache = true;
                out.seconds = secondsSince(start);
                return out;
            }
        }
    }
    std::vector<unsigned> shaders;
    shaders.push_back(compileShader(GL_VERTEX_SHADER, source.vertex, "vertex"));
    if (!source.geometry.empty())
        shaders.push_back(compileShader(GL_GEOMETRY_SHADER, source.geometry, "geometry"));
    shaders.push_back(compileShader(GL_FRAGMENT_SHADER, source.fragment, "fragment"));
    for (unsigned s : shaders) glAttachShader(out.id, s);
    glProgramParameteri(out.id, GL_PROGRAM_BINARY_RETRIEVABLE_HINT, GL_TRUE);
    glLinkProgram(out.id);
    for (unsigned s : shaders) glDeleteShader(s);
    GLint ok = GL_FALSE;
    glGetProgramiv(out.id, GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        glGetProgramiv(out.id, GL_INFO_LOG_LENGTH, &length);
        std::string log(std::size_t(std::max(length, 1)), '\0');
        glGetProgramInfoLog(out.id, length, nullptr, log.data());
        glDeleteProgram(out.id);
        throw Error(ExitCode::RenderFailure, "raster: program failed to link:\n" + log);
    }
    glCheck("glLinkProgram");
    if (!cacheFile.empty()) {
        // Best effort: a cache that cannot be written only costs time next run.
        GLint length = 0;
        glGetProgramiv(out.id, GL_PROGRAM_BINARY_LENGTH, &length);
        if (length > 0) {
            std::vector<char> bytes(static_cast<std::size_t>(length), 0);
            GLenum format = 0;
            glGetProgramBinary(out.id, length, nullptr, &format, bytes.data());
            std::error_code ec;
            fs::create_directories(cacheFile.parent_path(), ec);
            const fs::path tmp = cacheFile.string() + ".tmp" + std::to_string(::getpid());
            {
                std::ofstream o(tmp, std::ios::binary);
                o.write(reinterpret_cast<const char*>(&format), sizeof format);
                o.write(bytes.data(), std::streamsize(bytes.size()));
            }
            fs::rename(tmp, cacheFile, ec);
            if (ec) fs::remove(tmp, ec);
            glGetError();
        }
    }
    out.seconds = secondsSince(start);
    return out;
}

}  // namespace shadediff::raster
