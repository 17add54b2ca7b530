// Ray tracer throughput on the Stanford bunny (69k triangles), 1024x1024,
// one point light, Blinn-Phong, phong shading, 1 spp, 2 threads, against
// Embree's own tutorial viewer (Debian embree-tools) on the same OBJ, camera
// and thread count, eye-light shading, measured in the same run.
//
// And the exact teapot (Newell's 32 Bezier patches, Newton in double per
// hit) against the phong teapot at tessellation 8 (4096 triangles), same
// scene, 1024x1024, 1 spp, 2 threads, one run: the cost of the exact
// reference (goal: no worse than 2x slower).
//
// Usage: raytrace_bench [MODELS_DIR]   (default: ../shared/models beside the source)
//        raytrace_bench --teapot       (the teapot figures alone)
// Prints a table and, as its last line, one JSON object for bench/run.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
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

// The teapot alone, filling most of the frame, under the built-in teapot
// scene's three lights.
const char* kTeapotScene = R"({"image": {"width": 1024, "height": 1024},
  "camera": {"position": [0, 4.2, 8.6], "target": [0.2, 1.5, 0], "fov_y_deg": 36},
  "ambient": [0.04, 0.04, 0.04],
  "lights": [
    {"type": "point", "position": [-4, 6, 5], "color": [1, 0.9, 0.8], "intensity": 45},
    {"type": "directional", "direction": [1, -0.5, -1], "color": [0.6, 0.7, 1], "intensity": 0.35},
    {"type": "spot", "position": [4, 7, 2], "direction": [-0.5, -1, -0.3],
     "cutoff_deg": 20, "exponent": 8, "intensity": 40}],
  "materials": {"porcelain": {"kd": [0.75, 0.72, 0.65], "ks": [0.7, 0.7, 0.7], "ns": 80}},
  "objects": [{"type": "teapot", "tessellation": 8, "material": "porcelain"}],
  "render": {"reflection": "phong", "shading": "phong"}})";

struct Throughput {
    double mrays = 0.0;  // median Mrays/s over kFrames after kWarmup
    double minMrays = 0.0, maxMrays = 0.0;
    double buildMs = 0.0;       // median scene build
    double coverage = 0.0;      // fraction of pixels that hit an object
    std::size_t fallbacks = 0;  // exact: samples whose Newton did not converge, last frame
};

// Each scene/shading pair in `runs` rendered kWarmup + kFrames times, the
// pairs taking turns frame by frame so that a change in the machine's load
// touches all of them alike.
std::vector<Throughput> measure(
    const std::vector<std::pair<const shadediff::Scene*, shadediff::Shading>>& runs) {
    std::vector<std::vector<double>> mrays(runs.size()), build(runs.size());
    std::vector<Throughput> out(runs.size());
    for (int i = 0; i < kWarmup + kFrames; ++i) {
        for (std::size_t r = 0; r < runs.size(); ++r) {
            shadediff::raytrace::Options options;
            options.render = runs[r].first->render;
            options.render.shading = runs[r].second;
            options.threads = kThreads;
            shadediff::raytrace::Timings t;
            const shadediff::Frame f = shadediff::raytrace::render(*runs[r].first, options, &t);
            if (i < kWarmup) continue;
            mrays[r].push_back(double(t.rays) / t.renderSeconds / 1e6);
            build[r].push_back(t.sceneBuildSeconds);
            std::size_t hit = 0;
            for (std::uint32_t id : f.objectId) hit += id != shadediff::kNoHit;
            out[r].coverage = double(hit) / double(f.objectId.size());
            out[r].fallbacks = t.exactFallbacks;
        }
    }
    for (std::size_t r = 0; r < runs.size(); ++r) {
        out[r].mrays = shadediff::bench::median(mrays[r]);
        out[r].minMrays = *std::min_element(mrays[r].begin(), mrays[r].end());
        out[r].maxMrays = *std::max_element(mrays[r].begin(), mrays[r].end());
        out[r].buildMs = 1e3 * shadediff::bench::median(build[r]);
    }
    return out;
}

