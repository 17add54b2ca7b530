#include "raster/bound_program.h"

#include <glad/gl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <regex>
#include <sstream>

#include "raster/gl_check.h"
#include "raster/gl_context.h"
#include "raster/user_program.h"
#include "src/scene/camera.h"
#include "src/shading/model.h"
#include "src/util/json_locations.h"

namespace shadediff::raster {
namespace {

// ---- the program's text -------------------------------------------------------

bool isIdentifierChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Byte offset of `word` as a whole identifier in `text` at or after `from`; npos if none.
std::size_t findWord(const std::string& text, const std::string& word, std::size_t from = 0) {
    for (std::size_t at = text.find(word, from); at != std::string::npos;
         at = text.find(word, at + 1)) {
        const bool before = at == 0 || !isIdentifierChar(text[at - 1]);
        const std::size_t end = at + word.size();
        const bool after = end >= text.size() || !isIdentifierChar(text[end]);
        if (before && after) return at;
    }
    return std::string::npos;
}

// The identifiers of a uniform's name: "pointLights[].constant" -> pointLights, constant.
std::vector<std::string> identifiersOf(const std::string& name) {
    std::vector<std::string> out;
    std::string current;
    for (char c : name) {
        if (isIdentifierChar(c) &&
            !(current.empty() && std::isdigit(static_cast<unsigned char>(c))))
            current += c;
        else if (!isIdentifierChar(c)) {
            if (!current.empty()) out.push_back(current);
            current.clear();
        }
    }
    if (!current.empty()) out.push_back(current);
    return out;
}

// The program declares every identifier of `name` (a lexical check: a
// binding to a name the GL optimised away is not an error, one to a name
// the text never mentions is).
bool declares(const BoundProgram& p, const std::string& name) {
    const std::vector<std::string> ids = identifiersOf(name);
    if (ids.empty()) return false;
    for (const std::string& id : ids)
        if (findWord(p.vertex, id) == std::string::npos &&
            findWord(p.fragment, id) == std::string::npos)
            return false;
    return true;
}

// Where the program declares `name`: the first line that has "uniform" (or
// `keyword`) and its first identifier, in the fragment stage, then the
// vertex stage; else its first mention.
SourceLocation declarationOf(const BoundProgram& p, const std::string& name,
                             const std::string& keyword) {
    const std::vector<std::string> ids = identifiersOf(name);
    const std::string id = ids.empty() ? name : ids.front();
    for (int pass = 0; pass < 2; ++pass)
        for (int stage = 0; stage < 2; ++stage) {
            const std::string& text = stage == 0 ? p.fragment : p.vertex;
            const std::string& file = stage == 0 ? p.fragmentFile : p.vertexFile;
            for (std::size_t at = findWord(text, id); at != std::string::npos;
                 at = findWord(text, id, at + 1)) {
                const std::size_t lineStart = text.rfind('\n', at) + 1;  // npos + 1 = 0
                const std::size_t lineEnd = text.find('\n', at);
                const std::string line = text.substr(lineStart, lineEnd - lineStart);
                if (pass == 0 && findWord(line, keyword) == std::string::npos) continue;
                return locationOfOffset(file, text, at);
            }
        }
    return {p.fragmentFile, 0, 0};
}

// ---- compiling ----------------------------------------------------------------

// The log's first line, with the rest counted.
std::string firstLine(const std::string& log) {
    std::istringstream in(log);
    std::string first, line;
    int more = 0;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        if (first.empty())
            first = line;
        else if (line.find("error") != std::string::npos)
            ++more;
    }
    if (more > 0) first += " (" + std::to_string(more) + " more errors in the log)";
    return first;
}

GLuint compileStage(GLenum stage, const std::string& text, const std::string& file) {
    const char* name = stage == GL_VERTEX_SHADER ? "vertex" : "fragment";
    const GLuint s = glCreateShader(stage);
    const char* source = text.c_str();
    const GLint length = GLint(text.size());
    glShaderSource(s, 1, &source, &length);
    glCompileShader(s);
    GLint ok = GL_FALSE;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok) return s;
    const std::string log = infoLog(s, false);
    glDeleteShader(s);
    // Mesa: "0:12(5): error: ..."; other drivers: "ERROR: 0:12: ...".
    static const std::regex mesa(R"((\d+):(\d+)\((\d+)\): ([^\n]*))");
    static const std::regex other(R"((?:ERROR|error): *\d+:(\d+): ([^\n]*))");
    std::smatch m;
    if (std::regex_search(log, m, mesa))
        throw ProgramError(ProgramFault::Compile,
                           SourceLocation{file, std::stoi(m[2]), std::stoi(m[3])},
                           std::string(name) + " shader does not compile: " + m[4].str());
    if (std::regex_search(log, m, other))
        throw ProgramError(ProgramFault::Compile, SourceLocation{file, std::stoi(m[1]), 0},
                           std::string(name) + " shader does not compile: " + m[2].str());
    throw ProgramError(ProgramFault::Compile, SourceLocation{file, 0, 0},
                       std::string(name) + " shader does not compile: " + firstLine(log));
}

