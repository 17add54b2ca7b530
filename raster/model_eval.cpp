#include "raster/model_eval.h"

#include <glad/gl.h>

#include <string>

#include "raster/gl_check.h"
#include "raster/gl_context.h"
#include "raster/program.h"
#include "src/error.h"
#include "src/shading/model.h"

namespace shadediff::raster {
namespace {

// 14 vec4 per case, std430: see kCompute.
constexpr int kVec4PerCase = 14;

const char* kCompute = R"(
layout(local_size_x = 1) in;
struct CaseRecord {
    vec4 P, N, V, ambient, ka, kd, ks;
    vec4 material;  // ns, illum, reflection, light type
    vec4 lightPosition, lightDirection, diffuse, specular, attenuation;
    vec4 spot;      // falloff, cosCutoff, cosInner, exponent
};
layout(std430, binding = 0) readonly buffer Cases { CaseRecord sd_cases[]; };
layout(std430, binding = 1) writeonly buffer Results { vec4 sd_results[]; };
void main() {
    uint i = gl_GlobalInvocationID.x;
    CaseRecord r = sd_cases[i];
    ShadingMaterial m;
    m.ka = r.ka.xyz; m.kd = r.kd.xyz; m.ks = r.ks.xyz; m.ns = r.material.x;
    m.illum = int(r.material.y);
    ShadingLight l;
    l.type = int(r.material.w);
    l.position = r.lightPosition.xyz; l.direction = r.lightDirection.xyz;
    l.diffuse = r.diffuse.xyz; l.specular = r.specular.xyz; l.attenuation = r.attenuation.xyz;
    l.falloff = int(r.spot.x); l.cosCutoff = r.spot.y; l.cosInner = r.spot.z; l.exponent = r.spot.w;
    vec3 N = safeNormalize(r.N.xyz, vec3(0.0, 0.0, 1.0));
    vec3 c = ambientTerm(m, r.ambient.xyz) + shadeLight(r.P.xyz, N, r.V.xyz, m, l, int(r.material.z));
    sd_results[i] = vec4(finish(c), 0.0);
}
)";

}  // namespace

std::vector<glm::vec3> evaluateCasesGlsl(const std::vector<shading::ModelCase>& cases,
                                         Backend backend) {
    if (cases.empty()) return {};
    auto context = createContext(backend);
    std::vector<float> records;
    records.reserve(cases.size() * kVec4PerCase * 4);
    auto push = [&](glm::dvec3 v, double w = 0.0) {
        records.insert(records.end(), {float(v.x), float(v.y), float(v.z), float(w)});
    };
    for (const shading::ModelCase& c : cases) {
        push(c.P);
        push(c.N);
        push(c.V);
        push(c.ambient);
        push(c.ka);
        push(c.kd);
        push(c.ks);
        records.insert(records.end(),
                       {float(c.ns), float(c.illum), float(c.reflection), float(c.lightType)});
        push(c.lightPosition);
        push(c.lightDirection);
        push(c.diffuse);
        push(c.specular);
        push(c.attenuation);
        records.insert(records.end(), {float(c.falloff), float(c.cosCutoff), float(c.cosInner),
                                       float(c.exponent)});
    }
    const std::string source =
        "#define Real float\n#define Vec3 vec3\n" + shading::modelSource() + kCompute;
    const GLuint shader = compileShader(GL_COMPUTE_SHADER, source, "compute");
    GLuint program = glCreateProgram();
    glAttachShader(program, shader);
    glLinkProgram(program);
    glDeleteShader(shader);
    GLuint buffers[2];
    glCreateBuffers(2, buffers);
    glNamedBufferStorage(buffers[0], GLsizeiptr(records.size() * 4), records.data(), 0);
    glNamedBufferStorage(buffers[1], GLsizeiptr(cases.size() * 16), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
    glUseProgram(program);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffers[0]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, buffers[1]);
    glDispatchCompute(GLuint(cases.size()), 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> results(cases.size() * 4);
    glGetNamedBufferSubData(buffers[1], 0, GLsizeiptr(results.size() * 4), results.data());
    glCheck("glDispatchCompute (stability cases)");
    glDeleteBuffers(2, buffers);
    glDeleteProgram(program);
    std::vector<glm::vec3> out;
    for (std::size_t i = 0; i < cases.size(); ++i)
        out.emplace_back(results[4 * i], results[4 * i + 1], results[4 * i + 2]);
    return out;
}

}  // namespace shadediff::raster
