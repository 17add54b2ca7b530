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

}  // namespace

int main(int argc, char** argv) {
    const int n = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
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
    const ProcessRun run =
        runQuiet({SHADEDIFF_CLI, "validate", "sphere-point", "--bindings",
                  (lab / "lab.json").string(), "--submissions", (dir / "class/*").string(), "-o",
                  (dir / "out").string(), "--jobs", std::to_string(jobs)});
    const nlohmann::json j = nlohmann::json::parse(read(dir / "out/class.json"));
    std::vector<double> passing;
    int passed = 0, failed = 0;
    for (const auto& row : j["rows"]) {
        if (row["verdict"] == "pass") {
            ++passed;
            if (row["submission"] != "student000") passing.push_back(row["seconds"].get<double>());
        }
        if (row["verdict"] == "fail") ++failed;
    }
    const double largest = passing.empty() ? 0 : *std::max_element(passing.begin(), passing.end());
    std::printf(
        "class of %d (%d pass, %d fail), --jobs %d: %.1f s wall (exit %d); a passing "
        "submission's process: median %.2f s, largest %.2f s; bound: 600 s, 2 s\n",
        n, passed, failed, jobs, run.wall, run.exitCode, median(passing), largest);
    std::printf(
        "{\"benchmark\": \"class\", \"submissions\": %d, \"jobs\": %d, \"wall_s\": %.2f, "
        "\"passing_median_s\": %.3f, \"passing_max_s\": %.3f, \"within_600_s\": %s}\n",
        n, jobs, run.wall, median(passing), largest, run.wall <= 600 ? "true" : "false");
    fs::remove_all(dir);
    return 0;
}
