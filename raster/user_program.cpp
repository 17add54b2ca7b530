#include "raster/user_program.h"

#include "raster/program.h"

#include <glad/gl.h>

#include <algorithm>
#include <regex>
#include <sstream>

#include "raster/gl_check.h"
#include "src/shading/model.h"
#include "src/util/error.h"

namespace shadediff::raster {
namespace {

// Line numbers (#line) of the generated program: the user's text is
// numbered from 1, what shadediff generates before it from kPrefixLine and
// after it from kSuffixLine, so a line in the compiler's log ("0:12(5):
// error: ...") below kPrefixLine is the user's.
constexpr int kPrefixLine = 100001;
constexpr int kSuffixLine = 200001;

// The interface every stage sees (docs/shader-interface.md, version 1).
std::string interfaceSource(const Scene& scene, const RenderSettings& settings,
                            const UserProgram& user) {
    std::ostringstream s;
    const std::size_t lights = std::max<std::size_t>(1, scene.lights.size());
    s << "// ---- shadediff shader interface " << kShaderInterfaceVersion << "\n"
      << "#define SD_INTERFACE_VERSION " << kShaderInterfaceVersion << "\n"
      << user.defines << R"(const int SD_POINT = 0;
const int SD_DIRECTIONAL = 1;
const int SD_SPOT = 2;
const int SD_HARD = 0;
const int SD_SMOOTH = 1;
const int SD_EXPONENT = 2;
const int SD_PHONG = 0;
const int SD_BLINN_PHONG = 1;
)"
      << "const int SD_REFLECTION = "
      << (settings.reflection == Reflection::Phong ? "SD_PHONG" : "SD_BLINN_PHONG") << ";\n"
      << "const bool SD_TWO_SIDED = " << (settings.twoSided ? "true" : "false") << ";\n"
      << "const int SD_MAX_LIGHTS = " << lights << ";\n"
      << R"(struct SdMaterial {
    vec3 ka, kd, ks;
    float ns, roughness, d;
};
struct SdLight {
    int type;
    vec3 position, direction, diffuse, specular, attenuation;
    float cos_cutoff, cos_inner, exponent;
    int falloff;
};
uniform vec3 sd_eye;
uniform vec3 sd_ambient;
uniform int sd_light_count;
uniform SdLight sd_lights[SD_MAX_LIGHTS];
uniform mat4 sd_clip_from_world;
uniform sampler2D sd_texture;
SdMaterial sd_material;
bool sd_has_texture;
)";
    // The material records the rasterizer packs (rasterizer.cpp): the
    // model's fields in field-list order, then the texture index and d.
    const int fields = shading::packedMaterialFloats();
    s << shading::glslPrelude() << "struct SdiModelMaterial {\n";
#define SD_GLSL_FIELD(T, name) s << "    " #T " " #name ";\n";
    SD_MATERIAL_FIELDS(SD_GLSL_FIELD)
#undef SD_GLSL_FIELD
    s << "};\n"
      << "layout(std430, binding = 0) readonly buffer Materials { float sdi_materialData[]; };\n"
      << "layout(std430, binding = 1) readonly buffer TriangleMaterials "
         "{ uint sdi_triangleMaterial[]; };\n"
      << "uniform uint u_triangleBase;\nuniform uint u_objectMaterial;\n"
      << "void sdiLoadMaterial(uint index) {\n    int b = int(index) * " << fields + 2
      << ";\n    SdiModelMaterial m;\n"
      << shading::glslUnpackMaterial("m", "sdi_materialData", "b")
      << "    sd_material.ka = m.ka;\n    sd_material.kd = m.kd;\n    sd_material.ks = m.ks;\n"
      << "    sd_material.ns = m.ns;\n    sd_material.roughness = m.roughness;\n"
      << "    sd_has_texture = sdi_materialData[b + " << fields << "] >= 0.0;\n"
      << "    sd_material.d = sdi_materialData[b + " << fields + 1 << "];\n}\n"
      << "#undef Real\n#undef Vec3\n";
    return s.str();
}

// The user's text, numbered from line 1: a leading #version line blanked
// (the program has its own, first), main renamed so that the generated main
// can call it.
std::string userText(const std::string& text) {
    static const std::regex version(R"(^[ \t]*#[ \t]*version[^\n]*)");
    const std::string body =
        std::regex_replace(text, version, "", std::regex_constants::format_first_only);
    return "#define main sdi_user_main\n#line 1\n" + body + "\n#undef main\n#line " +
           std::to_string(kSuffixLine) + "\n";
}

const char* kFragmentWrapper = R"(
void main() {
    sdiLoadMaterial(sdi_triangleMaterial[u_triangleBase + uint(gl_PrimitiveID)]);
    sd_colour = vec4(0.0, 0.0, 0.0, 1.0);
    sdi_user_main();
    sdi_id = u_idBase + uint(gl_PrimitiveID);
    sdi_depth = -(u_viewFromWorld * vec4(sd_position, 1.0)).z;
    vec3 n = length(sd_normal) > 0.0 ? normalize(sd_normal) : vec3(0.0, 1.0, 0.0);
    sdi_normal = vec4(SD_TWO_SIDED && !gl_FrontFacing ? -n : n, sdi_depth);
}
)";

