// `shadediff compare A B --json J --heatmap H.png` against `idiff A B`
// (openimageio-tools; it computes less: no heatmap, no JSON, no percentiles,
// no attribution) on two 4096x4096 RGBA float EXR files, both timed as
// processes with the same wall clock in the same run, alternating.
//
// The files are made here: a synthetic render (shaded spheres over a
// gradient, as smooth and as compressible as a real one) and the same scene
// as a rasterizer might draw it (shading interpolated from a coarse grid,
// silhouettes half a pixel larger), so the difference has both interior and
// edge errors. Written with writeFrame (EXR, zip, float32 RGBA).
//
// A second pair is noise (issue 17's case): every channel of every pixel
// uniform in [0, 1), independently in both files, so nothing compresses
// (EXR, PNG) and every pixel differs: the worst case for the heatmap's PNG.
//
// Usage: compare_bench [ROUNDS]   (default 5; the median of each is reported)
// Prints a table and, as its last line, one JSON object for bench/run.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_common.h"
#include "bench/synthetic.h"
#include "src/image/frame.h"
#include "src/util/error.h"

namespace {

namespace fs = std::filesystem;

constexpr int kSize = 4096;

const shadediff::bench::SyntheticSphere kSpheres[] = {{1200, 1500, 900, {0.8f, 0.3f, 0.2f}},
                                                      {2900, 1300, 700, {0.2f, 0.6f, 0.8f}},
                                                      {2300, 3000, 1000, {0.7f, 0.7f, 0.6f}}};

// The reference (exact = true) or the test (bench/synthetic.h).
shadediff::Frame makeFrame(bool exact) {
    return shadediff::bench::syntheticRender(kSize, kSize, kSpheres, exact, 0.5f);
}

// Uniform noise in every channel, alpha included, from a seed.
shadediff::Frame makeNoise(unsigned seed) {
    shadediff::Frame f(kSize, kSize);
    std::uint64_t state = 0x9E3779B97F4A7C15ull * (seed + 1);
    auto next = [&state] {  // splitmix64: fast and good enough for noise
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    };
    for (glm::vec4& v : f.rgba) {
        const std::uint64_t a = next(), b = next();
        v = glm::vec4(float(a & 0xFFFFFF), float((a >> 32) & 0xFFFFFF), float(b & 0xFFFFFF),
                      float((b >> 32) & 0xFFFFFF)) /
            16777216.0f;
    }
    return f;
}

using shadediff::bench::median;
using shadediff::bench::ProcessRun;
using shadediff::bench::runQuiet;  // wall time, CPU and peak memory of a child

struct PairResult {
    double ours = 0, peer = 0, oursMin = 0, oursMax = 0, peerMin = 0, peerMax = 0;
    double oursRss = 0, peerRss = 0;
    double sizeA = 0, sizeB = 0;  // MB
    bool ran = false;
};

// Both commands on files a and b, one warm-up each, then `rounds` alternating.
PairResult measure(const fs::path& dir, const std::string& a, const std::string& b, int rounds) {
    const std::string json = (dir / "compare.json").string(), heat = (dir / "heatmap.png").string();
    const std::vector<std::string> ours = {SHADEDIFF_CLI, "compare", a,           b,
                                           "--json",      json,      "--heatmap", heat};
    const std::vector<std::string> peer = {"idiff", a, b};
    const ProcessRun warmOurs = runQuiet(ours), warmPeer = runQuiet(peer);
    const bool wrote = fs::exists(json) && fs::exists(heat);
    std::vector<double> oursTimes, peerTimes, oursRss, peerRss;
    for (int i = 0; i < rounds; ++i) {
        const ProcessRun o = runQuiet(ours), p = runQuiet(peer);
        oursTimes.push_back(o.wall);
        peerTimes.push_back(p.wall);
        oursRss.push_back(o.maxRssMiB);
        peerRss.push_back(p.maxRssMiB);
    }
    PairResult r;
    r.ours = median(oursTimes);
    r.peer = median(peerTimes);
    r.oursMin = *std::min_element(oursTimes.begin(), oursTimes.end());
    r.oursMax = *std::max_element(oursTimes.begin(), oursTimes.end());
    r.peerMin = *std::min_element(peerTimes.begin(), peerTimes.end());
    r.peerMax = *std::max_element(peerTimes.begin(), peerTimes.end());
    r.oursRss = median(oursRss);
    r.peerRss = median(peerRss);
    r.sizeA = fs::file_size(a) / 1e6;
    r.sizeB = fs::file_size(b) / 1e6;
    // Both exit 2 (FAIL at the default 1e-6 thresholds) and the outputs
    // exist: anything else means a command did not run properly.
    r.ran = warmOurs.exitCode == 2 && warmPeer.exitCode == 2 && wrote;
    return r;
}

void print(const char* what, const PairResult& r, int rounds) {
    std::printf("compare, %s: two %dx%d RGBA float EXR (zip, %.0f + %.0f MB), %d rounds, median\n",
                what, kSize, kSize, r.sizeA, r.sizeB, rounds);
    std::printf(
        "  shadediff compare A B --json J --heatmap H.png: %.3f s (min %.3f, max %.3f), "
        "peak %.0f MiB\n",
        r.ours, r.oursMin, r.oursMax, r.oursRss);
    std::printf(
        "  idiff A B:                                       %.3f s (min %.3f, max %.3f), "
        "peak %.0f MiB\n",
        r.peer, r.peerMin, r.peerMax, r.peerRss);
    std::printf(
        "  ratio shadediff / idiff: %.3f (goal <= 1.0)%s\n", r.ours / r.peer,
        r.ran ? "" : "  [a command did not exit 2 or wrote nothing: check the installation]");
}

}  // namespace

