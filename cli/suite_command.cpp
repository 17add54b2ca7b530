#include "cli/commands.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "pipeline/shard.h"
#include "pipeline/suite.h"
#include "report/progress.h"
#include "report/suite_files.h"
#include "report/suite_report.h"
#include "src/util/error.h"
#include "src/util/files.h"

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

int runSuiteCommand(SuiteArgs& a) {
    pipeline::SuiteOptions o = a.options;
    o.passingImages = !a.failingImagesOnly;
    const pipeline::Shard shard = pipeline::chooseShard(a.shard);
    o.shardIndex = shard.index;
    o.shardCount = shard.count;
    const pipeline::Manifest manifest = pipeline::loadManifest(a.manifest);
    if (a.list) {
        std::fputs(report::suiteCasesText(manifest, o).c_str(), stdout);
        return 0;
    }
    if (!a.json.empty()) checkWritableLocation(a.json);
    if (!a.junit.empty()) checkWritableLocation(a.junit);
    pipeline::shareLlvmpipeThreads(o);

    report::ProgressBar bar("suite " + fs::path(a.manifest).filename().string());
    o.progress = [&bar](std::size_t done, std::size_t total) {
        bar.update(total ? double(done) / double(total) : 1.0);
    };
    // The folder says "started, not finished" until the run ends: a shard
    // killed or failed on the way is never read as passed (suite merge).
    o.started = [&o](const pipeline::SuiteResult& started) {
        report::writeSuiteReport(started, o.dir, commandLine());
    };
    const pipeline::SuiteResult r = pipeline::runSuite(manifest, o);
    report::writeSuiteReport(r, o.dir, commandLine(), a.json, a.junit);
    bar.update(1.0);
    std::fputs(report::suiteSummary(r).c_str(), stdout);
    std::fputs(report::suitePageLine(o.dir).c_str(), stdout);
    const int code = pipeline::suiteExitCode(r);
    if (code) std::fprintf(stderr, "shadediff: suite: not every case passed (exit %d)\n", code);
    return code;
}

int mergeCommand(const SuiteArgs& a) {
    const pipeline::SuiteResult m = report::mergeSuiteFolders(a.dirs, a.mergeDir);
    report::writeSuiteReport(m, a.mergeDir, commandLine(), a.mergeJson, a.mergeJunit);
    std::fputs(report::suiteSummary(m).c_str(), stdout);
    std::fputs(report::suiteMergeProblems(m).c_str(), stderr);
    std::fputs(report::suitePageLine(a.mergeDir).c_str(), stdout);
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