// ---- quantities ---------------------------------------------------------------

enum class Kind { Mat4, Mat3, Vec3, Float, Int, Bool, Sampler, Constant };

Kind kindOf(Quantity q) {
    switch (q) {
        case Quantity::Zero:
        case Quantity::One:
            return Kind::Constant;
        case Quantity::Model:
        case Quantity::View:
        case Quantity::Projection:
        case Quantity::ModelView:
        case Quantity::ModelViewProjection:
            return Kind::Mat4;
        case Quantity::NormalMatrix:
        case Quantity::NormalMatrixView:
            return Kind::Mat3;
        case Quantity::Eye:
        case Quantity::Ambient:
        case Quantity::LightPosition:
        case Quantity::LightPositionView:
        case Quantity::LightDirection:
        case Quantity::LightDirectionView:
        case Quantity::LightDiffuse:
        case Quantity::LightSpecular:
        case Quantity::LightAttenuation:
        case Quantity::MaterialKa:
        case Quantity::MaterialKd:
        case Quantity::MaterialKs:
            return Kind::Vec3;
        case Quantity::LightCount:
        case Quantity::PointLightCount:
        case Quantity::SpotLightCount:
        case Quantity::DirectionalLightCount:
        case Quantity::LightType:
        case Quantity::LightFalloff:
            return Kind::Int;
        case Quantity::HasTexture:
            return Kind::Bool;
        case Quantity::Texture:
            return Kind::Sampler;
        default:
            return Kind::Float;
    }
}

const char* kindName(Kind k) {
    switch (k) {
        case Kind::Mat4:
            return "a mat4";
        case Kind::Mat3:
            return "a mat3";
        case Kind::Vec3:
            return "a vec3";
        case Kind::Float:
            return "a float";
        case Kind::Int:
            return "an int";
        case Kind::Bool:
            return "a bool";
        case Kind::Sampler:
            return "a sampler2D";
        case Kind::Constant:
            return "a constant";
    }
    return "";
}

std::string glTypeName(GLenum type) {
    switch (type) {
        case GL_FLOAT:
            return "float";
        case GL_FLOAT_VEC2:
            return "vec2";
        case GL_FLOAT_VEC3:
            return "vec3";
        case GL_FLOAT_VEC4:
            return "vec4";
        case GL_INT:
            return "int";
        case GL_UNSIGNED_INT:
            return "uint";
        case GL_BOOL:
            return "bool";
        case GL_FLOAT_MAT3:
            return "mat3";
        case GL_FLOAT_MAT4:
            return "mat4";
        case GL_SAMPLER_2D:
            return "sampler2D";
        default:
            return "a type shadediff does not set (GL 0x" + [&] {
                char b[16];
                std::snprintf(b, sizeof b, "%x", type);
                return std::string(b);
            }() + ")";
    }
}

// A quantity of kind `k` can set a uniform of GL type `type`.
bool fits(Kind k, GLenum type) {
    switch (type) {
        case GL_FLOAT_MAT4:
            return k == Kind::Mat4 || k == Kind::Mat3 || k == Kind::Constant;
        case GL_FLOAT_MAT3:
            return k == Kind::Mat3 || k == Kind::Constant;
        case GL_FLOAT_VEC3:
        case GL_FLOAT_VEC4:
            return k == Kind::Vec3 || k == Kind::Constant;
        case GL_FLOAT_VEC2:
            return k == Kind::Constant;
        case GL_FLOAT:
            return k == Kind::Float || k == Kind::Int || k == Kind::Bool || k == Kind::Constant;
        case GL_INT:
        case GL_UNSIGNED_INT:
        case GL_BOOL:
            return k == Kind::Int || k == Kind::Bool || k == Kind::Constant;
        case GL_SAMPLER_2D:
            return k == Kind::Sampler;
        default:
            return false;
    }
}

