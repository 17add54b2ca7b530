#include "cli/suite_command.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <regex>
#include <thread>

#include "cli/progress.h"
#include "pipeline/suite.h"
#include "report/suite_report.h"
#include "src/error.h"
#include "src/files.h"

namespace shadediff::cli {
namespace {

namespace fs = std::filesystem;

struct SuiteArgs {
    std::string manifest;
    std::string shard;  // "I/N"
    std::string junit, json;
    bool list = false;
    bool failingImagesOnly = false;
    pipeline::SuiteOptions options;
    // merge
    std::vector<std::string> dirs;
    std::string mergeDir = "out/suite-merged";
    std::string mergeJunit, mergeJson;
};

// A whole number of an environment variable, or nullopt when unset.
std::optional<int> environmentInt(const char* name) {
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (*end || n < 0 || n > 1000000)
        throw Error(ExitCode::Usage, std::string(name) + "=\"" + v + "\": expected a whole number");
    return int(n);
}

// --shard I/N, else a Slurm job array's task (SLURM_ARRAY_TASK_ID counted
// from SLURM_ARRAY_TASK_MIN, of SLURM_ARRAY_TASK_COUNT), else 1/1.
void chooseShard(const std::string& shard, pipeline::SuiteOptions& o) {
    if (!shard.empty()) {
        static const std::regex form("([0-9]{1,6})/([0-9]{1,6})");
        std::smatch m;
        if (!std::regex_match(shard, m, form))
            throw Error(ExitCode::Usage, "--shard \"" + shard + "\": expected I/N, e.g. 2/4");
        o.shardIndex = std::stoi(m[1]);
        o.shardCount = std::stoi(m[2]);
        return;
    }
    const std::optional<int> count = environmentInt("SLURM_ARRAY_TASK_COUNT");
    const std::optional<int> id = environmentInt("SLURM_ARRAY_TASK_ID");
    if (!count || !id) return;
    const int min = environmentInt("SLURM_ARRAY_TASK_MIN").value_or(0);
    o.shardIndex = *id - min + 1;
    o.shardCount = *count;
}

int listCases(const pipeline::Manifest& manifest, const pipeline::SuiteOptions& o) {
    std::size_t filtered = 0;
    const std::vector<pipeline::SuiteCase> cases = pipeline::selectCases(manifest, o, &filtered);
    for (const pipeline::SuiteCase& c : cases)
        std::printf("%s  %s %s\n", c.name.c_str(), c.scene.c_str(),
                    pipeline::describeCase(c).c_str());
    std::printf("%zu cases of %zu in %s (shard %d/%d, %zu left out by --filter)\n", cases.size(),
                manifest.cases.size(), manifest.file.c_str(), o.shardIndex, o.shardCount, filtered);
    return 0;
}

int runSuiteCommand(SuiteArgs& a) {
    pipeline::SuiteOptions o = a.options;
    o.passingImages = !a.failingImagesOnly;
    chooseShard(a.shard, o);
    const pipeline::Manifest manifest = pipeline::loadManifest(a.manifest);
    if (a.list) return listCases(manifest, o);
    if (!a.json.empty()) checkWritableLocation(a.json);
    if (!a.junit.empty()) checkWritableLocation(a.junit);
    // llvmpipe's threads come from the environment, read when the first
    // context is made: the job's share of the budget unless the user set it.
    const int cores =
        o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    const std::string perJob = std::to_string(std::max(1, cores / std::max(1, o.jobs)));
    setenv("LP_NUM_THREADS", perJob.c_str(), 0);

    ProgressBar bar("suite " + fs::path(a.manifest).filename().string());
    o.progress = [&bar](std::size_t done, std::size_t total) {
        bar.update(total ? double(done) / double(total) : 1.0);
    };
    const pipeline::SuiteResult r = pipeline::runSuite(manifest, o);
    report::writeSuiteReport(r, o.dir, commandLine(), a.json, a.junit);
    bar.update(1.0);
    std::fputs(report::suiteSummary(r).c_str(), stdout);
    std::printf("summary: %s\n", fs::absolute(fs::path(o.dir) / "index.html").c_str());
    const int code = pipeline::suiteExitCode(r);
    if (code) std::fprintf(stderr, "shadediff: suite: not every case passed (exit %d)\n", code);
    return code;
}

int mergeCommand(const SuiteArgs& a) {
    std::vector<pipeline::SuiteResult> shards;
    const fs::path out = fs::absolute(a.mergeDir);
    for (const std::string& dir : a.dirs) {
        pipeline::SuiteResult s = report::readSuiteJson((fs::path(dir) / "suite.json").string());
        // Each case's files as seen from the merged folder.
        s.dir = fs::relative(fs::absolute(dir), out).generic_string();
        shards.push_back(std::move(s));
    }
    pipeline::SuiteResult m = pipeline::mergeSuites(shards);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
        throw Error(ExitCode::BadInput, "suite merge: cannot create the output folder " +
                                            a.mergeDir + ": " + ec.message());
    // Which shards were expected and which came.
    std::set<int> seen;
    int count = 0;
    for (const pipeline::SuiteResult& s : shards) {
        seen.insert(s.shardIndex);
        count = std::max(count, s.shardCount);
    }
    m.shardCount = count;
    m.shardIndex = int(seen.size());
    report::writeSuiteReport(m, a.mergeDir, commandLine(), a.mergeJson, a.mergeJunit);
    std::fputs(report::suiteSummary(m).c_str(), stdout);
    if (int(seen.size()) != count)
        std::fprintf(stderr, "shadediff: warning: suite merge: %zu of %d shards merged\n",
                     seen.size(), count);
    std::printf("summary: %s\n", (out / "index.html").c_str());
    return pipeline::suiteExitCode(m);
}

}  // namespace

std::vector<Command> registerSuiteCommands(CLI::App& app) {
    auto a = std::make_shared<SuiteArgs>();
    pipeline::SuiteOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "suite",
        "A regression suite: every case of MANIFEST rendered, compared and judged; suite.json, "
        "junit.xml and index.html in DIR (docs/suite.md)");
    cmd->add_option("MANIFEST", a->manifest, "Suite manifest (JSON, docs/suite.md)");
    cmd->add_option("-o,--output", o.dir, "Output folder")->default_str("out/suite");
    cmd->add_option("--shard", a->shard,
                    "Run shard I of N (1-based; by a hash of each case's name). Default: "
                    "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set, else 1/1");
    cmd->add_option("--jobs", o.jobs, "Cases run at once; the thread budget is split over them")
        ->check(CLI::Range(1, 256))
        ->default_str("1");
    cmd->add_option("--threads", o.threads, "Thread budget (default: all cores)")
        ->check(CLI::Range(1, 1024));
    cmd->add_option("--junit", a->junit, "Also write the JUnit XML here (- = stdout)");
    cmd->add_option("--json", a->json, "Also write suite.json here (- = stdout)");
    cmd->add_flag("--update", o.update,
                  "Write the goldens of \"against\": \"golden\" cases, listing what changed");
    cmd->add_option("--filter", o.filter, "Only cases whose name matches this regex");
    cmd->add_flag("--failing-images-only", a->failingImagesOnly,
                  "Write images and compare JSON for failing cases only (default: every case)");
    cmd->add_flag("--list", a->list, "Print the cases (after expansion) and exit");
    cmd->add_option("--spp", o.referenceSpp,
                    "Samples per pixel of the supersampled reference (metric pixel)")
        ->check(CLI::Range(1, 1024))
        ->default_str("16");
    addEnumOption(cmd, "--gl-backend", o.backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");

    CLI::App* merge = cmd->add_subcommand(
        "merge", "Merge shards' folders into one suite.json, junit.xml and index.html");
    merge->add_option("DIR", a->dirs, "Shard output folders")->required();
    merge->add_option("-o,--output", a->mergeDir, "Output folder")->default_str("out/suite-merged");
    merge->add_option("--junit", a->mergeJunit, "Also write the JUnit XML here (- = stdout)");
    merge->add_option("--json", a->mergeJson, "Also write suite.json here (- = stdout)");
    cmd->require_subcommand(0, 1);
    return {{cmd, [a, merge] {
                 if (merge->parsed()) return mergeCommand(*a);
                 if (a->manifest.empty())
                     throw Error(ExitCode::Usage,
                                 "suite: a MANIFEST is needed (or: suite merge DIR...)");
                 return runSuiteCommand(*a);
             }}};
}

}  // namespace shadediff::cli
