// shadediff explore's latency: pipeline::ExploreSession on the teapot at
// 320x240 (what the page renders), each kind of change repeated and its
// median taken, each kind in a row as a student drags one slider: a
// shading mode, a tessellation, a material's ns (the reference renders
// again: the material changes what it shows), a light move (the reference
// again), and the first change of mode after a move, measured apart: the
// session's programs read lights and materials from buffers (raster
// Options::liveValues), so neither an edit nor the next mode compiles a
// program. Targets (issue 32): 150 ms for a shading, tessellation or
// material change, 250 ms for a light move. The HTTP and PNG transfer to a
// browser come on top (a few ms on the loopback). Also the FLIP of a
// render (session.flip(), which the server computes after answering, when
// no change waits): the most a change arriving then waits for before its
// own render starts.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "bench/bench_common.h"
#include "pipeline/explore.h"
#include "src/load/scene_loader.h"

int main() {
    using namespace shadediff;
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);  // as explore runs
    const Scene scene = loadScene("builtin:teapot.json");
    pipeline::ExploreSession session(scene, 320, 240);
    pipeline::ExploreParams p = session.params();
    // Warm: each mode's program compiled once, as the page does at its first changes.
    for (Shading m : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        p.shading = m;
        session.render(p);
    }
    constexpr int kRounds = 9;
    std::vector<double> shading, tessellation, material, light, afterLight, flip;
    const std::string name = scene.materials.back().name;
    const float ns = p.materials[name].ns;
    const glm::vec3 position = p.lights[0].position;
    // Each kind of change in a row, as a student drags one slider.
    for (int i = 0; i < kRounds; ++i) {
        p.shading = i % 2 ? Shading::Gouraud : Shading::Phong;
        shading.push_back(session.render(p).timings.total);
        flip.push_back(session.flip().ms);
    }
    for (int i = 0; i < kRounds; ++i) {
        p.tessellation = i % 2 ? 1.0 : 2.0;
        tessellation.push_back(session.render(p).timings.total);
    }
    p.tessellation = 1.0;
    for (int i = 0; i < kRounds; ++i) {
        p.materials[name].ns = ns * float(2 + i);
        material.push_back(session.render(p).timings.total);
    }
    for (int i = 0; i < kRounds; ++i) {
        p.lights[0].position = position + glm::vec3(0.1f * float(i + 1), 0.0f, 0.0f);
        light.push_back(session.render(p).timings.total);
        // The other mode's program for these lights is not there yet.
        p.shading = p.shading == Shading::Phong ? Shading::Gouraud : Shading::Phong;
        afterLight.push_back(session.render(p).timings.total);
    }
    const double s = bench::median(shading), t = bench::median(tessellation),
                 m = bench::median(material), l = bench::median(light),
                 a = bench::median(afterLight), f = bench::median(flip);
    auto row = [](const char* what, double median, const std::vector<double>& v, const char* goal) {
        std::printf("  %-34s %7.1f  (%.1f-%.1f)  %s\n", what, median,
                    *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()),
                    goal);
    };
    std::printf("explore, teapot at 320x240, %d changes of each kind (median ms (range); target)\n",
                kRounds);
    row("shading mode", s, shading, "150");
    row("tessellation", t, tessellation, "150");
    row("material ns", m, material, "150");
    row("light move", l, light, "250");
    row("shading mode after a light move", a, afterLight, "150");
    row("FLIP of a render (after the answer)", f, flip, "");
    std::printf(
        "{\"bench\": \"explore\", \"shading_ms\": %.2f, \"tessellation_ms\": %.2f, "
        "\"material_ms\": %.2f, \"light_ms\": %.2f, \"shading_after_light_ms\": %.2f, "
        "\"flip_ms\": %.2f}\n",
        s, t, m, l, a, f);
    return 0;
}
