// The GLSL program of one render, generated for its scene and mode: the
// shared model (src/shading/model.glsl) verbatim, with SD_REFLECTION_IN_USE
// defined ahead of it so that only the reflection model in use is compiled,
// then only what the scene needs — its lights unrolled in scene order (each
// light calls its own type's function: no program branches on light type),
// light count, reflection model, two-sidedness and shading mode as
// compile-time constants.
#pragma once

#include <string>
#include <vector>

#include "src/scene.h"

namespace shadediff::raster {

struct ProgramSource {
    std::string vertex, geometry, fragment;  // geometry empty unless flat
    std::string key;                         // hash of everything that affects the binary
};

// Vertex attributes: 0 position (world), 1 normal (world), 2 material (uint),
// 3 texture coordinates (u, v up). Storage buffers: 0 materials (vec4 ka, kd,
// ks, (ns, illum, texture index or -1, d)), 1 per-triangle material index
// (all objects, uniform u_triangleBase offsets into it). Uniforms:
// u_clipFromWorld, u_viewFromWorld, u_eye, u_ambient, u_objectId,
// u_triangleBase, u_objectMaterial, sd_texture<i> (texture unit i; lights
// are compile-time constants). Fragment outputs: 0 colour (RGBA32F, alpha =
// d where the scene has transparency), 1 object id, 2 primitive id (R32UI),
// 3 eye-space depth (R32F), 4 shading normal (RGBA32F).
ProgramSource generateProgram(const Scene& scene, const RenderSettings& settings);

// True when some triangle of `o` has a material with d < 1: the rasterizer
// draws it blended, after the opaque objects.
bool transparentObject(const Scene& scene, const Object& o);

// True when each object's triangles all share one material: the program then
// takes it from the uniform u_objectMaterial instead of a per-triangle lookup.
bool singleMaterialObjects(const Scene& scene);

struct LinkedProgram {
    unsigned id = 0;         // GL program object
    bool fromCache = false;  // loaded with glProgramBinary
    double seconds = 0.0;    // compile + link, or the cache load
};

// Compiles and links (or loads from `cacheDir`, "" = none). Throws
// Error(RenderFailure) with the info log and the offending generated line.
LinkedProgram buildProgram(const ProgramSource& source, const std::string& cacheDir);

// Compiles one stage ("#version 450 core" is prepended to `body`). Throws
// Error(RenderFailure) with the info log and the offending generated line;
// `name` ("vertex", "compute", ...) names the stage in the message.
// Compiles `body` after "#version 450 core": the shader, or 0 with the
// compiler's log in `log` (the failed shader deleted).
unsigned tryCompileShader(unsigned stage, const std::string& body, std::string& log);
unsigned compileShader(unsigned stage, const std::string& body, const char* name);

// The program cache folder for Options::programCache (see rasterizer.h).
std::string programCacheDir(const std::string& option);

}  // namespace shadediff::raster
