// FLIP (compare/flip.h) on a 1920x1080 pair, LDR (8-bit PNG) and HDR (float
// EXR), and, when the path of NVIDIA's reference tool (NVlabs/flip's C++
// `flip`, built outside the project) is given, that tool on the same files
// in the same run, alternating.
//
// The pair: shaded spheres over a gradient, and the same scene with its
// shading interpolated from a 16-pixel grid and its silhouettes half a pixel
// larger (compare_bench's pair at 1920x1080, brighter for HDR: the
// highlights reach 8).
//
// Timed: compare::flipFrames in this process (the metric alone, the frames
// already in memory), `shadediff compare A B --flip` as a process, and the
// reference tool as a process (`flip -r A -t B --no-error-map`) together
// with the evaluation time it prints (its FLIP::evaluate alone). The ratios
// are ours over the reference's, like for like.
//
// Usage: flip_bench [FLIP_TOOL [ROUNDS]]   (ROUNDS default 5; medians reported)
// Prints a table and, as its last line, one JSON object for bench/run.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "bench/synthetic.h"
#include "compare/flip.h"
#include "src/image/frame.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace {

using shadediff::Clock;
using shadediff::secondsSince;

namespace fs = std::filesystem;
using shadediff::bench::median;
using shadediff::bench::runQuiet;

constexpr int kWidth = 1920, kHeight = 1080;

const shadediff::bench::SyntheticSphere kSpheres[] = {{560, 560, 420, {0.8f, 0.3f, 0.2f}},
                                                      {1360, 480, 330, {0.2f, 0.6f, 0.8f}},
                                                      {1100, 820, 260, {0.7f, 0.7f, 0.6f}}};

// exact: shading at every pixel; else from a 16-pixel grid (bench/synthetic.h).
shadediff::Frame makeFrame(bool exact, float highlight) {
    return shadediff::bench::syntheticRender(kWidth, kHeight, kSpheres, exact, highlight);
}

// A command's output and wall time.
struct Captured {
    double wall = 0;
    std::string out;
    int code = -1;
};
Captured capture(const std::string& command) {
    Captured c;
    const auto t0 = std::chrono::steady_clock::now();
    FILE* p = popen((command + " 2>&1").c_str(), "r");
    if (!p) return c;
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) c.out.append(buf.data(), n);
    const int status = pclose(p);
    c.wall = secondsSince(t0);
    c.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return c;
}

// "Evaluation time: X seconds" in the reference tool's output; NaN if absent.
double evaluationTime(const std::string& out) {
    const std::string key = "Evaluation time: ";
    const std::size_t at = out.find(key);
    return at == std::string::npos ? std::nan("") : std::atof(out.c_str() + at + key.size());
}

struct Timings {
    double inProcess = 0, process = 0, toolProcess = NAN, toolEvaluation = NAN;
    double mean = 0, toolMean = NAN;
};

Timings measure(const shadediff::Frame& a, const shadediff::Frame& b, bool hdr,
                const std::string& fa, const std::string& fb, const std::string& tool,
                const fs::path& dir, int rounds) {
    shadediff::compare::FlipOptions options;
    options.hdr = hdr;
    std::vector<double> inProcess, process, toolProcess, toolEvaluation;
    Timings t;
    const std::string ours =
        std::string(SHADEDIFF_CLI) + " compare " + fa + " " + fb + " --flip -q";
    const std::string theirs = tool.empty()
                                   ? ""
                                   : "cd " + dir.string() + " && " + tool + " -r " + fa + " -t " +
                                         fb + " --no-error-map" + (hdr ? " --no-exposure-map" : "");
    for (int i = 0; i <= rounds; ++i) {  // round 0 warms up
        const auto t0 = std::chrono::steady_clock::now();
        const shadediff::compare::FlipResult r = shadediff::compare::flipFrames(a, b, options);
        const double dt = secondsSince(t0);
        t.mean = r.stats.mean;
        const shadediff::bench::ProcessRun p = runQuiet({"sh", "-c", ours});
        Captured c;
        if (!theirs.empty()) c = capture(theirs);
        if (i == 0) {
            if (!theirs.empty()) {
                const std::size_t m = c.out.find("Mean: ");
                if (m != std::string::npos) t.toolMean = std::atof(c.out.c_str() + m + 6);
            }
            continue;
        }
        inProcess.push_back(dt);
        process.push_back(p.wall);
        if (!theirs.empty()) {
            toolProcess.push_back(c.wall);
            toolEvaluation.push_back(evaluationTime(c.out));
        }
    }
    t.inProcess = median(inProcess);
    t.process = median(process);
    if (!toolProcess.empty()) {
        t.toolProcess = median(toolProcess);
        t.toolEvaluation = median(toolEvaluation);
    }
    return t;
}