// The exact-vs-phong teapot figures, printed; their JSON fields appended to `json`.
void teapotComparison(std::string& json) {
    const shadediff::Scene teapot = shadediff::loadSceneFromText("teapot-bench.json", kTeapotScene);
    const std::vector<Throughput> both =
        measure({{&teapot, shadediff::Shading::Phong}, {&teapot, shadediff::Shading::Exact}});
    const Throughput &phong = both[0], &exact = both[1];
    std::printf("raytrace: teapot, %dx%d, 1 spp, %d threads, %.0f%% of pixels on the teapot\n",
                kSize, kSize, kThreads, 100.0 * exact.coverage);
    std::printf(
        "  phong, tessellation 8 (%zu triangles): %.2f Mrays/s median of %d (min %.2f, max "
        "%.2f), scene build %.1f ms\n",
        teapot.triangleCount(), phong.mrays, kFrames, phong.minMrays, phong.maxMrays,
        phong.buildMs);
    std::printf(
        "  exact (32 Bezier patches, Newton in double): %.2f Mrays/s median of %d (min %.2f, max "
        "%.2f), scene build %.1f ms, %zu Newton fallbacks\n",
        exact.mrays, kFrames, exact.minMrays, exact.maxMrays, exact.buildMs, exact.fallbacks);
    std::printf("  exact takes %.2fx the time of phong (goal: at most 2x; frames taken in turns)\n",
                phong.mrays / exact.mrays);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "\"teapot_phong_t8_mrays_per_s\": %.3f, \"teapot_exact_mrays_per_s\": %.3f, "
                  "\"teapot_exact_slowdown\": %.3f",
                  phong.mrays, exact.mrays, phong.mrays / exact.mrays);
    json += buf;
}

}  // namespace

// raytrace_bench [MODELS_DIR]: the bunny and the teapot; raytrace_bench
// --teapot: the teapot alone (no models needed).
int main(int argc, char** argv) {
    try {
        if (argc > 1 && std::string(argv[1]) == "--teapot") {
            std::string json = "{\"benchmark\": \"raytrace_teapot_exact_1024\", ";
            teapotComparison(json);
            std::printf("%s}\n", json.c_str());
            return 0;
        }
        const std::string obj =
            shadediff::bench::bunnyPath(argc, argv, "raytrace_bench", SHADEDIFF_MODELS_DIR);
        if (obj.empty()) return 4;
        const shadediff::Scene scene =
            shadediff::loadSceneFromText("bunny-bench.json", shadediff::bench::bunnySceneText(obj));
        const Throughput bunny = measure({{&scene, scene.render.shading}})[0];
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        std::string command;
        const double peer = viewerMrays(obj, command);
        std::printf("raytrace: stanford-bunny %zu triangles, %dx%d, 1 spp, %d threads\n",
                    scene.triangleCount(), kSize, kSize, kThreads);
        std::printf(
            "  shadediff (Blinn-Phong, phong shading): %.2f Mrays/s median of %d "
            "(min %.2f, max %.2f), scene build %.1f ms\n",
            bunny.mrays, kFrames, bunny.minMrays, bunny.maxMrays, bunny.buildMs);
        std::printf("  peak memory (getrusage ru_maxrss): %.1f MiB\n", usage.ru_maxrss / 1024.0);
        if (peer > 0)
            std::printf("  embree viewer (eyelight): %.2f Mrays/s avg -> ratio ours/viewer %.2f\n",
                        peer, bunny.mrays / peer);
        else
            std::printf("  embree viewer: did not run (%s)\n", command.c_str());
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "{\"benchmark\": \"raytrace_bunny_1024\", \"mrays_per_s\": %.3f, "
                      "\"viewer_mrays_per_s\": %.3f, \"ratio_vs_viewer\": %.3f, "
                      "\"peak_rss_mib\": %.1f, \"scene_build_ms\": %.2f, \"triangles\": %zu, ",
                      bunny.mrays, peer, peer > 0 ? bunny.mrays / peer : 0.0,
                      usage.ru_maxrss / 1024.0, bunny.buildMs, scene.triangleCount());
        std::string json = buf;
        teapotComparison(json);
        std::printf("%s}\n", json.c_str());
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "raytrace_bench: %s\n", e.what());
        return int(e.code());
    }
    return 0;
}
