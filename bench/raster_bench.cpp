// Rasterizer cost on the Stanford bunny (69k triangles), 1024x1024, phong
// shading, one point light: setup (cold: the first Rasterizer of the process
// with an empty program cache; warm: a second one on the same thread), and
// per-frame draw + readback with every AOV and with colour only, against a
// bare reference loop measured in the same run, in turns with them — the same
// mesh, one hand-written minimal Blinn-Phong program, draw + glFinish + float
// readback of the colour, nothing else; and that loop writing a second
// target, and reading gl_PrimitiveID too (what the AOV pass's layout costs
// by itself on this GL).
//
// Usage: raster_bench [MODELS_DIR]. Prints a table, then one JSON object.
#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "bench/bench_common.h"
#include "raster/gl_context.h"
#include "raster/rasterizer.h"
#include "src/load/scene_loader.h"
#include "src/scene/camera.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace {

using shadediff::Clock;
using shadediff::secondsSince;

constexpr int kSize = 1024, kWarmup = 3, kFrames = 15;

const char* kBareVertex = R"(#version 450 core
layout(location = 0) in vec3 p; layout(location = 1) in vec3 n;
uniform mat4 clipFromWorld; out vec3 wp; out vec3 wn;
void main() { wp = p; wn = n; gl_Position = clipFromWorld * vec4(p, 1.0); })";
// SECOND: 1 where the program also writes a second target (the normal
// and the fragment's distance, as the rasterizer's AOV pass does); PRIMITIVE_ID:
// 1 where it also writes gl_PrimitiveID into the colour's alpha (as the AOV
// pass writes the triangle id).
const char* kBareFragment = R"(
in vec3 wp; in vec3 wn; layout(location = 0) out vec4 colour;
#if SECOND
layout(location = 1) out vec4 second;
#endif
uniform vec3 eye; uniform vec3 lightPos;
void main() {
    vec3 N = normalize(wn); vec3 d = lightPos - wp; float r2 = dot(d, d); vec3 L = d / sqrt(r2);
    vec3 V = normalize(eye - wp); vec3 H = normalize(L + V); float nl = max(dot(N, L), 0.0);
    float s = nl > 0.0 ? pow(max(dot(N, H), 0.0), 40.0) : 0.0;
    colour = vec4(vec3(0.04) + 0.15 / r2 * (0.7 * nl + 0.4 * s), 1.0);
#if SECOND
    second = vec4(N, length(eye - wp));
#endif
#if PRIMITIVE_ID
    colour.a = float(uint(gl_PrimitiveID));
#endif
})";

GLuint compile(GLenum type, const char* src, const char* prelude = "") {
    GLuint s = glCreateShader(type);
    const char* parts[] = {prelude, src};
    glShaderSource(s, 2, parts, nullptr);
    glCompileShader(s);
    return s;
}

// The bare loop: nothing but what any GL program would do, on a context of
// its own (made current before each frame). With `second`, the program
// also writes an RGBA32F target, cleared, drawn and read back as the
// colour: what any layout of two targets pays on this GL; with
// `primitiveId`, it also reads gl_PrimitiveID.
struct BareLoop {
    std::unique_ptr<shadediff::raster::GlContext> context;
    GLuint program = 0, vao = 0, fbo = 0;
    GLsizei indexCount = 0;
    double setupSeconds = 0;
    bool second = false;
    std::vector<float> pixels, secondPixels;

