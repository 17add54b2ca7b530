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
// Each pair is timed idle; the render-like pair also statistics only
// (`compare A B`, idiff's work) idle, pinned to one core (`taskset -c 0`,
// CPU seconds) and with a busy loop on the other core (wall).
//
// Usage: compare_bench [ROUNDS]   (default 5; the median of each is reported)
// Prints a table and, as its last line, one JSON object for bench/run.
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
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

// How both commands run: on an idle machine; both pinned to CPU 0 with
// `taskset -c 0` (idiff 2.4 has no thread option: the single-core figure,
// read as CPU seconds); or unpinned while a busy loop holds CPU 1 (a
// neighbour's job).
enum class Mode { Idle, OneCore, BusyCore };
const char* modeName(Mode m) {
    return m == Mode::Idle ? "idle" : m == Mode::OneCore ? "taskset -c 0" : "CPU 1 busy";
}

// A busy loop pinned to CPU 1 while it lives (a child process: the bench's
// own threads stay unpinned).
class BusyCore {
public:
    BusyCore() {
        pid_ = fork();
        if (pid_ == 0) {
            cpu_set_t one;
            CPU_ZERO(&one);
            CPU_SET(1, &one);
            sched_setaffinity(0, sizeof one, &one);
            volatile std::uint64_t spin = 0;
            for (;;) spin = spin + 1;
        }
    }
    ~BusyCore() {
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    BusyCore(const BusyCore&) = delete;
    BusyCore& operator=(const BusyCore&) = delete;

private:
    pid_t pid_ = -1;
};

struct Figures {
    double median = 0, min = 0, max = 0;
};
Figures figuresOf(std::vector<double> v) {
    return {median(v), *std::min_element(v.begin(), v.end()),
            *std::max_element(v.begin(), v.end())};
}

struct PairResult {
    Figures ours, peer;          // wall seconds (Mode::OneCore: CPU seconds)
    std::vector<double> ratios;  // ours / peer, round by round
    double oursRss = 0, peerRss = 0;
    double sizeA = 0, sizeB = 0;  // MB
    bool ran = false;
};

// Both commands on files a and b, one warm-up each, then `rounds`
// alternating. `statisticsOnly`: `compare A B` (idiff's work: the figures);
// otherwise with --json and --heatmap as the product's users run it.
PairResult measure(const fs::path& dir, const std::string& a, const std::string& b, int rounds,
                   bool statisticsOnly, Mode mode) {
    const std::string json = (dir / "compare.json").string(), heat = (dir / "heatmap.png").string();
    std::vector<std::string> ours = {SHADEDIFF_CLI, "compare", a, b};
    if (!statisticsOnly) ours.insert(ours.end(), {"--json", json, "--heatmap", heat});
    std::vector<std::string> peer = {"idiff", a, b};
    if (mode == Mode::OneCore)
        for (auto* args : {&ours, &peer}) args->insert(args->begin(), {"taskset", "-c", "0"});
    std::optional<BusyCore> busy;
    if (mode == Mode::BusyCore) busy.emplace();
    fs::remove(json);
    fs::remove(heat);
    const ProcessRun warmOurs = runQuiet(ours), warmPeer = runQuiet(peer);
    const bool wrote = statisticsOnly || (fs::exists(json) && fs::exists(heat));
    std::vector<double> oursTimes, peerTimes, oursRss, peerRss;
    PairResult r;
    for (int i = 0; i < rounds; ++i) {
        // Alternated: which runs first changes each round.
        ProcessRun o, p;
        if (i % 2) {
            p = runQuiet(peer);
            o = runQuiet(ours);
        } else {
            o = runQuiet(ours);
            p = runQuiet(peer);
        }
        const double ot = mode == Mode::OneCore ? o.cpu : o.wall;
        const double pt = mode == Mode::OneCore ? p.cpu : p.wall;
        oursTimes.push_back(ot);
        peerTimes.push_back(pt);
        r.ratios.push_back(ot / pt);
        oursRss.push_back(o.maxRssMiB);
        peerRss.push_back(p.maxRssMiB);
    }
    r.ours = figuresOf(oursTimes);
    r.peer = figuresOf(peerTimes);
    r.oursRss = median(oursRss);
    r.peerRss = median(peerRss);
    r.sizeA = fs::file_size(a) / 1e6;
    r.sizeB = fs::file_size(b) / 1e6;
    // Both exit 2 (FAIL at the default 1e-6 thresholds) and the outputs
    // exist: anything else means a command did not run properly.
    r.ran = warmOurs.exitCode == 2 && warmPeer.exitCode == 2 && wrote;
    return r;
}

void print(const char* pair, bool statisticsOnly, Mode mode, const PairResult& r, int rounds) {
    const Figures q = figuresOf(r.ratios);
    const char* unit = mode == Mode::OneCore ? "CPU s" : "s";
    std::printf("compare, %s (%.0f + %.0f MB), %s, %d alternated rounds, median (min-max)\n", pair,
                r.sizeA, r.sizeB, modeName(mode), rounds);
    std::printf("  shadediff compare A B%-26s %.3f %s (%.3f-%.3f), peak %.0f MiB\n",
                statisticsOnly ? ":" : " --json J --heatmap H.png:", r.ours.median, unit,
                r.ours.min, r.ours.max, r.oursRss);
    std::printf("  idiff A B:%37s %.3f %s (%.3f-%.3f), peak %.0f MiB\n", "", r.peer.median, unit,
                r.peer.min, r.peer.max, r.peerRss);
    std::printf(
        "  ratio shadediff / idiff: %.3f (rounds %.3f-%.3f; goal <= 1.0)%s\n", q.median, q.min,
        q.max,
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
    // The render-like pair in every mode, statistics only (idiff's work)
    // and with the files users ask for; the noise pair idle.
    struct Case {
        const char* name;
        std::string a, b;
        bool statisticsOnly;
        Mode mode;
        PairResult r;
    };
    std::vector<Case> cases = {
        {"render-like pair", a, b, true, Mode::Idle, {}},
        {"render-like pair", a, b, true, Mode::OneCore, {}},
        {"render-like pair", a, b, true, Mode::BusyCore, {}},
        {"render-like pair", a, b, false, Mode::Idle, {}},
        {"noise pair", na, nb, false, Mode::Idle, {}},
    };
    bool ok = true;
    for (Case& c : cases) {
        c.r = measure(dir, c.a, c.b, rounds, c.statisticsOnly, c.mode);
        ok = ok && c.r.ran;
    }
    fs::remove_all(dir);
    for (const Case& c : cases) print(c.name, c.statisticsOnly, c.mode, c.r, rounds);
    const auto ratio = [](const Case& c) { return figuresOf(c.r.ratios).median; };
    std::printf(
        "{\"benchmark\": \"compare_exr_4096\", \"stats_ratio_vs_idiff\": %.3f, "
        "\"stats_cpu_ratio_one_core\": %.3f, \"stats_ratio_busy_core\": %.3f, "
        "\"shadediff_s\": %.3f, \"idiff_s\": %.3f, \"ratio_vs_idiff\": %.3f, "
        "\"shadediff_peak_mib\": %.0f, \"idiff_peak_mib\": %.0f, \"noise_shadediff_s\": %.3f, "
        "\"noise_idiff_s\": %.3f, \"noise_ratio_vs_idiff\": %.3f, \"rounds\": %d, \"ok\": %s}\n",
        ratio(cases[0]), ratio(cases[1]), ratio(cases[2]), cases[3].r.ours.median,
        cases[3].r.peer.median, ratio(cases[3]), cases[3].r.oursRss, cases[3].r.peerRss,
        cases[4].r.ours.median, cases[4].r.peer.median, ratio(cases[4]), rounds,
        ok ? "true" : "false");
    return ok ? 0 : 1;
}
