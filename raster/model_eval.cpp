#include "raster/model_eval.h"

#include <glad/gl.h>

#include <string>

#include "raster/gl_check.h"
#include "raster/gl_context.h"
#include "raster/program.h"
#include "src/shading/model.h"
#include "src/util/error.h"

namespace shadediff::raster {
namespace {

// A case as floats: P, N, V, ambient (3 each), the reflection model, then
// the material's and the light's fields in field-list order (model.glsl).
constexpr int kCaseHeader = 13;
int caseStride() {
    return kCaseHeader + shading::packedMaterialFloats() + shading::packedLightFloats();
}

// One invocation per case: unpack, then the model's one entry point.
std::string computeSource() {
    const std::string stride = std::to_string(caseStride());
    const std::string lightBase = std::to_string(kCaseHeader + shading::packedMaterialFloats());
    return shading::glslPrelude() + shading::modelSource() + R"(
layout(local_size_x = 1) in;
layout(std430, binding = 0) readonly buffer Cases { float d[]; };
layout(std430, binding = 1) writeonly buffer Results { vec4 sd_results[]; };
ShadingLight sd_caseLight;
ShadingLight sdLight(int i) { return sd_caseLight; }
vec3 sdVec3(int b) { return vec3(d[b], d[b + 1], d[b + 2]); }
void main() {
    uint i = gl_GlobalInvocationID.x;
    int b = int(i) * )" +
           stride + R"(;
    ShadingMaterial m;
)" + shading::glslUnpackMaterial("m", "d", "b + " + std::to_string(kCaseHeader)) +
           shading::glslUnpackLight("sd_caseLight", "d", "b + " + lightBase) + R"(
    ShadingLights lights;
    lights.ambient = sdVec3(b + 9);
    lights.reflection = int(d[b + 12]);
    lights.count = 1;
    vec3 N = safeNormalize(sdVec3(b + 3), vec3(0.0, 0.0, 1.0));
    sd_results[i] = vec4(shadeSurface(sdVec3(b), N, sdVec3(b + 6), m, lights), 0.0);
}
)";
}

}  // namespace

std::vector<glm::vec3> evaluateCasesGlsl(const std::vector<shading::ModelCase>& cases,
                                         Backend backend) {
    if (cases.empty()) return {};
    auto context = createContext(backend);
    std::vector<float> records;
    records.reserve(cases.size() * std::size_t(caseStride()));
    for (const shading::ModelCase& c : cases) {
        for (const glm::dvec3& v : {c.P, c.N, c.V, c.ambient})
            records.insert(records.end(), {float(v.x), float(v.y), float(v.z)});
        records.push_back(float(c.reflection));
        shading::packFloats(shading::toFloat(c.material), records);
        shading::packFloats(shading::toFloat(c.light), records);
    }
    const std::string source = computeSource();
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