    BareLoop(const shadediff::Scene& scene, bool secondTarget, bool primitiveId)
        : second(secondTarget) {
        const Clock::time_point start = Clock::now();
        context = shadediff::raster::createContext(shadediff::raster::Backend::OSMesa);
        const shadediff::Mesh& mesh = scene.objects[0].mesh;
        program = glCreateProgram();
        glAttachShader(program, compile(GL_VERTEX_SHADER, kBareVertex));
        const std::string prelude = std::string("#version 450 core\n#define SECOND ") +
                                    (second ? "1" : "0") + "\n#define PRIMITIVE_ID " +
                                    (primitiveId ? "1" : "0") + "\n";
        glAttachShader(program, compile(GL_FRAGMENT_SHADER, kBareFragment, prelude.c_str()));
        glLinkProgram(program);
        std::vector<float> vertices;
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            for (const glm::vec3& v : {mesh.positions[i], mesh.normals[i]})
                vertices.insert(vertices.end(), {v.x, v.y, v.z});
        GLuint vbo, ebo, colour, depth;
        glCreateBuffers(1, &vbo);
        glNamedBufferStorage(vbo, GLsizeiptr(vertices.size() * 4), vertices.data(), 0);
        glCreateBuffers(1, &ebo);
        glNamedBufferStorage(ebo, GLsizeiptr(mesh.triangles.size() * 12), mesh.triangles.data(), 0);
        indexCount = GLsizei(mesh.triangles.size() * 3);
        glCreateVertexArrays(1, &vao);
        glVertexArrayVertexBuffer(vao, 0, vbo, 0, 24);
        glVertexArrayElementBuffer(vao, ebo);
        for (GLuint a = 0; a < 2; ++a) {
            glEnableVertexArrayAttrib(vao, a);
            glVertexArrayAttribBinding(vao, a, 0);
            glVertexArrayAttribFormat(vao, a, 3, GL_FLOAT, GL_FALSE, a * 12);
        }
        glCreateTextures(GL_TEXTURE_2D, 1, &colour);
        glTextureStorage2D(colour, 1, GL_RGBA32F, kSize, kSize);
        glCreateTextures(GL_TEXTURE_2D, 1, &depth);
        glTextureStorage2D(depth, 1, GL_DEPTH_COMPONENT32F, kSize, kSize);
        glCreateFramebuffers(1, &fbo);
        glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, colour, 0);
        glNamedFramebufferTexture(fbo, GL_DEPTH_ATTACHMENT, depth, 0);
        if (second) {
            GLuint extra;
            glCreateTextures(GL_TEXTURE_2D, 1, &extra);
            glTextureStorage2D(extra, 1, GL_RGBA32F, kSize, kSize);
            glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT1, extra, 0);
            const GLenum both[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
            glNamedFramebufferDrawBuffers(fbo, 2, both);
            secondPixels.resize(std::size_t(kSize) * kSize * 4);
        }
        const shadediff::CameraModel cam = shadediff::makeCameraModel(scene.camera, kSize, kSize);
        glProgramUniformMatrix4fv(program, glGetUniformLocation(program, "clipFromWorld"), 1,
                                  GL_FALSE, glm::value_ptr(cam.clipFromWorld));
        glProgramUniform3fv(program, glGetUniformLocation(program, "eye"), 1, &cam.eye.x);
        glProgramUniform3fv(program, glGetUniformLocation(program, "lightPos"), 1,
                            &scene.lights[0].position.x);
        glEnable(GL_DEPTH_TEST);
        glFinish();
        setupSeconds = secondsSince(start);
        pixels.resize(std::size_t(kSize) * kSize * 4);
    }

    // One frame: clear, draw, glFinish, float readback of the colour (seconds).
    double frame() {
        context->makeCurrent();
        const Clock::time_point t = Clock::now();
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, kSize, kSize);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glUseProgram(program);
        glBindVertexArray(vao);
        glDrawElements(GL_TRIANGLES, indexCount, GL_UNSIGNED_INT, nullptr);
        glFinish();
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
        glNamedFramebufferReadBuffer(fbo, GL_COLOR_ATTACHMENT0);
        glReadPixels(0, 0, kSize, kSize, GL_RGBA, GL_FLOAT, pixels.data());
        if (second) {
            glNamedFramebufferReadBuffer(fbo, GL_COLOR_ATTACHMENT1);
            glReadPixels(0, 0, kSize, kSize, GL_RGBA, GL_FLOAT, secondPixels.data());
        }
        return secondsSince(t);
    }
};

}  // namespace