// The compiler's first "S:L(C): message" line in the user's text, else
// its first at all; line 0 when the log has none.
struct LogLocation {
    int line = 0, column = 0;
    std::string message;
    bool user = false;
};
LogLocation firstError(const std::string& log) {
    static const std::regex re(R"((\d+):(\d+)\((\d+)\): ([^\n]*))");
    LogLocation out;
    for (std::sregex_iterator it(log.begin(), log.end(), re), end; it != end; ++it) {
        const std::smatch& m = *it;
        const int line = std::stoi(m[2]);
        LogLocation l{line, std::stoi(m[3]), m[4], line < kPrefixLine};
        if (l.user) return l;
        if (out.line == 0) out = l;
    }
    return out;
}

int countErrors(const std::string& log) {
    int n = 0;
    for (std::size_t at = log.find("error:"); at != std::string::npos;
         at = log.find("error:", at + 1))
        ++n;
    return n;
}

// The log's lines joined with "; ".
std::string oneLine(const std::string& log) {
    std::string s;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) s += (s.empty() ? "" : "; ") + line;
    return s;
}

GLuint compileUserStage(GLenum stage, const std::string& body, const char* name,
                        const UserProgram& user) {
    std::string log;
    if (const GLuint shader = tryCompileShader(stage, body, log)) return shader;
    const LogLocation where = firstError(log);
    const std::string& file = stage == GL_VERTEX_SHADER ? user.vertexFile : user.fragmentFile;
    // One line, like a compiler's first error (the CLI's last line is its
    // message); the count of the others.
    const int errors = countErrors(log);
    const std::string more =
        errors > 1 ? " (" + std::to_string(errors - 1) + " more errors in the log)" : "";
    if (where.user)
        throw Error(ExitCode::BadInput, SourceLocation{file, where.line, where.column},
                    std::string(name) + " shader does not compile: " + where.message + more);
    // Not in the user's text: a name the user declared that clashes with
    // the interface, or shadediff's own bug.
    throw Error(ExitCode::BadInput, SourceLocation{file, 0, 0},
                std::string(name) +
                    " shader does not compile with the shadediff interface (does it declare "
                    "an sd_* name itself?): " +
                    oneLine(where.message.empty() ? log : where.message));
}

}  // namespace

std::string infoLog(unsigned object, bool program) {
    GLint length = 0;
    if (program)
        glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    else
        glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    if (program)
        glGetProgramInfoLog(object, length, nullptr, log.data());
    else
        glGetShaderInfoLog(object, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

ProgramSource generateUserProgram(const Scene& scene, const RenderSettings& settings,
                                  const UserProgram& user) {
    // sd_lights is a uniform array (docs/shader-interface.md): the GL bounds
    // its size, so the interface takes at most kMaxInterfaceLights.
    if (scene.lights.size() > kMaxInterfaceLights)
        throw Error(ExitCode::BadInput,
                    (scene.file.empty() ? scene.name : scene.file) + ": " +
                        std::to_string(scene.lights.size()) +
                        " lights: the shader interface takes at most " +
                        std::to_string(kMaxInterfaceLights) +
                        " (sd_lights is a uniform array; docs/shader-interface.md)");
    ProgramSource p;
    const std::string common = interfaceSource(scene, settings, user);
    p.vertex = "#line " + std::to_string(kPrefixLine) + "\n#define SD_VERTEX_STAGE 1\n" + common +
               R"(layout(location = 0) in vec3 sd_in_position;
layout(location = 1) in vec3 sd_in_normal;
layout(location = 2) in uint sdi_in_material;
layout(location = 3) in vec2 sd_in_uv;
out vec3 sd_position;
out vec3 sd_normal;
out vec2 sd_uv;
)";
    if (!user.vertex.empty()) p.vertex += userText(user.vertex);
    p.vertex += R"(
void main() {
    sdiLoadMaterial(sdi_in_material);
    sd_position = sd_in_position;
    sd_normal = sd_in_normal;
    sd_uv = sd_in_uv;
    gl_Position = sd_clip_from_world * vec4(sd_in_position, 1.0);
)";
    p.vertex += user.vertex.empty() ? "}\n" : "    sdi_user_main();\n}\n";
    p.fragment = "#line " + std::to_string(kPrefixLine) + "\n#define SD_FRAGMENT_STAGE 1\n" +
                 common + R"(in vec3 sd_position;
in vec3 sd_normal;
in vec2 sd_uv;
layout(location = 0) out vec4 sd_colour;
layout(location = 1) out uint sdi_id;
layout(location = 2) out float sdi_depth;
layout(location = 3) out vec4 sdi_normal;
uniform uint u_idBase;
uniform mat4 u_viewFromWorld;
)" + userText(user.fragment) +
                 kFragmentWrapper;
    p.key = "user";
    return p;
}