// A uniform's value: a matrix, a vector (w for a vec4 uniform), a number.
struct Value {
    glm::mat4 m{1.0f};
    glm::vec3 v{0.0f};
    float w = 1.0f;
    double number = 0;
};

struct Draw {
    const Object* object = nullptr;
    const Material* material = nullptr;
    std::size_t texture = 0;  // index into makeUserTextures' list
};

struct Context {
    const Scene& scene;
    CameraModel camera;
    std::vector<const Light*> lists[4];  // by LightList
};

const Light& lightOf(const Context& c, LightList list, int index) {
    static const Light missing = missingLight();
    const std::vector<const Light*>& l = c.lists[int(list)];
    return index >= 0 && std::size_t(index) < l.size() ? *l[std::size_t(index)] : missing;
}

Value valueOf(const Context& c, Quantity q, LightList list, int index, const Draw& d) {
    Value out;
    const glm::mat4 model = worldFromObject(d.object->transform);
    const Light& light = lightOf(c, list, isLightQuantity(q) ? index : -1);
    const auto l = shading::toShadingLight<shading::f32::ShadingLight>(light);
    const Material& m = *d.material;
    auto normalMatrix = [](const glm::mat4& a) {
        return glm::mat4(glm::transpose(glm::inverse(glm::mat3(a))));
    };
    switch (q) {
        case Quantity::Zero:
            out.m = glm::mat4(0.0f), out.v = glm::vec3(0.0f), out.w = 0, out.number = 0;
            break;
        case Quantity::One:
            out.v = glm::vec3(1.0f), out.number = 1;
            break;
        case Quantity::Model:
            out.m = model;
            break;
        case Quantity::View:
            out.m = c.camera.viewFromWorld;
            break;
        case Quantity::Projection:
            out.m = c.camera.clipFromView;
            break;
        case Quantity::ModelView:
            out.m = c.camera.viewFromWorld * model;
            break;
        case Quantity::ModelViewProjection:
            out.m = c.camera.clipFromWorld * model;
            break;
        case Quantity::NormalMatrix:
            out.m = normalMatrix(model);
            break;
        case Quantity::NormalMatrixView:
            out.m = normalMatrix(c.camera.viewFromWorld * model);
            break;
        case Quantity::Eye:
            out.v = c.camera.eye;
            break;
        case Quantity::Ambient:
            out.v = c.scene.ambient;
            break;
        case Quantity::LightCount:
            out.number = double(c.lists[int(LightList::All)].size());
            break;
        case Quantity::PointLightCount:
            out.number = double(c.lists[int(LightList::Point)].size());
            break;
        case Quantity::SpotLightCount:
            out.number = double(c.lists[int(LightList::Spot)].size());
            break;
        case Quantity::DirectionalLightCount:
            out.number = double(c.lists[int(LightList::Directional)].size());
            break;
        case Quantity::LightType:
            out.number = light.type == LightType::Point         ? 0
                         : light.type == LightType::Directional ? 1
                                                                : 2;
            break;
        case Quantity::LightPosition:
            out.v = l.position;
            break;
        case Quantity::LightPositionView:
            out.v = glm::vec3(c.camera.viewFromWorld * glm::vec4(l.position, 1.0f));
            break;
        case Quantity::LightDirection:
            out.v = l.direction, out.w = 0;
            break;
        case Quantity::LightDirectionView:
            out.v = glm::mat3(c.camera.viewFromWorld) * l.direction, out.w = 0;
            break;
        case Quantity::LightDiffuse:
            out.v = l.diffuse;
            break;
        case Quantity::LightSpecular:
            out.v = l.specular;
            break;
        case Quantity::LightAttenuation:
            out.v = l.attenuation;
            break;
        case Quantity::LightKc:
            out.number = l.attenuation.x;
            break;
        case Quantity::LightKl:
            out.number = l.attenuation.y;
            break;
        case Quantity::LightKq:
            out.number = l.attenuation.z;
            break;
        case Quantity::LightCosCutoff:
            out.number = l.cosCutoff;
            break;
        case Quantity::LightCosInner:
            out.number = l.cosInner;
            break;
        case Quantity::LightCutoffDegrees:
            out.number = light.cutoffDeg;
            break;
        case Quantity::LightInnerDegrees:
            out.number = light.innerDeg;
            break;
        case Quantity::LightExponent:
            out.number = l.exponent;
            break;
        case Quantity::LightFalloff:
            out.number = light.falloff == SpotFalloff::Hard         ? 0
                         : light.falloff == SpotFalloff::Smoothstep ? 1
                                                                    : 2;
            break;
        case Quantity::MaterialKa:
            out.v = m.ka;
            break;
        case Quantity::MaterialKd:
            out.v = m.kd;
            break;
        case Quantity::MaterialKs:
            out.v = m.ks;
            break;
        case Quantity::MaterialNs:
            out.number = m.ns;
            break;
        case Quantity::MaterialRoughness:
            out.number = m.roughness;
            break;
        case Quantity::MaterialD:
            out.number = m.d;
            break;
        case Quantity::Texture:
            out.number = 0;  // the texture unit
            break;
        case Quantity::HasTexture:
            out.number = m.texture >= 0 ? 1 : 0;
            break;
    }
    return out;
}

