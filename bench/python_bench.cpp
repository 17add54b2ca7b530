// shadediff.render (the Python module, python/) against the same frame
// through the C++ library: pipeline::renderFrame of the teapot at its own
// size (480 x 360), phong shading, by the rasterizer and by the ray
// tracer, each warm (3 renders first), the median of ROUNDS renders. The
// C++ figure is timed in this process; the Python one in /usr/bin/python3
// running bench/python_render.py (the module of this build), measured in
// the same run, both processes with the memory policy the module sets at
// import (keepFreedMemory, 256 MiB: freed planes reused, not page-faulted
// in again), so that the two differ only by the binding. Goal (issue 34):
// Python within 5% of C++.
// Usage: python_bench [ROUNDS] (default 20). Prints a table and, as its
// last line, one JSON object for bench/run.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_common.h"
#include "pipeline/render.h"
#include "src/load/scene_loader.h"
#include "src/util/files.h"
#include "src/util/memory.h"

namespace {

using Clock = std::chrono::steady_clock;

double cppMedian(const shadediff::Scene& scene, shadediff::pipeline::Renderer renderer,
                 int rounds) {
    shadediff::pipeline::RenderJob job;
    job.renderer = renderer;
    job.render = scene.render;
    job.render.shading = shadediff::Shading::Phong;
    for (int i = 0; i < 3; ++i) shadediff::pipeline::renderFrame(scene, job);
    std::vector<double> times;
    for (int i = 0; i < rounds; ++i) {
        const Clock::time_point start = Clock::now();
        shadediff::pipeline::renderFrame(scene, job);
        times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    }
    return shadediff::bench::median(times);
}

nlohmann::json pythonMedians(int rounds) {
    const std::string command = std::string("PYTHONPATH=") + SHADEDIFF_PYTHON_PATH + " " +
                                SHADEDIFF_PYTHON + " " + SHADEDIFF_PYTHON_SCRIPT + " " +
                                std::to_string(rounds);
    std::FILE* p = popen(command.c_str(), "r");
    if (!p) return nullptr;
    std::string out;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
    if (pclose(p) != 0) return nullptr;
    return nlohmann::json::parse(out, nullptr, false);
}

}  // namespace

int main(int argc, char** argv) {
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
    shadediff::keepFreedMemory(std::size_t(256) << 20);  // as the module does
    const shadediff::Scene scene = shadediff::loadScene("builtin:teapot.json");
    const nlohmann::json python = pythonMedians(rounds);
    if (python.is_discarded() || python.is_null()) {
        std::fprintf(stderr, "python_bench: %s %s failed\n", SHADEDIFF_PYTHON,
                     SHADEDIFF_PYTHON_SCRIPT);
        return 1;
    }
    double load[1] = {0};
    getloadavg(load, 1);
    nlohmann::ordered_json summary = {{"benchmark", "python_bench"}, {"rounds", rounds}};
    std::printf("teapot 480x360 phong, median of %d warm renders (load %.2f)\n", rounds, load[0]);
    std::printf("%-9s %12s %12s %8s\n", "renderer", "C++ ms", "Python ms", "ratio");
    for (const auto renderer : shadediff::pipeline::kRenderers) {
        const std::string name = shadediff::pipeline::toString(renderer);
        const double cpp = cppMedian(scene, renderer, rounds);
        const double py = python[name].get<double>();
        std::printf("%-9s %12.2f %12.2f %8.3f\n", name.c_str(), cpp * 1e3, py * 1e3, py / cpp);
        summary[name + "_cpp_ms"] = cpp * 1e3;
        summary[name + "_python_ms"] = py * 1e3;
        summary[name + "_ratio"] = py / cpp;
    }
    std::printf("%s\n", summary.dump().c_str());
    return 0;
}
