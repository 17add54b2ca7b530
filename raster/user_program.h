// A user's shader in the rasterizer (docs/shader-interface.md): the user
// writes main() against the sd_* interface, and shadediff prepends the
// declarations and appends the real main(), which fills sd_material from the
// scene's material records, calls the user's main and writes the AOVs. The
// lights, the eye, the ambient light and the camera are uniforms; the scene's
// geometry and buffers are the ones the built-in programs draw.
#pragma once

#include <string>
#include <vector>

#include "raster/program.h"
#include "src/scene/scene.h"

namespace shadediff::raster {

// The interface version docs/shader-interface.md describes.
inline constexpr int kShaderInterfaceVersion = 1;

// The most lights the interface's sd_lights array holds: a uniform array,
// whose size the GL bounds (llvmpipe: 16384 uniform components a stage; a
// light takes 24). generateUserProgram refuses a scene with more (exit 4);
// the built-in programs have no such limit (program.h, kInlineLights).
inline constexpr std::size_t kMaxInterfaceLights = 256;

struct UserProgram {
    std::string fragment;      // GLSL: the user's fragment stage, with its main()
    std::string fragmentFile;  // its path, for messages ("file:line: ...")
    // Optional GLSL vertex stage (Gouraud-style implementations); empty: a
    // pass-through vertex stage that feeds sd_position, sd_normal, sd_uv.
    std::string vertex;
    std::string vertexFile;
    std::string defines;  // extra text ahead of the interface (e.g. "#define X 1\n")
};

// The program for `user` on `scene`; settings.reflection fixes the constant
// SD_REFLECTION (SD_PHONG or SD_BLINN_PHONG), settings.twoSided
// SD_TWO_SIDED. The user's text keeps its own line numbers (#line), so the
// compiler's log names its lines.
ProgramSource generateUserProgram(const Scene& scene, const RenderSettings& settings,
                                  const UserProgram& user);

// A shader's (program: false) or program's info log, trailing newlines cut.
std::string infoLog(unsigned object, bool program);

// Compiles and links. A compile or link error is Error(BadInput) at the
// user's file and line ("frag.glsl:12: error: ..."), with the log.
LinkedProgram buildUserProgram(const ProgramSource& source, const UserProgram& user);

// Sets the interface's uniforms: sd_eye, sd_ambient, sd_light_count,
// sd_lights[], sd_clip_from_world (and the AOV pass's u_viewFromWorld).
void setUserUniforms(unsigned program, const Scene& scene, const glm::mat4& clipFromWorld,
                     const glm::mat4& viewFromWorld, const glm::vec3& eye);

// The textures sd_texture samples with the GL's own filtering: one per
// Scene::textures entry, rows flipped so that t = v (v up, as the scene's
// texture coordinates), bilinear, repeat wrap, no mipmaps; then a 1x1 white
// texture for objects without one. GL texture names, deleted by the caller.
std::vector<unsigned> makeUserTextures(const Scene& scene);

// The index into makeUserTextures' list that object `o` binds: the texture of
// the first of its materials that has one, else the white one.
std::size_t userTextureOf(const Scene& scene, const Object& o);

// The texture unit sd_texture reads (after the units of the built-in
// programs' samplers).
int userTextureUnit(const Scene& scene);

}  // namespace shadediff::raster