// One active uniform element ("pointLights[2].position") and the binding
// that sets it.
struct Setter {
    GLint location;
    GLenum type;
    const UniformBinding* binding;
    int index;  // the light index of the element's []; -1 if none
};

void set(GLuint p, const Setter& s, const Value& v, Quantity q) {
    const bool constant = q == Quantity::Zero || q == Quantity::One;
    switch (s.type) {
        case GL_FLOAT_MAT4:
            glProgramUniformMatrix4fv(p, s.location, 1, GL_FALSE, &v.m[0][0]);
            break;
        case GL_FLOAT_MAT3: {
            const glm::mat3 m(v.m);
            glProgramUniformMatrix3fv(p, s.location, 1, GL_FALSE, &m[0][0]);
            break;
        }
        case GL_FLOAT_VEC4:
            glProgramUniform4f(p, s.location, v.v.x, v.v.y, v.v.z,
                               constant ? float(v.number) : v.w);
            break;
        case GL_FLOAT_VEC3:
            glProgramUniform3fv(p, s.location, 1, &v.v.x);
            break;
        case GL_FLOAT_VEC2:
            glProgramUniform2f(p, s.location, float(v.number), float(v.number));
            break;
        case GL_FLOAT:
            glProgramUniform1f(p, s.location, float(v.number));
            break;
        case GL_UNSIGNED_INT:
            glProgramUniform1ui(p, s.location, GLuint(v.number));
            break;
        default:  // int, bool, sampler2D
            glProgramUniform1i(p, s.location, GLint(v.number));
            break;
    }
}

// `key` ("pointLights[].position") names `element` ("pointLights[2].position");
// `index` receives the number in place of its [] (-1 without).
bool matches(const std::string& key, const std::string& element, int& index) {
    index = -1;
    std::size_t k = 0, e = 0;
    while (k < key.size() && e < element.size()) {
        if (key.compare(k, 2, "[]") == 0 && element[e] == '[') {
            std::size_t end = e + 1;
            while (end < element.size() && std::isdigit(static_cast<unsigned char>(element[end])))
                ++end;
            if (end == e + 1 || end >= element.size() || element[end] != ']') return false;
            index = std::stoi(element.substr(e + 1, end - e - 1));
            k += 2;
            e = end + 1;
            continue;
        }
        if (key[k] != element[e]) return false;
        ++k, ++e;
    }
    return k == key.size() && e == element.size();
}

