// Rasterizer cost on the Stanford bunny (69k triangles), 1024x1024, phong
// shading, one point light: setup (cold and with a warm program cache),
// per-frame draw and readback, against a bare reference loop measured in the
// same run — the same mesh, one hand-written minimal Blinn-Phong program,
// draw + glFinish + float readback of the colour, nothing else.
//
// Usage: raster_bench [MODELS_DIR]. Prints a table, then one JSON object.
#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "bench/bench_common.h"
#include "raster/gl_context.h"
#include "raster/rasterizer.h"
#include "src/camera.h"
#include "src/error.h"
#include "src/scene_loader.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}
constexpr int kSize = 1024, kWarmup = 3, kFrames = 15;

const char* kBareVertex = R"(#version 450 core
layout(location = 0) in vec3 p; layout(location = 1) in vec3 n;
uniform mat4 clipFromWorld; out vec3 wp; out vec3 wn;
void main() { wp = p; wn = n; gl_Position = clipFromWorld * vec4(p, 1.0); })";
const char* kBareFragment = R"(#version 450 core
in vec3 wp; in vec3 wn; out vec4 colour;
uniform vec3 eye; uniform vec3 lightPos;
void main() {
    vec3 N = normalize(wn); vec3 d = lightPos - wp; float r2 = dot(d, d); vec3 L = d / sqrt(r2);
    vec3 V = normalize(eye - wp); vec3 H = normalize(L + V); float nl = max(dot(N, L), 0.0);
    float s = nl > 0.0 ? pow(max(dot(N, H), 0.0), 40.0) : 0.0;
    colour = vec4(vec3(0.04) + 0.15 / r2 * (0.7 * nl + 0.4 * s), 1.0);
})";

GLuint compile(GLenum type, const char* src) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    return s;
}

struct BareResult {
    double setup, frame;
};

