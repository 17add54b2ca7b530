// Ray tracer throughput against Embree's own tutorial viewer (Debian
// embree-tools, eye-light shading) on two scenes, same OBJ, camera, size
// (1024x1024) and thread count (2), in the same run, in alternating rounds:
//   - the Stanford bunny (69k triangles), one point light, Blinn-Phong,
//     phong shading, 1 spp;
//   - the built-in Cornell box (32 triangles, nearly every pixel a hit), its
//     own light and materials, phong shading, 1 spp; its meshes written as an
//     OBJ into a temporary folder for the viewer.
// Goal (issue 19): ours / viewer >= 1.10 on both.
//
// And the exact teapot (Newell's 32 Bezier patches, Newton in double per
// hit) against the phong teapot at tessellation 8 (4096 triangles), same
// scene, 1024x1024, 1 spp, 2 threads, one run: the cost of the exact
// reference (goal, issue 38: at most 1.5x the time).
//
// Usage: raytrace_bench [MODELS_DIR]   (default: models/ of the source tree)
//        raytrace_bench --teapot       (the teapot figures alone)
//        raytrace_bench --viewer [MODELS_DIR]  (bunny and Cornell box against the viewer alone)
// Prints a table and, as its last line, one JSON object for bench/run.
#include <stdlib.h>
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
#include "src/load/scene_loader.h"
#include "src/util/error.h"

namespace {

constexpr int kSize = 1024, kThreads = 2, kWarmup = 4, kFrames = 20;
// Against the viewer: kRounds rounds, each kRoundWarmup + kRoundFrames
// frames of ours, then the viewer's --benchmark kRoundWarmup kRoundFrames.
constexpr int kRounds = 7, kRoundWarmup = 2, kRoundFrames = 10;

// Embree's viewer in benchmark mode on `obj` with `scene`'s camera; its
// average Mrays/s over kRoundFrames, or a negative value.
double viewerMrays(const std::string& obj, const shadediff::Camera& c, std::string& command) {
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "viewer -i '%s' --size %d %d --vp %.9g %.9g %.9g --vi %.9g %.9g %.9g --vu %.9g "
                  "%.9g %.9g --fov %.9g --shader eyelight --threads %d --benchmark %d %d 2>&1",
                  obj.c_str(), kSize, kSize, c.position.x, c.position.y, c.position.z, c.target.x,
                  c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fovYDeg, kThreads, kRoundWarmup,
                  kRoundFrames);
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

// Every object's world-space mesh as one OBJ at `path` (positions and
// triangles: all the viewer's eye-light shading needs); false when it
// cannot be written.
bool writeObj(const shadediff::Scene& scene, const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return false;
    std::size_t base = 1;  // OBJ indices count from 1 across the file
    for (const shadediff::Object& o : scene.objects) {
        std::fprintf(f, "o object%zu\n", base);
        for (const glm::vec3& v : o.mesh.positions)
            std::fprintf(f, "v %.9g %.9g %.9g\n", v.x, v.y, v.z);
        for (const glm::uvec3& t : o.mesh.triangles)
            std::fprintf(f, "f %zu %zu %zu\n", base + t.x, base + t.y, base + t.z);
        base += o.mesh.positions.size();
    }
    return std::fclose(f) == 0;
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

// One scene against the viewer: medians over kRounds of ours (the median
// frame of the round) and the viewer's (its average), and of their ratios
// round by round, each round ours then the viewer's, so that both see the
// machine's load of that moment.
struct Versus {
    double mrays = 0.0, peer = 0.0, ratio = 0.0;  // medians
    double minRatio = 0.0, maxRatio = 0.0;
    double buildMs = 0.0;   // ours: median scene build
    double coverage = 0.0;  // fraction of pixels that hit an object
    std::string command;    // the viewer's, or why it did not run
};

Versus versusViewer(const shadediff::Scene& scene, const std::string& obj) {
    std::vector<double> ours, peers, ratios, build;
    Versus out;
    for (int round = 0; round < kRounds; ++round) {
        std::vector<double> frames;
        for (int i = 0; i < kRoundWarmup + kRoundFrames; ++i) {
            shadediff::raytrace::Options options;
            options.render = scene.render;
            options.threads = kThreads;
            shadediff::raytrace::Timings t;
            const shadediff::Frame f = shadediff::raytrace::render(scene, options, &t);
            if (i < kRoundWarmup) continue;
            frames.push_back(double(t.rays) / t.renderSeconds / 1e6);
            build.push_back(t.sceneBuildSeconds);
            std::size_t hit = 0;
            for (std::uint32_t id : f.objectId) hit += id != shadediff::kNoHit;
            out.coverage = double(hit) / double(f.objectId.size());
        }
        ours.push_back(shadediff::bench::median(frames));
        const double peer = obj.empty() ? -1.0 : viewerMrays(obj, scene.camera, out.command);
        if (peer > 0) {
            peers.push_back(peer);
            ratios.push_back(ours.back() / peer);
        }
    }
    out.mrays = shadediff::bench::median(ours);
    out.buildMs = 1e3 * shadediff::bench::median(build);
    if (!ratios.empty()) {
        out.peer = shadediff::bench::median(peers);
        out.ratio = shadediff::bench::median(ratios);
        out.minRatio = *std::min_element(ratios.begin(), ratios.end());
        out.maxRatio = *std::max_element(ratios.begin(), ratios.end());
    }
    return out;
}

void printVersus(const char* what, const shadediff::Scene& scene, const Versus& v) {
    std::printf("raytrace: %s, %zu triangles, %dx%d, 1 spp, %d threads, %.0f%% of pixels hit\n",
                what, scene.triangleCount(), kSize, kSize, kThreads, 100.0 * v.coverage);
    std::printf(
        "  shadediff (%s shading): %.2f Mrays/s (median of %d rounds of %d frames), "
        "scene build %.1f ms\n",
        shadediff::toString(scene.render.shading), v.mrays, kRounds, kRoundFrames, v.buildMs);
    if (v.peer > 0)
        std::printf(
            "  embree viewer (eyelight), alternating: %.2f Mrays/s -> ratio ours/viewer "
            "%.2f (median of %d rounds; min %.2f, max %.2f; goal >= 1.10)\n",
            v.peer, v.ratio, kRounds, v.minRatio, v.maxRatio);
    else
        std::printf("  embree viewer: did not run (%s)\n", v.command.c_str());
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
    std::printf(
        "  exact takes %.2fx the time of phong (goal: at most 1.5x; frames taken in turns)\n",
        phong.mrays / exact.mrays);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "\"teapot_phong_t8_mrays_per_s\": %.3f, \"teapot_exact_mrays_per_s\": %.3f, "
                  "\"teapot_exact_slowdown\": %.3f, \"teapot_exact_slowdown_goal\": 1.5",
                  phong.mrays, exact.mrays, phong.mrays / exact.mrays);
    json += buf;
}

}  // namespace