int main(int argc, char** argv) {
    namespace fs = std::filesystem;
    const std::string obj =
        shadediff::bench::bunnyPath(argc, argv, "raster_bench", SHADEDIFF_MODELS_DIR);
    if (obj.empty()) return 4;
    try {
        shadediff::Scene scene = shadediff::loadSceneFromText(
            "bunny-raster.json", shadediff::bench::bunnySceneText(obj));
        const fs::path cache =
            fs::temp_directory_path() / ("shadediff_bench_cache_" + std::to_string(getpid()));
        fs::remove_all(cache);
        shadediff::raster::Options options;
        options.render = scene.render;
        options.programCache = cache.string();
        double load[3] = {0, 0, 0};
        getloadavg(load, 3);
        // Cold: the first Rasterizer of this process, on a fresh context,
        // with an empty program cache folder. Warm: a second Rasterizer of the
        // same scene and size on the same thread once the first is gone (what
        // run's modes and sweep's configurations do): it takes the program and
        // framebuffers the first one left with the thread's context.
        shadediff::raster::Timings cold, warm;
        { cold = shadediff::raster::Rasterizer(scene, options).timings(); }
        { warm = shadediff::raster::Rasterizer(scene, options).timings(); }
        // The three loops alive at once, one frame of each per round, in turns.
        shadediff::raster::Rasterizer all(scene, options);
        shadediff::raster::Options colourOptions = options;
        colourOptions.aovs = false;
        shadediff::raster::Rasterizer colourOnly(scene, colourOptions);
        shadediff::raster::Options noNormalOptions = options;
        noNormalOptions.normals = false;
        shadediff::raster::Rasterizer noNormal(scene, noNormalOptions);
        BareLoop bare(scene, false, false), bareTwo(scene, true, false),
            bareTwoId(scene, true, true);
        shadediff::Frame allFrame, colourFrame, noNormalFrame;
        std::vector<double> allMs, drawMs, readbackMs, colourMs, noNormalMs, bareMs, bareTwoMs,
            bareTwoIdMs;
        for (int i = 0; i < kWarmup + kFrames; ++i) {
            all.draw(allFrame);
            colourOnly.draw(colourFrame);
            noNormal.draw(noNormalFrame);
            const double b = bare.frame(), b2 = bareTwo.frame(), b3 = bareTwoId.frame();
            if (i < kWarmup) continue;
            bareTwoMs.push_back(1e3 * b2);
            bareTwoIdMs.push_back(1e3 * b3);
            const shadediff::raster::Timings& t = all.timings();
            allMs.push_back(1e3 * (t.drawSeconds + t.readbackSeconds));
            drawMs.push_back(1e3 * t.drawSeconds);
            readbackMs.push_back(1e3 * t.readbackSeconds);
            colourMs.push_back(
                1e3 * (colourOnly.timings().drawSeconds + colourOnly.timings().readbackSeconds));
            noNormalMs.push_back(
                1e3 * (noNormal.timings().drawSeconds + noNormal.timings().readbackSeconds));
            bareMs.push_back(1e3 * b);
        }
        fs::remove_all(cache);
        using shadediff::bench::median;
        const double bareFrame = median(bareMs), allFrameMs = median(allMs),
                     colourFrameMs = median(colourMs), noNormalFrameMs = median(noNormalMs),
                     bareTwoFrame = median(bareTwoMs), bareTwoIdFrame = median(bareTwoIdMs);
        const double setupCold = 1e3 * cold.setupSeconds, setupWarm = 1e3 * warm.setupSeconds;
        const char* lp = std::getenv("LP_NUM_THREADS");
        std::printf("raster: stanford-bunny %zu triangles, %dx%d, phong shading, one point light\n",
                    scene.triangleCount(), kSize, kSize);
        std::printf("  %s, LP_NUM_THREADS=%s, load average %.2f %.2f %.2f\n",
                    all.timings().renderer.c_str(), lp ? lp : "(unset: one per core)", load[0],
                    load[1], load[2]);
        std::printf(
            "  frames: median of %d rounds after %d warm-up; each round one frame of each loop,\n"
            "  in turns (all AOVs, colour only, no normal, the three bare loops)\n",
            kFrames, kWarmup);
        std::printf("  bare loop (draw + glFinish + float readback of colour): %.1f ms\n",
                    bareFrame);
        std::printf(
            "  every AOV (ids, depth, normal): %.1f ms (draw %.1f + readback %.1f) -> %.2fx bare "
            "(goal <= 1.10)\n",
            allFrameMs, median(drawMs), median(readbackMs), allFrameMs / bareFrame);
        std::printf(
            "  ids and depth, no normal (Options::normals = false): %.1f ms -> %.2fx bare\n",
            noNormalFrameMs, noNormalFrameMs / bareFrame);
        std::printf("  colour only (Options::aovs = false): %.1f ms -> %.2fx bare (goal <= 1.05)\n",
                    colourFrameMs, colourFrameMs / bareFrame);
        std::printf(
            "  bare loop writing a second RGBA32F target too (normal, distance): %.1f ms -> "
            "%.2fx bare\n",
            bareTwoFrame, bareTwoFrame / bareFrame);
        std::printf(
            "  the same reading gl_PrimitiveID into the colour's alpha: %.1f ms -> %.2fx bare\n",
            bareTwoIdFrame, bareTwoIdFrame / bareFrame);
        std::printf(
            "  setup warm (second Rasterizer on the thread): %.1f ms (program %.1f%s) (goal <= "
            "50)\n",
            setupWarm, 1e3 * warm.compileSeconds, warm.programFromCache ? ", cache" : "");
        std::printf(
            "  setup cold (first Rasterizer in the process, empty program cache): %.1f ms "
            "(program %.1f; context %.1f more) (goal <= 300)\n",
            setupCold, 1e3 * cold.compileSeconds, 1e3 * cold.contextSeconds);
        std::printf(
            "{\"benchmark\": \"raster_bunny_1024\", \"bare_frame_ms\": %.2f, \"frame_ms\": %.2f, "
            "\"draw_ms\": %.2f, \"readback_ms\": %.2f, \"ratio_vs_bare\": %.3f, "
            "\"ratio_goal\": 1.10, \"colour_only_ms\": %.2f, \"colour_only_ratio_vs_bare\": %.3f, "
            "\"colour_only_ratio_goal\": 1.05, \"no_normal_ms\": %.2f, "
            "\"no_normal_ratio_vs_bare\": %.3f, \"bare_two_targets_ms\": %.2f, "
            "\"bare_two_targets_ratio_vs_bare\": %.3f, \"bare_two_targets_primitive_id_ms\": %.2f, "
            "\"bare_two_targets_primitive_id_ratio_vs_bare\": %.3f, \"setup_warm_ms\": %.1f, "
            "\"setup_warm_goal_ms\": 50, "
            "\"setup_cold_ms\": %.1f, \"setup_cold_goal_ms\": 300, \"load_average\": %.2f, "
            "\"lp_num_threads\": \"%s\"}\n",
            bareFrame, allFrameMs, median(drawMs), median(readbackMs), allFrameMs / bareFrame,
            colourFrameMs, colourFrameMs / bareFrame, noNormalFrameMs, noNormalFrameMs / bareFrame,
            bareTwoFrame, bareTwoFrame / bareFrame, bareTwoIdFrame, bareTwoIdFrame / bareFrame,
            setupWarm, setupCold, load[0], lp ? lp : "default");
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "raster_bench: %s\n", e.what());
        return int(e.code());
    }
    return 0;
}