void print(const char* what, const Timings& t, int rounds) {
    std::printf("FLIP, %s, %dx%d, %d rounds, median\n", what, kWidth, kHeight, rounds);
    std::printf("  compare::flipFrames (in process):        %.3f s   mean %.6f\n", t.inProcess,
                t.mean);
    std::printf("  shadediff compare A B --flip (process):  %.3f s\n", t.process);
    if (std::isnan(t.toolProcess)) {
        std::printf("  (no reference tool given)\n");
        return;
    }
    std::printf("  reference flip, its evaluation time:     %.3f s   mean %.6f\n", t.toolEvaluation,
                t.toolMean);
    std::printf("  reference flip -r A -t B (process):      %.3f s\n", t.toolProcess);
    std::printf("  ratio ours / reference: metric %.3f, process %.3f (goal <= 1.0)\n",
                t.inProcess / t.toolEvaluation, t.process / t.toolProcess);
}

}  // namespace

int main(int argc, char** argv) {
    const std::string tool = argc > 1 ? fs::absolute(argv[1]).string() : "";
    const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    if (!tool.empty() && !fs::exists(tool)) {
        std::fprintf(stderr, "flip_bench: %s: no such file\n", tool.c_str());
        return 64;
    }
    char dirTemplate[] = "/tmp/shadediff-flip-bench-XXXXXX";
    if (!mkdtemp(dirTemplate)) {
        std::perror("flip_bench: mkdtemp");
        return 4;
    }
    const fs::path dir(dirTemplate);
    const std::string pa = (dir / "a.png").string(), pb = (dir / "b.png").string();
    const std::string ea = (dir / "a.exr").string(), eb = (dir / "b.exr").string();
    Timings ldr, hdr;
    try {
        // LDR: FLIP of the frames as the PNGs hold them (8-bit sRGB).
        shadediff::writeFrame(makeFrame(true, 0.5f), pa);
        shadediff::writeFrame(makeFrame(false, 0.5f), pb);
        const shadediff::Frame la = shadediff::readFrame(pa), lb = shadediff::readFrame(pb);
        ldr = measure(la, lb, false, pa, pb, tool, dir, rounds);
        const shadediff::Frame ha = makeFrame(true, 8.0f), hb = makeFrame(false, 8.0f);
        shadediff::writeFrame(ha, ea);
        shadediff::writeFrame(hb, eb);
        hdr = measure(ha, hb, true, ea, eb, tool, dir, rounds);
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "flip_bench: %s\n", e.what());
        fs::remove_all(dir);
        return int(e.code());
    }
    fs::remove_all(dir);
    print("LDR (8-bit PNG)", ldr, rounds);
    print("HDR (float EXR, ACES)", hdr, rounds);
    auto num = [](double v) { return std::isnan(v) ? std::string("null") : std::to_string(v); };
    std::printf(
        "{\"benchmark\": \"flip_1920x1080\", \"ldr_s\": %.4f, \"ldr_process_s\": %.4f, "
        "\"ldr_reference_s\": %s, \"ldr_reference_process_s\": %s, \"hdr_s\": %.4f, "
        "\"hdr_process_s\": %.4f, \"hdr_reference_s\": %s, \"hdr_reference_process_s\": %s, "
        "\"rounds\": %d}\n",
        ldr.inProcess, ldr.process, num(ldr.toolEvaluation).c_str(), num(ldr.toolProcess).c_str(),
        hdr.inProcess, hdr.process, num(hdr.toolEvaluation).c_str(), num(hdr.toolProcess).c_str(),
        rounds);
    return 0;
}