int main(int argc, char** argv) {
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    char dirTemplate[] = "/tmp/shadediff-compare-bench-XXXXXX";
    if (!mkdtemp(dirTemplate)) {
        std::perror("compare_bench: mkdtemp");
        return 4;
    }
    const fs::path dir(dirTemplate);
    const std::string a = (dir / "reference.exr").string(), b = (dir / "test.exr").string();
    const std::string na = (dir / "noise-a.exr").string(), nb = (dir / "noise-b.exr").string();
    // The files are made in a child process: posix_spawn's child shares
    // this process's memory until exec, and Linux records that memory's
    // high-water mark into the child's ru_maxrss at exec, so a bench that had
    // held the frames would report its own peak as each command's.
    const pid_t maker = fork();
    if (maker == 0) {
        try {
            shadediff::writeFrame(makeFrame(true), a);
            shadediff::writeFrame(makeFrame(false), b);
            shadediff::writeFrame(makeNoise(1), na);
            shadediff::writeFrame(makeNoise(2), nb);
        } catch (const shadediff::Error& e) {
            std::fprintf(stderr, "compare_bench: %s\n", e.what());
            _exit(int(e.code()));
        }
        _exit(0);
    }
    int made = -1;
    if (maker < 0 || waitpid(maker, &made, 0) != maker || !WIFEXITED(made) ||
        WEXITSTATUS(made) != 0) {
        std::fprintf(stderr, "compare_bench: could not write the input files\n");
        fs::remove_all(dir);
        return 4;
    }
    const PairResult render = measure(dir, a, b, rounds);
    const PairResult noise = measure(dir, na, nb, rounds);
    fs::remove_all(dir);
    print("render-like pair", render, rounds);
    print("noise pair", noise, rounds);
    std::printf(
        "{\"benchmark\": \"compare_exr_4096\", \"shadediff_s\": %.3f, \"idiff_s\": %.3f, "
        "\"ratio_vs_idiff\": %.3f, \"shadediff_peak_mib\": %.0f, \"idiff_peak_mib\": %.0f, "
        "\"noise_shadediff_s\": %.3f, \"noise_idiff_s\": %.3f, \"noise_ratio_vs_idiff\": %.3f, "
        "\"rounds\": %d, \"ok\": %s}\n",
        render.ours, render.peer, render.ours / render.peer, render.oursRss, render.peerRss,
        noise.ours, noise.peer, noise.ours / noise.peer, rounds,
        render.ran && noise.ran ? "true" : "false");
    return render.ran && noise.ran ? 0 : 1;
}