// The active uniforms, each array expanded to its elements, each element
// matched to its binding. Throws ProgramError for a binding to a name the
// program does not declare, an element left unbound, or a type mismatch.
std::vector<Setter> bindUniforms(GLuint p, const BoundProgram& bp) {
    GLint count = 0, longest = 0;
    glGetProgramiv(p, GL_ACTIVE_UNIFORMS, &count);
    glGetProgramiv(p, GL_ACTIVE_UNIFORM_MAX_LENGTH, &longest);
    std::vector<Setter> out;
    std::vector<bool> used(bp.uniforms.size(), false);
    std::vector<char> buffer(std::size_t(std::max(longest, 1)) + 1);
    for (GLint i = 0; i < count; ++i) {
        GLint size = 0;
        GLenum type = 0;
        GLsizei length = 0;
        glGetActiveUniform(p, GLuint(i), GLsizei(buffer.size()), &length, &size, &type,
                           buffer.data());
        std::string name(buffer.data(), std::size_t(length));
        if (name.rfind("gl_", 0) == 0) continue;
        std::vector<std::string> elements;
        const bool array = name.size() > 3 && name.compare(name.size() - 3, 3, "[0]") == 0;
        if (array) {
            const std::string base = name.substr(0, name.size() - 3);
            for (GLint k = 0; k < size; ++k)
                elements.push_back(base + "[" + std::to_string(k) + "]");
        } else {
            elements.push_back(name);
        }
        for (const std::string& element : elements) {
            const GLint location = glGetUniformLocation(p, element.c_str());
            if (location < 0)
                throw ProgramError(ProgramFault::Binding, declarationOf(bp, element, "uniform"),
                                   "uniform '" + element +
                                       "' is in a uniform block, which shadediff does not set "
                                       "(declare it as a plain uniform)");
            const UniformBinding* found = nullptr;
            int index = -1;
            for (std::size_t b = 0; b < bp.uniforms.size() && !found; ++b) {
                const std::string& key = bp.uniforms[b].name;
                bool ok = matches(key, element, index);
                // "lightPos" names the first element of an array too.
                if (!ok && element.size() > 3 && element.compare(element.size() - 3, 3, "[0]") == 0)
                    ok = matches(key, element.substr(0, element.size() - 3), index);
                if (ok) {
                    found = &bp.uniforms[b];
                    used[b] = true;
                }
            }
            if (!found)
                throw ProgramError(ProgramFault::Binding, declarationOf(bp, element, "uniform"),
                                   "uniform '" + element + "' is declared but " + bp.bindingsFile +
                                       " binds no quantity to it (bind it, or to \"zero\" or "
                                       "\"one\" if the model has no use for it)");
            const Kind kind = kindOf(found->quantity);
            if (!fits(kind, type))
                throw ProgramError(ProgramFault::Binding, found->where,
                                   "'" + found->name + "' is bound to '" + found->quantityText +
                                       "', " + kindName(kind) + ", but the program declares '" +
                                       element + "' as " + glTypeName(type));
            if (isLightQuantity(found->quantity) && found->lightIndex < 0 && index < 0)
                throw ProgramError(
                    ProgramFault::Binding, found->where,
                    "'" + found->name + "' is bound to the per-light '" + found->quantityText +
                        "': give the light, with [] in both names "
                        "(\"lights[].position\") or an index (\"lights[0].position\")");
            out.push_back({location, type, found, index});
        }
    }
    for (std::size_t b = 0; b < bp.uniforms.size(); ++b)
        if (!used[b] && !declares(bp, bp.uniforms[b].name))
            throw ProgramError(ProgramFault::Binding, bp.uniforms[b].where,
                               "'" + bp.uniforms[b].name + "' (bound to '" +
                                   bp.uniforms[b].quantityText + "') is not a uniform that " +
                                   bp.vertexFile + " or " + bp.fragmentFile + " declares");
    return out;
}

struct GpuObject {
    GLuint vao = 0, vertices = 0, indices = 0;
    struct Run {
        std::uint32_t material;
        GLsizei first, count;  // indices
    };
    std::vector<Run> runs;
};

