// How cost grows: frame time of both renderers against triangle count (about
// 1k to 1M, from the tessellation knob on one sphere) and against pixel count
// (256^2 to 4096^2), the fitted exponent of each (time ~ n^k), and where the
// rasterizer and the ray tracer cross over on this machine.
//
// Usage: scaling_bench [OUTPUT_DIR]   (default: bench) — writes
// OUTPUT_DIR/scaling-triangles.{svg,png} and scaling-pixels.{svg,png};
// prints a table, then one JSON line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "report/plot.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"

namespace {

// Rounds: one raster frame and one ray-traced frame in turns, so a slow
// spell of the host falls on both; the ratio is taken per round.
constexpr int kWarmup = 1, kFrames = 5;

// A sphere filling about 40% of the image, one point light, phong shading
// (per pixel on the triangles in both renderers: the ray tracer's `exact`
// would ignore them). At tessellation factor f it has 2 * 32f * (16f - 1)
// triangles: 960 at f = 1, 1,046,528 at f = 32.
const char* const kScene = R"({"image": {"width": 512, "height": 512},
  "camera": {"position": [0, 0, 3.2], "target": [0, 0, 0], "fov_y_deg": 40, "near": 0.1,
             "far": 20},
  "lights": [{"type": "point", "position": [2, 3, 4], "intensity": 25}],
  "materials": {"m": {"kd": [0.6, 0.3, 0.2], "ks": [0.5, 0.5, 0.5], "ns": 60}},
  "objects": [{"type": "sphere", "radius": 1, "segments": 32, "rings": 16, "material": "m"}],
  "render": {"reflection": "blinn-phong", "shading": "phong"}})";

struct Point {
    std::size_t triangles = 0;
    int size = 0;                                  // width = height, pixels
    double rasterSetup = 0, rasterFrame = 0;       // seconds (frame: draw + readback, colour only)
    double raySetup = 0, rayFrame = 0;             // seconds (setup: Embree build; frame: casting,
                                                   // colour only)
    double ratio = 0, ratioMin = 0, ratioMax = 0;  // raster / ray frame: median over the rounds
};

Point measure(double tessellation, int size) {
    shadediff::LoadOptions lo;
    lo.tessellation = tessellation;
    const shadediff::Scene scene = shadediff::loadSceneFromText("scaling.json", kScene, lo);
    Point p;
    p.triangles = scene.triangleCount();
    p.size = size;
    shadediff::raster::Options ro;
    ro.render = scene.render;
    ro.width = ro.height = size;
    ro.aovs = false;
    shadediff::raster::Rasterizer r(scene, ro);
    p.rasterSetup = r.timings().setupSeconds;
    shadediff::raytrace::Options o;
    o.render = scene.render;
    o.width = o.height = size;
    o.aovs = false;  // colour only, like the rasterizer's: the method's own frame
    shadediff::Frame frame;
    std::vector<double> raster, build, ray, ratio;
    for (int i = 0; i < kWarmup + kFrames; ++i) {
        r.draw(frame);
        shadediff::raytrace::Timings t;
        shadediff::raytrace::render(scene, o, &t);
        if (i < kWarmup) continue;
        raster.push_back(r.timings().drawSeconds + r.timings().readbackSeconds);
        build.push_back(t.sceneBuildSeconds);
        ray.push_back(t.renderSeconds);
        ratio.push_back(raster.back() / ray.back());
    }
    using shadediff::bench::median;
    p.rasterFrame = median(raster);
    p.raySetup = median(build);
    p.rayFrame = median(ray);
    p.ratio = median(ratio);
    p.ratioMin = *std::min_element(ratio.begin(), ratio.end());
    p.ratioMax = *std::max_element(ratio.begin(), ratio.end());
    return p;
}

// The fitted exponent over the points from `first` on (the high end shows
// the asymptotic growth, where fixed per-frame costs no longer dominate).
double slope(const std::vector<Point>& pts, bool byPixels, bool raster, std::size_t first = 0) {
    std::vector<shadediff::plot::Point> v;
    for (std::size_t i = first; i < pts.size(); ++i) {
        const Point& p = pts[i];
        v.push_back({byPixels ? double(p.size) * p.size : double(p.triangles),
                     raster ? p.rasterFrame : p.rayFrame, ""});
    }
    return shadediff::plot::fitLogLog(v).slope;
}