// raytrace_bench [MODELS_DIR]: the bunny and the Cornell box against the
// viewer, then the teapot; --teapot: the teapot alone (no models needed);
// --viewer [MODELS_DIR]: the two against the viewer alone.
int main(int argc, char** argv) {
    try {
        if (argc > 1 && std::string(argv[1]) == "--teapot") {
            std::string json = "{\"benchmark\": \"raytrace_teapot_exact_1024\", ";
            teapotComparison(json);
            std::printf("%s}\n", json.c_str());
            return 0;
        }
        const bool viewerOnly = argc > 1 && std::string(argv[1]) == "--viewer";
        if (viewerOnly) --argc, ++argv;
        const std::string obj =
            shadediff::bench::bunnyPath(argc, argv, "raytrace_bench", SHADEDIFF_MODELS_DIR);
        if (obj.empty()) return 4;
        const shadediff::Scene bunny =
            shadediff::loadSceneFromText("bunny-bench.json", shadediff::bench::bunnySceneText(obj));
        shadediff::Scene cornell = shadediff::loadScene("builtin:cornell-box.json");
        cornell.image.width = cornell.image.height = kSize;

        namespace fs = std::filesystem;
        std::string dirTemplate = (fs::temp_directory_path() / "raytrace_bench.XXXXXX").string();
        const char* dir = mkdtemp(dirTemplate.data());
        const std::string cornellObj = dir ? std::string(dir) + "/cornell-box.obj" : "";
        const bool written = dir && writeObj(cornell, cornellObj);

        const Versus b = versusViewer(bunny, obj);
        const Versus c = versusViewer(cornell, written ? cornellObj : "");
        if (dir) fs::remove_all(dir);
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        printVersus("stanford-bunny", bunny, b);
        printVersus("cornell-box", cornell, c);
        if (!written) std::printf("  (could not write the Cornell box's OBJ for the viewer)\n");
        std::printf("  peak memory (getrusage ru_maxrss): %.1f MiB\n", usage.ru_maxrss / 1024.0);
        char buf[640];
        std::snprintf(buf, sizeof buf,
                      "{\"benchmark\": \"raytrace_vs_viewer_1024\", \"mrays_per_s\": %.3f, "
                      "\"viewer_mrays_per_s\": %.3f, \"ratio_vs_viewer\": %.3f, "
                      "\"cornell_mrays_per_s\": %.3f, \"cornell_viewer_mrays_per_s\": %.3f, "
                      "\"cornell_ratio_vs_viewer\": %.3f, \"goal_ratio_vs_viewer\": 1.10, "
                      "\"peak_rss_mib\": %.1f, \"scene_build_ms\": %.2f, \"triangles\": %zu",
                      b.mrays, b.peer, b.ratio, c.mrays, c.peer, c.ratio, usage.ru_maxrss / 1024.0,
                      b.buildMs, bunny.triangleCount());
        std::string json = buf;
        if (!viewerOnly) {
            json += ", ";
            teapotComparison(json);
        }
        std::printf("%s}\n", json.c_str());
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "raytrace_bench: %s\n", e.what());
        return int(e.code());
    }
    return 0;
}
