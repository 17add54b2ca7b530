// Ray tracer throughput on the Stanford bunny (69k triangles), 1024x1024,
// one point light, Blinn-Phong, phong shading, 1 spp, 2 threads, against
// Embree's own tutorial viewer (Debian embree-tools) on the same OBJ, camera
// and thread count, eye-light shading, measured in the same run.
//
// Usage: raytrace_bench [MODELS_DIR]   (default: ../shared/models beside the source)
// Prints a table and, as its last line, one JSON object for bench/run.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "raytrace/raytracer.h"
#include "src/error.h"
#include "src/scene_loader.h"

namespace {

constexpr int kSize = 1024, kThreads = 2, kWarmup = 4, kFrames = 20;
// The camera both renderers use (bunny bounds (-0.095, 0.033, -0.062) .. (0.061, 0.187, 0.059)).
constexpr const char* kEye = "-0.017 0.11 0.3";
constexpr const char* kTarget = "-0.017 0.11 0";
constexpr double kFovY = 40.0;

// Embree's viewer in benchmark mode; its average Mrays/s, or a negative value.
double viewerMrays(const std::string& obj, std::string& command) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "viewer -i %s --size %d %d --vp %s --vi %s --vu 0 1 0 --fov %g --shader "
                  "eyelight --threads %d --benchmark %d %d 2>&1",
                  obj.c_str(), kSize, kSize, kEye, kTarget, kFovY, kThreads, kWarmup, kFrames);
    command = buf;
    FILE* p = popen(buf, "r");
    if (!p) return -1.0;
    double mrays = -1.0;
    std::array<char, 1024> line;
    while (std::fgets(line.data(), line.size(), p))
        std::sscanf(line.data(), "BENCHMARK_RENDER_MRAYPS_AVG %lf", &mrays);
    pclose(p);
    return mrays;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string obj =
        shadediff::bench::bunnyPath(argc, argv, "raytrace_bench", SHADEDIFF_MODELS_DIR);
    if (obj.empty()) return 4;
    try {
        shadediff::Scene scene =
            shadediff::loadSceneFromText("bunny-bench.json", shadediff::bench::bunnySceneText(obj));
        shadediff::raytrace::Options options;
        options.render = scene.render;
        options.threads = kThreads;
        std::vector<double> mrays, build;
        for (int i = 0; i < kWarmup + kFrames; ++i) {
            shadediff::raytrace::Timings t;
            shadediff::raytrace::render(scene, options, &t);
            if (i < kWarmup) continue;
            mrays.push_back(double(t.rays) / t.renderSeconds / 1e6);
            build.push_back(t.sceneBuildSeconds);
        }
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        const double ours = shadediff::bench::median(mrays);
        std::string command;
        const double peer = viewerMrays(obj, command);
        std::printf("raytrace: stanford-bunny %zu triangles, %dx%d, 1 spp, %d threads\n",
                    scene.triangleCount(), kSize, kSize, kThreads);
        std::printf(
            "  shadediff (Blinn-Phong, phong shading): %.2f Mrays/s median of %d "
            "(min %.2f, max %.2f), scene build %.1f ms\n",
            ours, kFrames, *std::min_element(mrays.begin(), mrays.end()),
            *std::max_element(mrays.begin(), mrays.end()), 1e3 * shadediff::bench::median(build));
        std::printf("  peak memory (getrusage ru_maxrss): %.1f MiB\n", usage.ru_maxrss / 1024.0);
        if (peer > 0)
            std::printf("  embree viewer (eyelight): %.2f Mrays/s avg -> ratio ours/viewer %.2f\n",
                        peer, ours / peer);
        else
            std::printf("  embree viewer: did not run (%s)\n", command.c_str());
        std::printf(
            "{\"benchmark\": \"raytrace_bunny_1024\", \"mrays_per_s\": %.3f, "
            "\"viewer_mrays_per_s\": %.3f, \"ratio_vs_viewer\": %.3f, "
            "\"peak_rss_mib\": %.1f, \"scene_build_ms\": %.2f, \"triangles\": %zu}\n",
            ours, peer, peer > 0 ? ours / peer : 0.0, usage.ru_maxrss / 1024.0,
            1e3 * shadediff::bench::median(build), scene.triangleCount());
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "raytrace_bench: %s\n", e.what());
        return int(e.code());
    }
    return 0;
}
