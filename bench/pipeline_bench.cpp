// The main job's speed (issue 19): `shadediff run teapot` at its default
// size (goal: <= 1.0 s wall) and sweep's per-configuration overhead, all but
// the frames themselves (goal: <= 5 ms after the first configuration).
//
// 1. `shadediff run teapot -o DIR` as a process (the built binary, a fresh
//    folder each round), alternating with `shadediff --version` (the
//    process' start-up: dynamic loading and the libraries' initialisers),
//    ROUNDS rounds: wall and CPU time (user + sys of the child), and the
//    stage split run.json records (pipeline::RunTimings; the stages overlap).
// 2. In this process, the report alone: pipeline::run once, then
//    report::writeRunReport timed ROUNDS times.
// 3. In this process, pipeline::sweep of the teapot at its default size,
//    raster only, over shading x reflection (12 configurations that share a
//    scene: only settings change) and over shading x tessellation 1, 2
//    (6 configurations, half of them on a scene tessellated anew), repeat
//    5: a configuration's wall time runs from the previous one's progress
//    call to its own; its overhead is that minus its timed frames (their
//    sum, SweepMeasured::framesTotalMs): everything but the frames, the
//    warm-up included (a draw clipped to one pixel: Rasterizer::warmUp).
//    Also printed: the wall minus repeat x the median frame, which adds the
//    frames' spread around their median to the overhead. The first
//    configuration also renders the references and is reported apart, and
//    so is any other configuration that renders a new one (a reflection
//    model not seen before: the references are per model).
//
// Every figure is printed with the load average of the moment: this machine
// is shared, and wall times under load say little on their own (CPU times
// are steadier). Usage: pipeline_bench [ROUNDS] (default 5). Prints a table
// and, as its last line, one JSON object for bench/run.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_common.h"
#include "pipeline/run.h"
#include "pipeline/sweep.h"
#include "report/run_report.h"
#include "src/load/scene_loader.h"
#include "src/util/clock.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace {

using shadediff::Clock;
using shadediff::secondsSince;

namespace fs = std::filesystem;
using shadediff::bench::median;

constexpr double kRunGoalSeconds = 1.0;
constexpr double kSweepGoalMs = 5.0;