// Where raster time / ray time crosses 1 along the points (log-linear
// interpolation between the two points that bracket it), or, when it does
// not cross inside the range, the power-law fits extrapolated (n < 0 if the
// fits never meet). `frameOnly` false adds each renderer's setup.
struct Crossover {
    double n = -1;
    bool inside = false;
};
Crossover crossover(const std::vector<Point>& pts, bool byPixels, bool frameOnly) {
    auto x = [&](const Point& p) {
        return byPixels ? double(p.size) * p.size : double(p.triangles);
    };
    auto ratio = [&](const Point& p) {
        const double r = p.rasterFrame + (frameOnly ? 0 : p.rasterSetup);
        const double t = p.rayFrame + (frameOnly ? 0 : p.raySetup);
        return std::log(r / t);
    };
    for (std::size_t i = 1; i < pts.size(); ++i) {
        const double a = ratio(pts[i - 1]), b = ratio(pts[i]);
        if ((a < 0) != (b < 0)) {
            const double la = std::log(x(pts[i - 1])), lb = std::log(x(pts[i]));
            return {std::exp(la + (lb - la) * a / (a - b)), true};
        }
    }
    std::vector<shadediff::plot::Point> r, t;
    for (const Point& p : pts) {
        r.push_back({x(p), p.rasterFrame + (frameOnly ? 0 : p.rasterSetup), ""});
        t.push_back({x(p), p.rayFrame + (frameOnly ? 0 : p.raySetup), ""});
    }
    const auto fr = shadediff::plot::fitLogLog(r), ft = shadediff::plot::fitLogLog(t);
    if (!(std::abs(fr.slope - ft.slope) > 1e-9)) return {};
    const double l = (ft.intercept - fr.intercept) / (fr.slope - ft.slope);
    return {std::pow(10.0, l), false};
}

std::string crossoverText(const Crossover& c, const char* unit) {
    char b[128];
    if (c.n < 0)
        std::snprintf(b, sizeof b, "none (the fits never meet)");
    else
        std::snprintf(b, sizeof b, "%.3g %s%s", c.n, unit,
                      c.inside ? "" : " (extrapolated from the fits, outside the measured range)");
    return b;
}

void plotSeries(const std::vector<Point>& pts, bool byPixels, const std::string& stem) {
    shadediff::plot::Plot p;
    p.title = byPixels ? "Frame time against pixel count (16k triangles)"
                       : "Frame time against triangle count (512x512)";
    p.xLabel = byPixels ? "pixels" : "triangles";
    p.yLabel = "time, ms (median of 5)";
    const char* names[] = {"raster frame", "raytrace frame", "raster setup", "raytrace setup"};
    const char* colours[] = {"#0072B2", "#D55E00", "#0072B2", "#D55E00"};
    for (int s = 0; s < 4; ++s) {
        shadediff::plot::Series series;
        series.connect = true;
        series.dashed = s >= 2;
        series.color = colours[s];
        std::vector<shadediff::plot::Point> v;
        for (const Point& q : pts) {
            const double x = byPixels ? double(q.size) * q.size : double(q.triangles);
            const double y = s == 0   ? q.rasterFrame
                             : s == 1 ? q.rayFrame
                             : s == 2 ? q.rasterSetup
                                      : q.raySetup;
            v.push_back({x, 1e3 * y, ""});
        }
        series.points = v;
        char name[96];
        std::snprintf(name, sizeof name, "%s, slope %.2f", names[s],
                      shadediff::plot::fitLogLog(v).slope);
        series.name = name;
        p.series.push_back(series);
    }
    p.notes.push_back("slope k: time ~ n^k (least squares)");
    p.notes.push_back("setup: GL upload / Embree build");
    shadediff::plot::writePlot(p, stem);
}

}  // namespace