// The object's mesh back in object space (objectFromWorld of its
// transform): positions, normals (through the transpose of the 3x3 of
// worldFromObject, the inverse of the normal matrix: of the length the
// normal matrix takes to 1) and uv, interleaved; triangles grouped by
// material.
GpuObject upload(const Object& o, const std::vector<std::pair<std::string, GLint>>& locations) {
    GpuObject g;
    const Mesh& mesh = o.mesh;
    const glm::dmat4 world = worldFromObjectDouble(o.transform);
    const glm::dmat4 object = glm::inverse(world);
    const glm::dmat3 toObjectNormal = glm::transpose(glm::dmat3(world));
    const bool uv = mesh.texcoords.size() == mesh.positions.size();
    std::vector<float> v(mesh.positions.size() * 8, 0.0f);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::dvec3 p = glm::dvec3(object * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
        // Not normalised: the normal matrix maps it back to the unit world
        // normal, so that a program's interpolated normalMatrix * aNormal is
        // the reference's interpolated normal (directions are the object's).
        const glm::dvec3 n = toObjectNormal * glm::dvec3(mesh.normals[i]);
        float* w = &v[8 * i];
        w[0] = float(p.x), w[1] = float(p.y), w[2] = float(p.z);
        w[3] = float(n.x), w[4] = float(n.y), w[5] = float(n.z);
        if (uv) w[6] = mesh.texcoords[i].x, w[7] = mesh.texcoords[i].y;
    }
    std::vector<std::size_t> order(mesh.triangles.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    auto materialOf = [&](std::size_t t) {
        return t < mesh.materials.size() ? mesh.materials[t] : 0u;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return materialOf(a) < materialOf(b); });
    std::vector<std::uint32_t> indices;
    for (std::size_t t : order) {
        const std::uint32_t m = materialOf(t);
        if (g.runs.empty() || g.runs.back().material != m)
            g.runs.push_back({m, GLsizei(indices.size()), 0});
        for (int k = 0; k < 3; ++k) indices.push_back(mesh.triangles[t][k]);
        g.runs.back().count += 3;
    }
    glCreateBuffers(1, &g.vertices);
    glNamedBufferStorage(g.vertices, GLsizeiptr(std::max<std::size_t>(v.size(), 1) * 4),
                         v.empty() ? nullptr : v.data(), 0);
    glCreateBuffers(1, &g.indices);
    glNamedBufferStorage(g.indices, GLsizeiptr(std::max<std::size_t>(indices.size(), 1) * 4),
                         indices.empty() ? nullptr : indices.data(), 0);
    glCreateVertexArrays(1, &g.vao);
    glVertexArrayVertexBuffer(g.vao, 0, g.vertices, 0, 8 * 4);
    glVertexArrayElementBuffer(g.vao, g.indices);
    for (const auto& [what, location] : locations) {
        if (location < 0) continue;
        const GLuint a = GLuint(location);
        glEnableVertexArrayAttrib(g.vao, a);
        glVertexArrayAttribBinding(g.vao, a, 0);
        const GLuint offset = what == "position" ? 0 : what == "normal" ? 12 : 24;
        glVertexArrayAttribFormat(g.vao, a, what == "uv" ? 2 : 3, GL_FLOAT, GL_FALSE, offset);
    }
    return g;
}

// Everything made on the context, deleted when the draw ends or throws.
struct GlObjects {
    std::shared_ptr<GlContext> context;
    GLuint program = 0, fbo = 0, colour = 0, depth = 0;
    std::vector<GpuObject> objects;
    std::vector<unsigned> textures;
    ~GlObjects() {
        if (!context) return;
        try {
            context->makeCurrent();
        } catch (const Error&) {
            return;
        }
        for (GpuObject& g : objects) {
            glDeleteVertexArrays(1, &g.vao);
            glDeleteBuffers(1, &g.vertices);
            glDeleteBuffers(1, &g.indices);
        }
        if (!textures.empty()) glDeleteTextures(GLsizei(textures.size()), textures.data());
        if (program) glDeleteProgram(program);
        if (fbo) glDeleteFramebuffers(1, &fbo);
        if (colour) glDeleteTextures(1, &colour);
        if (depth) glDeleteTextures(1, &depth);
    }
};

}  // namespace

const char* toString(Quantity q) {
    switch (q) {
        case Quantity::Zero:
            return "zero";
        case Quantity::One:
            return "one";
        case Quantity::Model:
            return "model";
        case Quantity::View:
            return "view";
        case Quantity::Projection:
            return "projection";
        case Quantity::ModelView:
            return "model_view";
        case Quantity::ModelViewProjection:
            return "model_view_projection";
        case Quantity::NormalMatrix:
            return "normal_matrix";
        case Quantity::NormalMatrixView:
            return "normal_matrix_view";
        case Quantity::Eye:
            return "eye";
        case Quantity::Ambient:
            return "ambient";
        case Quantity::LightCount:
            return "light_count";
        case Quantity::PointLightCount:
            return "point_light_count";
        case Quantity::SpotLightCount:
            return "spot_light_count";
        case Quantity::DirectionalLightCount:
            return "directional_light_count";
        case Quantity::LightType:
            return "type";
        case Quantity::LightPosition:
            return "position";
        case Quantity::LightPositionView:
            return "position_view";
        case Quantity::LightDirection:
            return "direction";
        case Quantity::LightDirectionView:
            return "direction_view";
        case Quantity::LightDiffuse:
            return "diffuse";
        case Quantity::LightSpecular:
            return "specular";
        case Quantity::LightAttenuation:
            return "attenuation";
        case Quantity::LightKc:
            return "kc";
        case Quantity::LightKl:
            return "kl";
        case Quantity::LightKq:
            return "kq";
        case Quantity::LightCosCutoff:
            return "cos_cutoff";
        case Quantity::LightCosInner:
            return "cos_inner";
        case Quantity::LightCutoffDegrees:
            return "cutoff_degrees";
        case Quantity::LightInnerDegrees:
            return "inner_degrees";
        case Quantity::LightExponent:
            return "exponent";
        case Quantity::LightFalloff:
            return "falloff";
        case Quantity::MaterialKa:
            return "ka";
        case Quantity::MaterialKd:
            return "kd";
        case Quantity::MaterialKs:
            return "ks";
        case Quantity::MaterialNs:
            return "ns";
        case Quantity::MaterialRoughness:
            return "roughness";
        case Quantity::MaterialD:
            return "d";
        case Quantity::Texture:
            return "texture";
        case Quantity::HasTexture:
            return "has_texture";
    }
    return "";
}