double loadAverage() {
    double load[1] = {0};
    return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

using shadediff::bench::ProcessRun;
using shadediff::bench::runQuiet;  // wall time, CPU and peak memory of a child

const char* kStages[] = {"total_ms", "rasters_ms",  "reference_ms", "pixel_reference_ms",
                         "twins_ms", "compares_ms", "writes_ms",    "waiting_ms"};

struct SweepOverhead {
    double firstMs = 0;              // the first configuration's overhead (references included)
    double referencesMs = 0;         // median over the others that render new references
    std::size_t withReferences = 0;  // how many those are
    double medianMs = 0;             // median over the rest
    double medianByMedianMs = 0;     // the same with repeat x the median frame subtracted
    double medianAovPassMs = 0;      // the untimed AOV pass's frame (sweep.json's aov_pass_ms)
    double medianBesidesAovMs = 0;   // the overhead less that frame: sweep's own work
    double maxMs = 0;                // the largest of the others
    double medianSetupMs = 0;        // the rasterizer's setup, median over the others
    double medianFrameMs = 0;        // median frame, over the others
    std::size_t configs = 0;
};

SweepOverhead sweepOverhead(const shadediff::Scene& scene,
                            const shadediff::pipeline::SweepAxes& axes, const fs::path& dir) {
    namespace pl = shadediff::pipeline;
    pl::SweepOptions o;
    o.dir = dir.string();
    o.axes = axes;
    o.repeat = 5;
    std::vector<double> ends;
    Clock::time_point start = Clock::now();
    o.progress = [&](double) { ends.push_back(secondsSince(start)); };
    const pl::SweepResult r = pl::sweep(scene, o);
    SweepOverhead out;
    out.configs = r.configs.size();
    std::vector<double> overheads, byMedian, setups, frames, referenced, aovPass, besidesAov;
    // The references are per reflection model and size (pipeline/sweep.cpp).
    std::set<std::tuple<int, int, int>> seen;
    for (std::size_t i = 0; i < r.measured.size() && i < ends.size(); ++i) {
        const double wallMs = 1e3 * (ends[i] - (i ? ends[i - 1] : 0.0));
        const double overhead = wallMs - r.measured[i].framesTotalMs;
        const pl::SweepConfig& c = r.configs[i];
        const bool newReferences = seen.emplace(int(c.reflection), c.width, c.height).second;
        if (i == 0) {
            out.firstMs = overhead;
            continue;
        }
        if (newReferences) {
            referenced.push_back(overhead);
            continue;
        }
        overheads.push_back(overhead);
        aovPass.push_back(r.measured[i].instrument.aovPassMs);
        besidesAov.push_back(overhead - r.measured[i].instrument.aovPassMs);
        byMedian.push_back(wallMs - o.repeat * r.measured[i].frameMedianMs);
        setups.push_back(r.measured[i].setupMs);
        frames.push_back(r.measured[i].frameMedianMs);
        out.maxMs = std::max(out.maxMs, overhead);
    }
    out.medianMs = median(overheads);
    out.medianByMedianMs = median(byMedian);
    out.medianAovPassMs = median(aovPass);
    out.medianBesidesAovMs = median(besidesAov);
    out.withReferences = referenced.size();
    if (!referenced.empty()) out.referencesMs = median(referenced);
    out.medianSetupMs = median(setups);
    out.medianFrameMs = median(frames);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    namespace pl = shadediff::pipeline;
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    const fs::path tmp = fs::temp_directory_path() / ("pipeline_bench_" + std::to_string(getpid()));
    fs::create_directories(tmp);

    // 1. The command, alternating with the bare start-up.
    std::vector<double> runWall, runCpu, startWall, startCpu, loads;
    std::vector<std::vector<double>> stages(std::size(kStages));
    int failures = 0;
    for (int k = 0; k < rounds; ++k) {
        const fs::path out = tmp / ("run" + std::to_string(k));
        const ProcessRun run = runQuiet({SHADEDIFF_CLI, "run", "teapot", "-o", out.string()});
        const ProcessRun start = runQuiet({SHADEDIFF_CLI, "--version"});
        loads.push_back(loadAverage());
        if (run.exitCode != 0 || start.exitCode != 0) ++failures;
        runWall.push_back(run.wall);
        runCpu.push_back(run.cpu);
        startWall.push_back(start.wall);
        startCpu.push_back(start.cpu);
        try {
            const nlohmann::json j =
                nlohmann::json::parse(shadediff::readFile((out / "run.json").string()));
            for (std::size_t s = 0; s < std::size(kStages); ++s)
                stages[s].push_back(j.at("timings").value(kStages[s], 0.0));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "pipeline_bench: run.json: %s\n", e.what());
            ++failures;
        }
        fs::remove_all(out);
    }

    // 2. The report alone, in this process.
    std::vector<double> reportMs;
    SweepOverhead same, tess;
    try {
        const shadediff::Scene scene = shadediff::loadScene("builtin:teapot.json");
        pl::RunOptions ro;
        ro.dir = (tmp / "inprocess").string();
        const pl::RunResult r = pl::run(scene, ro);
        for (int k = 0; k < rounds; ++k) {
            const Clock::time_point t = Clock::now();
            shadediff::report::writeRunReport(r, ro.dir, "pipeline_bench");
            reportMs.push_back(1e3 * secondsSince(t));
        }

        // 3. Sweep overhead: settings only, then with a tessellation change.
        pl::SweepAxes settings;
        settings.renderer = {pl::Renderer::Raster};
        settings.shading = {shadediff::Shading::Flat, shadediff::Shading::Gouraud,
                            shadediff::Shading::Phong};
        settings.reflection.assign(std::begin(shadediff::kReflections),
                                   std::end(shadediff::kReflections));
        same = sweepOverhead(scene, settings, tmp / "sweep-settings");
        pl::SweepAxes tessellation;
        tessellation.renderer = {pl::Renderer::Raster};
        tessellation.shading = settings.shading;
        tessellation.tessellation = {1, 2};
        tess = sweepOverhead(scene, tessellation, tmp / "sweep-tessellation");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pipeline_bench: %s\n", e.what());
        ++failures;
    }
    const double load = median(loads);
    fs::remove_all(tmp);

    const double wall = median(runWall), cpu = median(runCpu);
    std::printf(
        "pipeline: shadediff run teapot (480x360: reference + 3 modes + 3 twins + 6 "
        "compares + report), %d rounds, median; load average %.2f (%.2f-%.2f)\n",
        rounds, load, *std::min_element(loads.begin(), loads.end()),
        *std::max_element(loads.begin(), loads.end()));
    std::printf("  run teapot wall        %.3f s (min %.3f, max %.3f)   goal %.1f s: ratio %.2f\n",
                wall, *std::min_element(runWall.begin(), runWall.end()),
                *std::max_element(runWall.begin(), runWall.end()), kRunGoalSeconds,
                wall / kRunGoalSeconds);
    std::printf("  run teapot CPU         %.3f s (user + sys; %.2f cores busy on average)\n", cpu,
                cpu / wall);
    std::printf("  start-up (--version)   %.3f s wall, %.3f s CPU\n", median(startWall),
                median(startCpu));
    std::printf("  stages (run.json timings, wall of each; they overlap), median ms:\n");
    for (std::size_t s = 0; s < std::size(kStages); ++s)
        std::printf("    %-20s %8.1f\n", kStages[s], median(stages[s]));
    std::printf("    %-20s %8.1f   (in this process)\n", "report_ms", median(reportMs));
    std::printf(
        "sweep teapot, raster, repeat 5: overhead per configuration = its wall - its 5 "
        "timed frames (the warm-up is overhead)\n");
    auto sweepLine = [](const char* name, const SweepOverhead& s) {
        std::printf(
            "  %-34s %2zu configs: first %.1f ms; %zu more render new references (median "
            "%.1f ms); the rest median %.1f ms (max %.1f; setup %.1f, frame %.1f; wall - 5 x "
            "median frame %.1f; the untimed AOV pass's frame %.1f, the rest besides it %.1f)   "
            "goal %.0f ms: ratio %.2f\n",
            name, s.configs, s.firstMs, s.withReferences, s.referencesMs, s.medianMs, s.maxMs,
            s.medianSetupMs, s.medianFrameMs, s.medianByMedianMs, s.medianAovPassMs,
            s.medianBesidesAovMs, kSweepGoalMs, s.medianMs / kSweepGoalMs);
    };
    sweepLine("shading x reflection (one scene)", same);
    sweepLine("shading x tessellation 1, 2", tess);

    std::printf(
        "{\"benchmark\": \"pipeline\", \"rounds\": %d, \"load_average\": %.2f, "
        "\"run_teapot_wall_s\": %.3f, \"run_teapot_cpu_s\": %.3f, \"run_goal_s\": %.1f, "
        "\"run_ratio_to_goal\": %.2f, \"startup_s\": %.3f, \"stages_ms\": {",
        rounds, load, wall, cpu, kRunGoalSeconds, wall / kRunGoalSeconds, median(startWall));
    for (std::size_t s = 0; s < std::size(kStages); ++s)
        std::printf("%s\"%s\": %.1f", s ? ", " : "", kStages[s], median(stages[s]));
    std::printf(
        ", \"report_ms\": %.1f}, \"sweep_overhead_ms\": %.2f, "
        "\"sweep_overhead_tessellation_ms\": %.2f, \"sweep_aov_pass_ms\": %.2f, "
        "\"sweep_overhead_besides_aov_pass_ms\": %.2f, \"sweep_goal_ms\": %.0f, "
        "\"sweep_ratio_to_goal\": %.2f, \"failures\": %d}\n",
        median(reportMs), same.medianMs, tess.medianMs, same.medianAovPassMs,
        same.medianBesidesAovMs, kSweepGoalMs, same.medianMs / kSweepGoalMs, failures);
    return failures ? 1 : 0;
}