int main(int argc, char** argv) {
    namespace fs = std::filesystem;
    const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::path("bench");
    try {
        fs::create_directories(out);
        std::vector<Point> byTriangles, byPixels;
        // The first Rasterizer of a process compiles the program (or loads it
        // from the cache) and initialises llvmpipe: not the setup's growth.
        measure(1.0, 64);
        std::printf(
            "scaling: one sphere, phong shading, colour-only raster frame (draw + "
            "readback) vs ray-traced frame (casting + shading)\n");
        std::printf(
            "  medians of %d alternated rounds; ratio raster / ray per round: median "
            "(min-max)\n",
            kFrames);
        std::printf("%10s %6s %12s %12s %12s %12s %18s\n", "triangles", "size", "raster ms",
                    "raytrace ms", "raster setup", "embree build", "ratio");
        auto row = [](const Point& p) {
            std::printf("%10zu %6d %12.2f %12.2f %12.2f %12.2f %6.2f (%.2f-%.2f)\n", p.triangles,
                        p.size, 1e3 * p.rasterFrame, 1e3 * p.rayFrame, 1e3 * p.rasterSetup,
                        1e3 * p.raySetup, p.ratio, p.ratioMin, p.ratioMax);
            std::fflush(stdout);
        };
        for (double f : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
            byTriangles.push_back(measure(f, 512));
            row(byTriangles.back());
        }
        for (int size : {256, 512, 1024, 2048, 4096}) {
            byPixels.push_back(measure(4.0, size));
            row(byPixels.back());
        }
        const double kRt = slope(byTriangles, false, true), kYt = slope(byTriangles, false, false);
        const double kRp = slope(byPixels, true, true), kYp = slope(byPixels, true, false);
        const std::size_t high = byTriangles.size() - 3;  // the upper three: 65k..1M
        const double kRtHigh = slope(byTriangles, false, true, high);
        const double kYtHigh = slope(byTriangles, false, false, high);
        const Crossover ct = crossover(byTriangles, false, true);
        const Crossover ctSetup = crossover(byTriangles, false, false);
        const Crossover cp = crossover(byPixels, true, true);
        std::printf(
            "exponents (time ~ n^k): triangles raster %.2f, raytrace %.2f; pixels raster "
            "%.2f, raytrace %.2f\n",
            kRt, kYt, kRp, kYp);
        std::printf("crossover over triangles (512x512), frame time: %s\n",
                    crossoverText(ct, "triangles").c_str());
        std::printf("crossover over triangles (512x512), setup + one frame: %s\n",
                    crossoverText(ctSetup, "triangles").c_str());
        std::printf("crossover over pixels (16k triangles), frame time: %s\n",
                    crossoverText(cp, "pixels").c_str());
        plotSeries(byTriangles, false, (out / "scaling-triangles").string());
        plotSeries(byPixels, true, (out / "scaling-pixels").string());
        std::printf("plots: %s, %s\n", (out / "scaling-triangles.svg").string().c_str(),
                    (out / "scaling-pixels.svg").string().c_str());
        std::printf(
            "{\"benchmark\": \"scaling\", \"exponent_triangles_raster\": %.3f, "
            "\"exponent_triangles_raytrace\": %.3f, \"exponent_pixels_raster\": %.3f, "
            "\"exponent_pixels_raytrace\": %.3f, \"exponent_triangles_raster_high\": %.3f, "
            "\"exponent_triangles_raytrace_high\": %.3f, \"crossover_triangles_frame\": %.4g, "
            "\"crossover_triangles_frame_measured\": %s, \"crossover_triangles_one_shot\": %.4g, "
            "\"crossover_triangles_one_shot_measured\": %s, \"crossover_pixels_frame\": %.4g, "
            "\"crossover_pixels_frame_measured\": %s, \"raster_ms_1m_triangles\": %.2f, "
            "\"raytrace_ms_1m_triangles\": %.2f}\n",
            kRt, kYt, kRp, kYp, kRtHigh, kYtHigh, ct.n, ct.inside ? "true" : "false", ctSetup.n,
            ctSetup.inside ? "true" : "false", cp.n, cp.inside ? "true" : "false",
            1e3 * byTriangles.back().rasterFrame, 1e3 * byTriangles.back().rayFrame);
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "scaling_bench: %s\n", e.what());
        return int(e.code());
    }
    return 0;
}