// The bare loop: nothing but what any GL program would do.
BareResult bareLoop(const shadediff::Scene& scene) {
    const Clock::time_point start = Clock::now();
    auto context = shadediff::raster::createContext(shadediff::raster::Backend::OSMesa);
    const shadediff::Mesh& mesh = scene.objects[0].mesh;
    GLuint program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, kBareVertex));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, kBareFragment));
    glLinkProgram(program);
    std::vector<float> vertices;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        for (const glm::vec3& v : {mesh.positions[i], mesh.normals[i]})
            vertices.insert(vertices.end(), {v.x, v.y, v.z});
    GLuint vbo, ebo, vao, fbo, colour, depth;
    glCreateBuffers(1, &vbo);
    glNamedBufferStorage(vbo, GLsizeiptr(vertices.size() * 4), vertices.data(), 0);
    glCreateBuffers(1, &ebo);
    glNamedBufferStorage(ebo, GLsizeiptr(mesh.triangles.size() * 12), mesh.triangles.data(), 0);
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
    const shadediff::CameraModel cam = shadediff::makeCameraModel(scene.camera, kSize, kSize);
    glProgramUniformMatrix4fv(program, glGetUniformLocation(program, "clipFromWorld"), 1, GL_FALSE,
                              glm::value_ptr(cam.clipFromWorld));
    glProgramUniform3fv(program, glGetUniformLocation(program, "eye"), 1, &cam.eye.x);
    glProgramUniform3fv(program, glGetUniformLocation(program, "lightPos"), 1,
                        &scene.lights[0].position.x);
    glEnable(GL_DEPTH_TEST);
    glFinish();
    BareResult r{since(start), 0};
    std::vector<float> pixels(std::size_t(kSize) * kSize * 4);
    std::vector<double> frames;
    for (int i = 0; i < kWarmup + kFrames; ++i) {
        const Clock::time_point t = Clock::now();
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, kSize, kSize);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glUseProgram(program);
        glBindVertexArray(vao);
        glDrawElements(GL_TRIANGLES, GLsizei(mesh.triangles.size() * 3), GL_UNSIGNED_INT, nullptr);
        glFinish();
        glReadPixels(0, 0, kSize, kSize, GL_RGBA, GL_FLOAT, pixels.data());
        if (i >= kWarmup) frames.push_back(since(t));
    }
    r.frame = shadediff::bench::median(frames);
    return r;
}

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
        // Cold: an empty program cache. Warm: a second Rasterizer finds it.
        double cold = 0, warm = 0, coldContext = 0, warmContext = 0, coldProgram = 0,
               warmProgram = 0;
        std::vector<double> draw, readback;
        std::string renderer;
        {
            shadediff::raster::Rasterizer r(scene, options);
            cold = r.timings().setupSeconds;
            coldProgram = r.timings().compileSeconds;
            coldContext = r.timings().contextSeconds;
            renderer = r.timings().renderer;
        }
        {
            shadediff::raster::Rasterizer r(scene, options);
            warm = r.timings().setupSeconds;
            warmProgram = r.timings().compileSeconds;
            warmContext = r.timings().contextSeconds;
            if (!r.timings().programFromCache) std::fprintf(stderr, "raster_bench: cache missed\n");
            shadediff::Frame frame;
            for (int i = 0; i < kWarmup + kFrames; ++i) {
                r.draw(frame);
                if (i < kWarmup) continue;
                draw.push_back(r.timings().drawSeconds);
                readback.push_back(r.timings().readbackSeconds);
            }
        }
        // The same renderer drawing colour only (Options::aovs = false).
        std::vector<double> colourOnly;
        {
            shadediff::raster::Options o = options;
            o.aovs = false;
            shadediff::raster::Rasterizer r(scene, o);
            shadediff::Frame frame;
            for (int i = 0; i < kWarmup + kFrames; ++i) {
                r.draw(frame);
                if (i >= kWarmup)
                    colourOnly.push_back(r.timings().drawSeconds + r.timings().readbackSeconds);
            }
        }
        fs::remove_all(cache);
        const BareResult bare = bareLoop(scene);
        const double colour = shadediff::bench::median(colourOnly);
        const double ours = shadediff::bench::median(draw) + shadediff::bench::median(readback);
        const char* lp = std::getenv("LP_NUM_THREADS");
        std::printf("raster: stanford-bunny %zu triangles, %dx%d, phong shading, one point light\n",
                    scene.triangleCount(), kSize, kSize);
        std::printf("  %s, LP_NUM_THREADS=%s\n", renderer.c_str(),
                    lp ? lp : "(unset: one per core)");
        std::printf(
            "  setup: cold %.1f ms (program %.1f), warm program cache %.1f ms (program %.1f); "
            "context %.1f / %.1f ms more\n",
            1e3 * cold, 1e3 * coldProgram, 1e3 * warm, 1e3 * warmProgram, 1e3 * coldContext,
            1e3 * warmContext);
        std::printf(
            "  per frame (median of %d after %d warm-up): draw %.1f ms + readback %.1f ms = %.1f "
            "ms\n",
            kFrames, kWarmup, 1e3 * shadediff::bench::median(draw),
            1e3 * shadediff::bench::median(readback), 1e3 * ours);
        std::printf(
            "  bare loop (draw + glFinish + float readback): %.1f ms, setup %.1f ms -> ratio "
            "ours/bare %.2f\n",
            1e3 * bare.frame, 1e3 * bare.setup, ours / bare.frame);
        std::printf("  colour only (Options::aovs = false): %.1f ms -> ratio ours/bare %.2f\n",
                    1e3 * colour, colour / bare.frame);
        std::printf(
            "{\"benchmark\": \"raster_bunny_1024\", \"colour_only_ms\": %.2f, "
            "\"colour_only_ratio_vs_bare\": %.3f, \"frame_ms\": %.2f, \"draw_ms\": %.2f, "
            "\"readback_ms\": %.2f, \"bare_frame_ms\": %.2f, \"ratio_vs_bare\": %.3f, "
            "\"setup_cold_ms\": %.1f, \"setup_warm_ms\": %.1f, \"lp_num_threads\": \"%s\"}\n",
            1e3 * colour, colour / bare.frame, 1e3 * ours, 1e3 * shadediff::bench::median(draw),
            1e3 * shadediff::bench::median(readback), 1e3 * bare.frame, ours / bare.frame,
            1e3 * cold, 1e3 * warm, lp ? lp : "default");
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "raster_bench: %s\n", e.what());
        return int(e.code());
    }
    return 0;
}
