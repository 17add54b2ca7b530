// The GLSL program of one render, generated for its scene and mode: the
// shared model (src/shading/model.glsl) verbatim, with SD_REFLECTION_IN_USE
// defined ahead of it so that only the reflection model in use is compiled,
// then only what the scene needs — its lights unrolled in scene order (each
// light calls its own type's function: no program branches on light type;
// past kInlineLights, read from a storage buffer instead), light count, reflection model,
// two-sidedness and shading mode as compile-time constants; where every triangle of the scene has
// one material, its values too (no storage-buffer reads per fragment).
#pragma once

#include <string>
#include <vector>

#include "src/scene/scene.h"

namespace shadediff::raster {

// Up to this many lights are compile-time constants in a generated program
// (the loop unrolls, each light's type and attenuation fold away); a scene
// with more has them read from storage buffer 2 (lightRecords), so that the
// program's text does not grow with the count: 10,000 lights as constants
// took llvmpipe over 60 s and 11.5 GB to compile, 1,000 took 2.2 s.
inline constexpr std::size_t kInlineLights = 16;

// Whether the program reads the scene's lights from storage buffer 2: past
// kInlineLights, or always with `live` values (generateProgram).
bool lightsInBuffer(const Scene& scene, bool live = false);

// The light records of storage buffer 2: each light's fields in the model's
// field-list order (shading::packFloats), from the conversion the ray tracer
// uses (toShadingLight), so both shade with the same float values.
std::vector<float> lightRecords(const Scene& scene);

struct ProgramSource {
    std::string vertex, geometry, fragment;  // geometry empty unless flat
    std::string key;                         // hash of everything that affects the binary
    // The fragment stage reads the triangle from a_triangle (v_triangle): the
    // mesh needs a provoking vertex of its own per triangle (rasterizer.cpp).
    bool triangleInput = false;
};

// Which AOVs the fragment stage writes (the colour always): a program
// without one computes nothing for it.
struct ProgramOutputs {
    bool ids = true;  // location 1: u_idBase + the triangle (R32UI)
    // With ids: the id in the colour's alpha instead, as an exact float (the
    // scene under 2^24 triangles, opaque: alpha is 1 everywhere otherwise),
    // and no location 1.
    bool idInAlpha = false;
    bool depth = true;   // eye-space depth: location 2 (R32F) without the normal, else
                         // the normal's w
    bool normal = true;  // location 3: shading normal (RGBA32F; w = depth or 0)
};

// Vertex attributes: 0 position (world), 1 normal (world), 2 material (uint),
// 3 texture coordinates (u, v up). Storage buffers: 0 materials (vec4 ka, kd,
// ks, (ns, illum, texture index or -1, d)), 1 per-triangle material index
// (all objects, uniform u_triangleBase offsets into it), 2 the lights where
// lightsInBuffer (lightRecords). Uniforms:
// u_clipFromWorld, u_viewFromWorld, u_eye, u_idBase, u_triangleBase,
// u_objectMaterial, sd_texture<i> (texture unit i; up to kInlineLights lights
// are compile-time constants). Fragment outputs: 0 colour (RGBA32F, alpha = d where the scene
// has transparency), then the AOVs of `outputs`: 1 the scene-wide triangle
// id (u_idBase, the object's first, plus the primitive: the rasterizer turns
// it back into object and primitive), 2 eye-space depth (only without the
// normal), 3 shading normal, with the depth in w.
// `live`: the lights and materials are read from their storage buffers,
// never literals, so that one program draws any values of them (explore: a
// light moved or an ns changed reuses the program instead of compiling one);
// the count and types of lights, the shading mode and the rest stay
// constants. Images are the same to float rounding.
ProgramSource generateProgram(const Scene& scene, const RenderSettings& settings,
                              const ProgramOutputs& outputs = {}, bool live = false);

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
