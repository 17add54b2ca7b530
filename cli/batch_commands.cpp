// shadediff suite (a regression suite: pipeline/suite.h, docs/suite.md) and
// animate (a sequence, its figures and a video: pipeline/animate.h,
// docs/animate.md): batches that run whole or in shards (--shard, or a
// Slurm array), with a subcommand that assembles the shards' folders
// (suite merge, animate encode).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "pipeline/animate.h"
#include "pipeline/run.h"
#include "pipeline/shard.h"
#include "pipeline/suite.h"
#include "report/animate_report.h"
#include "report/progress.h"
#include "report/suite_files.h"
#include "report/suite_report.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::cli {
namespace {

namespace fs = std::filesystem;

struct SuiteArgs {
    std::string manifest, shard, junit, json;
    bool list = false, failingImagesOnly = false;
    pipeline::SuiteOptions options;
    // merge
    std::vector<std::string> dirs;
    std::string mergeDir = "out/suite-merged", mergeJunit, mergeJson;
};

int suite(SuiteArgs& a) {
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

int suiteMerge(const SuiteArgs& a) {
    const pipeline::SuiteResult m = report::mergeSuiteFolders(a.dirs, a.mergeDir);
    report::writeSuiteReport(m, a.mergeDir, commandLine(), a.mergeJson, a.mergeJunit);
    std::fputs(report::suiteSummary(m).c_str(), stdout);
    std::fputs(report::suiteMergeProblems(m).c_str(), stderr);
    std::fputs(report::suitePageLine(a.mergeDir).c_str(), stdout);
    return pipeline::suiteExitCode(m);
}

struct AnimateArgs {
    std::string scene = "teapot", size, shard;
    std::vector<std::string> ramps;
    report::VideoFormat video = report::VideoFormat::Mp4;
    pipeline::AnimateOptions options;
    // encode
    std::vector<std::string> dirs;
    std::string encodeDir;
    std::optional<report::VideoFormat> encodeVideo;
    std::optional<int> encodeFps;
};

// Gathers the frames of `dirs` and writes the video, figures.csv, the plot
// and index.html into `out`, printing where they went.
int encode(const std::vector<std::string>& dirs, const std::string& out,
           std::optional<report::VideoFormat> format, std::optional<int> fps) {
    const report::GatheredAnimation g = report::gatherAnimation(dirs);
    const report::VideoOptions video = report::videoOptionsFor(g, format, fps);
    report::ProgressBar bar("encode " + g.spec.sceneName);
    const report::AnimationFiles files =
        report::writeAnimation(g, out, video, commandLine(), [&bar](double f) { bar.update(f); });
    bar.update(1.0);
    std::fputs(report::animationText(g, video, files).c_str(), stdout);
    return 0;
}

int animate(AnimateArgs& a) {
    pipeline::AnimateOptions o = a.options;
    if (!a.size.empty()) parseSize(a.size, o.width, o.height);
    const pipeline::Shard shard = pipeline::chooseShard(a.shard);
    o.shardIndex = shard.index;
    o.shardCount = shard.count;
    o.video = toString(a.video);
    const Scene scene = loadSceneArgument(a.scene);
    for (const std::string& r : a.ramps) o.ramps.push_back(pipeline::parseRamp(r, scene));
    report::ProgressBar bar("animate " + scene.name);
    o.progress = [&bar](int done, int total) {
        bar.update(total ? double(done) / total : 1.0,
                   std::to_string(done) + "/" + std::to_string(total) + " frames");
    };
    pipeline::animate(scene, o);
    std::fputs(report::animateFramesText(o).c_str(), stdout);
    if (o.shardCount > 1) return 0;
    return encode({o.dir}, o.dir, a.video, o.fps);
}

// What moves and what is shown, where and how: the animate command's options.
void addAnimateOptions(CLI::App* cmd, AnimateArgs& a) {
    namespace opt = pipeline::options;
    pipeline::AnimateOptions& o = a.options;
    cmd->add_option("SCENE", a.scene, kSceneArgumentHelp)->default_str("teapot");
    add(cmd, opt::kOutputFolder, o.dir)->default_str("out/animate");
    add(cmd, opt::kFrames, o.frames);
    add(cmd, opt::kOrbit, o.orbit, pipeline::kOrbits);
    add(cmd, opt::kLight, o.light);
    add(cmd, opt::kModes, o.modes, pipeline::kRasterModes);
    add(cmd, opt::kRamp, a.ramps);
    add(cmd, opt::kFps, o.fps);
    add(cmd, opt::kVideo, a.video, report::kVideoFormats);
    addShardOption(cmd, a.shard,
                   "the frames k with k mod N = I-1; with N > 1 no video: `animate encode DIR...` "
                   "once every shard is done");
    add(cmd, opt::kAnimateSize, a.size);
    add(cmd, opt::kExr, o.exr);
    add(cmd, opt::kAnimateFlip, o.flip);
    add(cmd, opt::kHeatmapScale, o.heatmapScale);
    add(cmd, opt::kSilhouetteDepth, o.silhouetteDepth);
    add(cmd, opt::kGlBackend, o.backend, raster::kBackends);
    add(cmd, opt::kThreads, o.threads);
}

}  // namespace

std::vector<Command> registerSuiteCommands(CLI::App& app) {
    namespace opt = pipeline::options;
    auto a = std::make_shared<SuiteArgs>();
    pipeline::SuiteOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "suite",
        "A regression suite: every case of MANIFEST rendered, compared and judged; suite.json, "
        "junit.xml and index.html in DIR (docs/suite.md)");
    cmd->add_option("MANIFEST", a->manifest, "Suite manifest (JSON, docs/suite.md)");
    add(cmd, opt::kOutputFolder, o.dir)->default_str("out/suite");
    addShardOption(cmd, a->shard, "by a hash of each case's name");
    add(cmd, opt::kJobs, o.jobs);
    add(cmd, opt::kThreads, o.threads);
    add(cmd, opt::kJunit, a->junit);
    add(cmd, opt::kSuiteJson, a->json);
    add(cmd, opt::kUpdate, o.update);
    add(cmd, opt::kFilter, o.filter);
    add(cmd, opt::kFailingImagesOnly, a->failingImagesOnly);
    add(cmd, opt::kList, a->list);
    add(cmd, opt::kSuiteSpp, o.referenceSpp);
    add(cmd, opt::kGlBackend, o.backend, raster::kBackends);
    CLI::App* merge = cmd->add_subcommand(
        "merge", "Merge shards' folders into one suite.json, junit.xml and index.html");
    merge->add_option("DIR", a->dirs, "Shard output folders")->required();
    add(merge, opt::kOutputFolder, a->mergeDir)->default_str("out/suite-merged");
    add(merge, opt::kJunit, a->mergeJunit);
    add(merge, opt::kSuiteJson, a->mergeJson);
    cmd->require_subcommand(0, 1);
    return {{cmd, [a, merge] {
                 if (merge->parsed()) return suiteMerge(*a);
                 if (a->manifest.empty())
                     throw Error(ExitCode::Usage,
                                 "suite: a MANIFEST is needed (or: suite merge DIR...)");
                 return suite(*a);
             }}};
}

std::vector<Command> registerAnimateCommands(CLI::App& app) {
    namespace opt = pipeline::options;
    auto a = std::make_shared<AnimateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "animate",
        "A sequence: the camera or a light turned, parameters ramped; per frame the reference, "
        "each raster mode and its heatmap; figures.csv, a plot, a video (docs/animate.md)");
    addAnimateOptions(cmd, *a);
    CLI::App* enc = cmd->add_subcommand(
        "encode",
        "Assemble the video, figures.csv, the plot and index.html once every frame of the "
        "shards' folders is there (names any missing frame)");
    enc->add_option("DIR", a->dirs, "Folders the shards wrote (-o of each)")->required();
    enc->add_option("-o,--output", a->encodeDir, "Output folder (default: the first DIR)");
    add(enc, opt::kEncodeVideo, a->encodeVideo, report::kVideoFormats);
    add(enc, opt::kEncodeFps, a->encodeFps);
    cmd->require_subcommand(0, 1);
    return {{cmd, [a, enc] {
                 if (enc->parsed())
                     return encode(a->dirs, a->encodeDir.empty() ? a->dirs.front() : a->encodeDir,
                                   a->encodeVideo, a->encodeFps);
                 return animate(*a);
             }}};
}

}  // namespace shadediff::cli
