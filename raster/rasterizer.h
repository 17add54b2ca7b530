// The rasterizer: OpenGL 4.5 core on a headless context, evaluating the same
// shading model (src/shading/model.glsl, embedded) per triangle (flat), per
// vertex (gouraud) or per fragment (phong), through the same camera matrices
// as the ray tracer, so the two images line up pixel for pixel.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "raster/user_program.h"
#include "src/image/frame.h"
#include "src/scene/scene.h"

namespace shadediff::raster {

// Which headless GL: OSMesa (default; Mesa < 25.1) or EGL (device platform,
// else surfaceless: Mesa here, a GPU driver elsewhere).
enum class Backend { OSMesa, Egl };
const char* toString(Backend b);  // "osmesa", "egl"
// Every backend, for parseEnum / enumNames (src/scene/scene.h).
inline constexpr Backend kBackends[] = {Backend::OSMesa, Backend::Egl};

struct Options {
    RenderSettings render;  // shading (flat, gouraud, phong; exact draws as phong),
                            // reflection, interpolation, msaa, twoSided (spp unused)
    int width = 0;          // pixels; 0 = the scene's image size
    int height = 0;         // pixels; 0 = the scene's image size
    Backend backend = Backend::OSMesa;
    // Where linked program binaries are kept between runs; empty: the
    // default ($SHADEDIFF_CACHE_DIR, else $XDG_CACHE_HOME/shadediff, else
    // ~/.cache/shadediff); "none": no cache.
    std::string programCache;
    // false: colour only, no AOV targets, cleared, written or read back (for
    // timing and sweeps, where only the image is compared).
    bool aovs = true;
    // With aovs: the normal AOV too (Frame::normal; EXRs carry it as N.X N.Y
    // N.Z). false: object and primitive ids and depth only, Frame::normal
    // empty, one render target fewer.
    bool normals = true;
    // The generated program reads the lights and materials from storage
    // buffers, never literals (raster/program.h, generateProgram's `live`):
    // a scene that differs only in their values reuses the program.
    bool liveValues = false;
    // A user's shader (raster/user_program.h) in place of the generated
    // program; render.shading is then only a label.
    std::optional<UserProgram> user;
};

struct Timings {
    double contextSeconds = 0.0;    // creating the GL context and loading entry points
    double setupSeconds = 0.0;      // generating, compiling/linking (or loading) the program,
                                    // uploading meshes, materials and lights, framebuffers
    double compileSeconds = 0.0;    // the program part of setupSeconds
    bool programFromCache = false;  // the linked program came from the binary cache
    bool programReused = false;     // an earlier Rasterizer on the context left it (no compile)
    double drawSeconds = 0.0;       // clear + draw every object + MSAA resolve, to glFinish
    double readbackSeconds = 0.0;   // glReadPixels of colour and AOVs, rows flipped
    int samples = 1;                // colour samples per pixel the GL really used
    // The AOV render targets the draws write besides the colour and the
    // depth buffer ("id", "id in alpha", "depth", "normal"), as attached at
    // setup: empty with Options::aovs false (the program has no AOV output).
    std::vector<std::string> aovTargets;
    std::size_t aovValuesRead = 0;  // AOV planes x pixels the last draw read back
    std::string renderer;           // GL_RENDERER, GL_VERSION
};

// A scene uploaded to a GL context, ready to draw repeatedly. Not copyable;
// use it on the thread that created it.
class Rasterizer {
public:
    // Throws Error(RenderFailure) when no context can be made (naming the
    // backend and what failed), a shader does not compile (with the GLSL log
    // and the generated source's line) or a GL call fails.
    Rasterizer(const Scene& scene, const Options& options);
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    // Draws and reads back one frame: linear RGBA (alpha 1) with every AOV.
    // MSAA: colour is the resolve (mean) of the samples; the AOVs (depth,
    // normal, object and primitive id) come from a second, single-sample pass,
    // i.e. from the pixel centre, the rule the ray tracer follows.
    Frame draw();
    // The same into `frame`, reusing its memory when it already has this
    // size and every AOV (the way to draw repeatedly without reallocating).
    void draw(Frame& frame);
    // What the first draw into `frame` costs once, without a whole frame's
    // work: the same passes clipped to one pixel (a 1x1 scissor box), to
    // glFinish, and no readback. llvmpipe makes (or loads from Mesa's disk
    // cache) the machine code of a program at its first draw, not at link.
    // `frame` is reshaped (allocated and zeroed) when draw() would; its
    // contents are otherwise left. The next draw() is a frame like any other.
    void warmUp(Frame& frame);

    const Timings& timings() const { return timings_; }
    // The generated GLSL (vertex, geometry or empty, fragment), for inspection.
    const std::vector<std::string>& sources() const;
    // The sample positions the GL reports for the colour pass, converted to
    // shadediff's pixel convention (offsets in [0, 1)^2 from the top-left, y down).
    std::vector<glm::vec2> samplePositions() const;
    // Sets a uint uniform of the program for the next draws (a user
    // program's switches); a name the program lacks is ignored.
    void setUniform(const std::string& name, unsigned value);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    Timings timings_;
};

// One frame in one call (context, setup, draw, readback).
Frame render(const Scene& scene, const Options& options, Timings* timings = nullptr);

}  // namespace shadediff::raster