LinkedProgram buildUserProgram(const ProgramSource& source, const UserProgram& user) {
    LinkedProgram out;
    const GLuint vertex = compileUserStage(GL_VERTEX_SHADER, source.vertex, "vertex", user);
    GLuint fragment = 0;
    try {
        fragment = compileUserStage(GL_FRAGMENT_SHADER, source.fragment, "fragment", user);
    } catch (...) {
        glDeleteShader(vertex);
        throw;
    }
    out.id = glCreateProgram();
    glAttachShader(out.id, vertex);
    glAttachShader(out.id, fragment);
    glLinkProgram(out.id);
    glDeleteShader(vertex);
    glDeleteShader(fragment);
    GLint ok = GL_FALSE;
    glGetProgramiv(out.id, GL_LINK_STATUS, &ok);
    if (!ok) {
        const std::string log = infoLog(out.id, true);
        glDeleteProgram(out.id);
        out.id = 0;
        const std::string& file = user.vertex.empty() ? user.fragmentFile : user.vertexFile;
        throw Error(ExitCode::BadInput, SourceLocation{file, 0, 0},
                    "shader program does not link (vertex outputs and fragment inputs must "
                    "match): " +
                        oneLine(log));
    }
    glCheck("glLinkProgram (user program)");
    return out;
}

void setUserUniforms(unsigned program, const Scene& scene, const glm::mat4& clipFromWorld,
                     const glm::mat4& viewFromWorld, const glm::vec3& eye) {
    const GLuint p = program;
    auto loc = [&](const std::string& name) { return glGetUniformLocation(p, name.c_str()); };
    glProgramUniformMatrix4fv(p, loc("sd_clip_from_world"), 1, GL_FALSE, &clipFromWorld[0][0]);
    glProgramUniformMatrix4fv(p, loc("u_viewFromWorld"), 1, GL_FALSE, &viewFromWorld[0][0]);
    glProgramUniform3fv(p, loc("sd_eye"), 1, &eye.x);
    glProgramUniform3fv(p, loc("sd_ambient"), 1, &scene.ambient.x);
    glProgramUniform1i(p, loc("sd_light_count"), GLint(scene.lights.size()));
    glProgramUniform1i(p, loc("sd_texture"), userTextureUnit(scene));
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const auto l = shading::toShadingLight<shading::f32::ShadingLight>(scene.lights[i]);
        const std::string b = "sd_lights[" + std::to_string(i) + "].";
        glProgramUniform1i(p, loc(b + "type"), l.type);
        glProgramUniform3fv(p, loc(b + "position"), 1, &l.position.x);
        glProgramUniform3fv(p, loc(b + "direction"), 1, &l.direction.x);
        glProgramUniform3fv(p, loc(b + "diffuse"), 1, &l.diffuse.x);
        glProgramUniform3fv(p, loc(b + "specular"), 1, &l.specular.x);
        glProgramUniform3fv(p, loc(b + "attenuation"), 1, &l.attenuation.x);
        glProgramUniform1f(p, loc(b + "cos_cutoff"), l.cosCutoff);
        glProgramUniform1f(p, loc(b + "cos_inner"), l.cosInner);
        glProgramUniform1f(p, loc(b + "exponent"), l.exponent);
        glProgramUniform1i(p, loc(b + "falloff"), l.falloff);
    }
    glCheck("setting the shader interface's uniforms");
}

std::vector<unsigned> makeUserTextures(const Scene& scene) {
    std::vector<unsigned> out;
    auto make = [&](int width, int height, const float* rows) {
        GLuint id = 0;
        glCreateTextures(GL_TEXTURE_2D, 1, &id);
        glTextureStorage2D(id, 1, GL_RGBA32F, width, height);
        glTextureSubImage2D(id, 0, 0, 0, width, height, GL_RGBA, GL_FLOAT, rows);
        glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(id, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTextureParameteri(id, GL_TEXTURE_WRAP_T, GL_REPEAT);
        out.push_back(id);
    };
    for (const Texture& t : scene.textures) {
        // GL's row 0 is t = 0, the bottom (v = 0): the image's last row.
        std::vector<glm::vec4> flipped(t.texels.size());
        for (int y = 0; y < t.height; ++y)
            std::copy_n(t.texels.begin() + std::size_t(t.height - 1 - y) * t.width, t.width,
                        flipped.begin() + std::size_t(y) * t.width);
        make(t.width, t.height, &flipped[0].x);
    }
    const float white[4] = {1, 1, 1, 1};
    make(1, 1, white);
    glCheck("uploading the shader interface's textures");
    return out;
}

std::size_t userTextureOf(const Scene& scene, const Object& o) {
    for (std::uint32_t m : o.mesh.materials)
        if (m < scene.materials.size() && scene.materials[m].texture >= 0)
            return std::size_t(scene.materials[m].texture);
    return scene.textures.size();
}

int userTextureUnit(const Scene& scene) { return int(scene.textures.size()); }

}  // namespace shadediff::raster
