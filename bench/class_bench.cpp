// A class of N submissions (default 200; argv[1]) validated as a teacher
// would: `shadediff validate sphere-point --bindings scenes/lab/lab.json
// --submissions 'DIR/*' --jobs J` (J = the cores), at the default probe
// size. Nine in ten submissions are the correct lab program, one in ten has
// the view-vector mistake (so the diagnosis runs too). Prints the class's
// wall time, the median and largest wall time of a passing submission's
// process (after the first), and the figure the issue bounds: the class in
// at most 10 minutes on this machine.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/bench_common.h"

namespace fs = std::filesystem;
using namespace shadediff::bench;

namespace {

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// One class validated: its wall time, exit code and rows' figures; false
// with `why` when validate left no class.json to read, or no passing
// submission to time.
struct ClassRun {
    double wall = 0.0;
    int exitCode = 0, passed = 0, failed = 0;
    std::vector<double> passing;  // seconds of each passing submission after the first
};

bool validateClass(const fs::path& lab, const fs::path& dir, int jobs, ClassRun& out,
                   std::string& why) {
    fs::remove_all(dir / "out");
    const ProcessRun run =
        runQuiet({SHADEDIFF_CLI, "validate", "sphere-point", "--bindings",
                  (lab / "lab.json").string(), "--submissions", (dir / "class/*").string(), "-o",
                  (dir / "out").string(), "--jobs", std::to_string(jobs)});
    out.wall = run.wall;
    out.exitCode = run.exitCode;
    const nlohmann::json j = nlohmann::json::parse(read(dir / "out/class.json"), nullptr, false);
    if (j.is_discarded() || !j.contains("rows")) {
        why = (dir / "out/class.json").string() + ": missing or not JSON (validate exited " +
              std::to_string(run.exitCode) + ")";
        return false;
    }
    for (const auto& row : j["rows"]) {
        if (row["verdict"] == "pass") {
            ++out.passed;
            if (row["submission"] != "student000")
                out.passing.push_back(row["seconds"].get<double>());
        }
        if (row["verdict"] == "fail") ++out.failed;
    }
    if (out.passing.empty()) {  // no time to report: not a 0
        why = "no submission after the first passed (" + std::to_string(out.passed) + " pass, " +
              std::to_string(out.failed) + " fail; validate exited " +
              std::to_string(run.exitCode) + ")";
        return false;
    }
    return true;
}

}  // namespace

// class_bench [N [ROUNDS]]: N submissions (default 200), the class
// validated ROUNDS times (default 1), each round's figures and their range.
int main(int argc, char** argv) {
    const int n = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
    const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
    const int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
    const fs::path lab = fs::path(SHADEDIFF_SOURCE_DIR) / "scenes/lab";
    const fs::path dir =
        fs::temp_directory_path() / ("shadediff-class-bench-" + std::to_string(getpid()));
    fs::remove_all(dir);
    const std::string vert = read(lab / "shader.vert"), frag = read(lab / "shader.frag");
    std::string bug = frag;
    bug.replace(bug.find("normalize(viewPos - FragPos)"), 28, "normalize(-FragPos)");
    for (int i = 0; i < n; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "student%03d", i);
        fs::create_directories(dir / "class" / name);
        std::ofstream(dir / "class" / name / "shader.vert") << vert;
        std::ofstream(dir / "class" / name / "shader.frag") << (i % 10 == 9 ? bug : frag);
    }
    std::vector<double> walls, medians, largest;
    for (int r = 0; r < rounds; ++r) {
        ClassRun c;
        std::string why;
        if (!validateClass(lab, dir, jobs, c, why)) {
            std::fprintf(stderr, "class_bench: %s\n", why.c_str());
            fs::remove_all(dir);
            return 1;
        }
        const double most = *std::max_element(c.passing.begin(), c.passing.end());
        std::printf(
            "class of %d (%d pass, %d fail), --jobs %d: %.1f s wall (exit %d); a passing "
            "submission's process: median %.2f s, largest %.2f s; bound: 600 s, 2 s\n",
            n, c.passed, c.failed, jobs, c.wall, c.exitCode, median(c.passing), most);
        walls.push_back(c.wall);
        medians.push_back(median(c.passing));
        largest.push_back(most);
    }
    const double wall = median(walls);
    if (rounds > 1)
        std::printf(
            "%d rounds: wall median %.1f s (%.1f-%.1f), passing median %.2f s (%.2f-%.2f)\n",
            rounds, wall, *std::min_element(walls.begin(), walls.end()),
            *std::max_element(walls.begin(), walls.end()), median(medians),
            *std::min_element(medians.begin(), medians.end()),
            *std::max_element(medians.begin(), medians.end()));
    std::printf(
        "{\"benchmark\": \"class\", \"submissions\": %d, \"jobs\": %d, \"rounds\": %d, "
        "\"wall_s\": %.2f, \"passing_median_s\": %.3f, \"passing_max_s\": %.3f, "
        "\"within_600_s\": %s}\n",
        n, jobs, rounds, wall, median(medians), *std::max_element(largest.begin(), largest.end()),
        *std::max_element(walls.begin(), walls.end()) <= 600 ? "true" : "false");
    fs::remove_all(dir);
    return 0;
}