bool isLightQuantity(Quantity q) { return q >= Quantity::LightType && q <= Quantity::LightFalloff; }

bool isMaterialQuantity(Quantity q) {
    return q >= Quantity::MaterialKa && q <= Quantity::MaterialD;
}

const char* toString(LightList l) {
    switch (l) {
        case LightList::All:
            return "lights";
        case LightList::Point:
            return "point_lights";
        case LightList::Spot:
            return "spot_lights";
        case LightList::Directional:
            return "directional_lights";
    }
    return "";
}

const char* toString(Attribute a) {
    switch (a) {
        case Attribute::Position:
            return "position";
        case Attribute::Normal:
            return "normal";
        case Attribute::Uv:
            return "uv";
    }
    return "";
}

Light missingLight() {
    Light l;
    l.diffuse = l.specular = glm::vec3(0.0f);
    l.attenuation = glm::vec3(1.0f, 0.0f, 0.0f);
    l.direction = glm::vec3(0.0f, -1.0f, 0.0f);
    l.cutoffDeg = 45.0f;
    l.innerDeg = 30.0f;
    l.exponent = 1.0f;
    l.falloff = SpotFalloff::Hard;
    return l;
}

Frame renderBoundProgram(const Scene& scene, const BoundProgram& bp, int width, int height,
                         Backend backend) {
    GlObjects gl;
    gl.context = acquireContext(backend);
    // Compile and link.
    const GLuint vertex = compileStage(GL_VERTEX_SHADER, bp.vertex, bp.vertexFile);
    GLuint fragment = 0;
    try {
        fragment = compileStage(GL_FRAGMENT_SHADER, bp.fragment, bp.fragmentFile);
    } catch (...) {
        glDeleteShader(vertex);
        throw;
    }
    gl.program = glCreateProgram();
    glAttachShader(gl.program, vertex);
    glAttachShader(gl.program, fragment);
    glBindFragDataLocation(gl.program, 0, bp.output.c_str());
    glLinkProgram(gl.program);
    glDeleteShader(vertex);
    glDeleteShader(fragment);
    GLint ok = GL_FALSE;
    glGetProgramiv(gl.program, GL_LINK_STATUS, &ok);
    if (!ok)
        throw ProgramError(ProgramFault::Link, SourceLocation{bp.vertexFile, 0, 0},
                           "the program does not link (" + bp.vertexFile + " with " +
                               bp.fragmentFile + "): " + firstLine(infoLog(gl.program, true)));
    glCheck("linking a bound program");

    // The output, the attributes.
    const GLint output = glGetFragDataLocation(gl.program, bp.output.c_str());
    if (output < 0)
        throw ProgramError(ProgramFault::Binding, bp.outputWhere,
                           "\"output\": '" + bp.output + "' is not an output that " +
                               bp.fragmentFile + " declares");
    std::vector<std::pair<std::string, GLint>> locations;
    for (const BoundProgram::AttributeBinding& a : bp.attributes) {
        const GLint location = glGetAttribLocation(gl.program, a.name.c_str());
        if (location < 0 && findWord(bp.vertex, a.name) == std::string::npos)
            throw ProgramError(ProgramFault::Binding, a.where,
                               "attribute '" + a.name + "' (bound to '" + toString(a.attribute) +
                                   "') is not an input that " + bp.vertexFile + " declares");
        locations.push_back({toString(a.attribute), location});
    }
    {
        GLint count = 0;
        glGetProgramiv(gl.program, GL_ACTIVE_ATTRIBUTES, &count);
        char name[256];
        for (GLint i = 0; i < count; ++i) {
            GLint size = 0;
            GLenum type = 0;
            GLsizei length = 0;
            glGetActiveAttrib(gl.program, GLuint(i), sizeof name, &length, &size, &type, name);
            const std::string n(name, std::size_t(length));
            if (n.rfind("gl_", 0) == 0) continue;
            const bool bound =
                std::any_of(bp.attributes.begin(), bp.attributes.end(),
                            [&](const BoundProgram::AttributeBinding& a) { return a.name == n; });
            if (!bound)
                throw ProgramError(ProgramFault::Binding, declarationOf(bp, n, "in"),
                                   "attribute '" + n + "' is declared but " + bp.bindingsFile +
                                       " binds no attribute to it (position, normal or uv)");
        }
    }
    const std::vector<Setter> setters = bindUniforms(gl.program, bp);

    // Lights by list, camera, meshes, textures, target.
    Context c{scene, makeCameraModel(scene.camera, width, height), {}};
    for (const Light& l : scene.lights) {
        c.lists[int(LightList::All)].push_back(&l);
        const LightList list = l.type == LightType::Point         ? LightList::Point
                               : l.type == LightType::Directional ? LightList::Directional
                                                                  : LightList::Spot;
        c.lists[int(list)].push_back(&l);
    }
    for (const Object& o : scene.objects) gl.objects.push_back(upload(o, locations));
    gl.textures = makeUserTextures(scene);
    glCreateFramebuffers(1, &gl.fbo);
    glCreateTextures(GL_TEXTURE_2D, 1, &gl.colour);
    glTextureStorage2D(gl.colour, 1, GL_RGBA32F, width, height);
    glCreateTextures(GL_TEXTURE_2D, 1, &gl.depth);
    glTextureStorage2D(gl.depth, 1, GL_DEPTH_COMPONENT32F, width, height);
    glNamedFramebufferTexture(gl.fbo, GL_COLOR_ATTACHMENT0, gl.colour, 0);
    glNamedFramebufferTexture(gl.fbo, GL_DEPTH_ATTACHMENT, gl.depth, 0);
    std::vector<GLenum> buffers(std::size_t(output) + 1, GL_NONE);
    buffers[std::size_t(output)] = GL_COLOR_ATTACHMENT0;
    glNamedFramebufferDrawBuffers(gl.fbo, GLsizei(buffers.size()), buffers.data());
    if (glCheckNamedFramebufferStatus(gl.fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error(ExitCode::RenderFailure,
                    "raster: the bound program's framebuffer is incomplete");
    glCheck("setting up a bound program");

    // Draw: every object, one draw per material, its uniforms set first.
    glBindFramebuffer(GL_FRAMEBUFFER, gl.fbo);
    glViewport(0, 0, width, height);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    const glm::vec4 background(scene.image.background, 1.0f);
    glClearNamedFramebufferfv(gl.fbo, GL_COLOR, GLint(output), &background.x);
    const float one = 1.0f;
    glClearNamedFramebufferfv(gl.fbo, GL_DEPTH, 0, &one);
    glUseProgram(gl.program);
    static const Material defaultMaterial;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const GpuObject& g = gl.objects[i];
        glBindVertexArray(g.vao);
        for (const GpuObject::Run& run : g.runs) {
            Draw d;
            d.object = &scene.objects[i];
            d.material = run.material < scene.materials.size() ? &scene.materials[run.material]
                                                               : &defaultMaterial;
            d.texture =
                d.material->texture >= 0 ? std::size_t(d.material->texture) : scene.textures.size();
            glBindTextureUnit(0, gl.textures[d.texture]);
            for (const Setter& s : setters) {
                const int index = s.binding->lightIndex >= 0 ? s.binding->lightIndex : s.index;
                set(gl.program, s, valueOf(c, s.binding->quantity, s.binding->lights, index, d),
                    s.binding->quantity);
            }
            glDrawElements(GL_TRIANGLES, run.count, GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(std::uintptr_t(run.first) * 4));
        }
    }
    glFinish();
    glCheck("drawing a bound program");

    // Read back, rows top first.
    Frame frame(width, height);
    std::vector<glm::vec4> rows(frame.pixelCount());
    glNamedFramebufferReadBuffer(gl.fbo, GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    glUseProgram(0);
    glCheck("reading a bound program's frame");
    for (int y = 0; y < height; ++y)
        std::copy_n(rows.begin() + std::size_t(height - 1 - y) * width, width,
                    frame.rgba.begin() + std::size_t(y) * width);
    for (glm::vec4& p : frame.rgba) p.w = 1.0f;
    return frame;
}

}  // namespace shadediff::raster
