#include "cli/commands.h"

#include <cstdio>
#include <memory>

#include "pipeline/animate.h"
#include "pipeline/shard.h"
#include "report/animate_report.h"
#include "report/progress.h"
#include "src/util/error.h"

namespace shadediff::cli {
namespace {

struct AnimateArgs {
    std::string scene = "teapot";
    std::string size, shard;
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

int animateJob(AnimateArgs& a) {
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

}  // namespace

// What moves and what is shown: SCENE, the frames, orbit, modes, ramps.
void addSequenceOptions(CLI::App* cmd, AnimateArgs& a) {
    pipeline::AnimateOptions& o = a.options;
    cmd->add_option("SCENE", a.scene, kSceneArgumentHelp)->default_str("teapot");
    cmd->add_option("-o,--output", o.dir, "Output folder")->default_str("out/animate");
    cmd->add_option("--frames", o.frames, "Frames in the sequence")
        ->check(CLI::Range(1, 10000))
        ->default_str("72");
    addEnumOption(cmd, "--orbit", o.orbit, pipeline::kOrbits,
                  "What turns 360 degrees about the scene's up axis over the frames")
        ->default_str("light");
    cmd->add_option("--light", o.light, "The light --orbit light turns (index, from 0)")
        ->check(CLI::Range(0, 1000000))
        ->default_str("0");
    static constexpr Shading kRasterModes[] = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    cmd->add_option("--modes", o.modes, "Raster modes shown (default: flat,gouraud,phong)")
        ->delimiter(',')
        ->transform(enumValues(kRasterModes));
    cmd->add_option("--ramp", a.ramps,
                    "PARAM=FROM:TO (repeatable), linear over the frames; PARAM: tessellation, "
                    "material.NAME.ns, material.NAME.roughness, light.I.intensity (a factor)");
}

// Where and how: the video, shards, size, files, the renderers.
void addOutputOptions(CLI::App* cmd, AnimateArgs& a) {
    pipeline::AnimateOptions& o = a.options;
    cmd->add_option("--fps", o.fps, "Video frames per second")
        ->check(CLI::Range(1, 120))
        ->default_str("24");
    addEnumOption(cmd, "--video", a.video, report::kVideoFormats,
                  "Video: mp4 (H.264), webm (VP9) or gif")
        ->default_str("mp4");
    cmd->add_option("--shard", a.shard,
                    "Render the frames k with k mod N = I-1 (1-based). Default: "
                    "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set, else 1/1; with N > 1 "
                    "no video: run `animate encode DIR...` once every shard is done");
    cmd->add_option("--size", a.size, "Size of each render WxH (default: the scene's)");
    cmd->add_flag("--exr", o.exr, "Also each render as EXR (frames/frame-K-reference.exr, ...)");
    cmd->add_flag("--flip", o.flip,
                  "Also HDR-FLIP of each mode against the reference: figures.csv's flip_mean "
                  "(empty without)");
    cmd->add_option("--heatmap-scale", o.heatmapScale,
                    "The error at the top of every frame's heatmaps (linear units)")
        ->check(positiveNumber())
        ->default_str("0.25");
    cmd->add_option("--silhouette-depth", o.silhouetteDepth,
                    "Neighbouring pixels lie on one surface when their depths differ by at most "
                    "this fraction of the larger (default 0.02)")
        ->check(numberIn(0.0, 0.999999));
    addEnumOption(cmd, "--gl-backend", o.backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");
    cmd->add_option("--threads", o.threads, "Ray tracer and compare threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
}

std::vector<Command> registerAnimateCommands(CLI::App& app) {
    auto a = std::make_shared<AnimateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "animate",
        "A sequence: the camera or a light turned, parameters ramped; per frame the reference, "
        "each raster mode and its heatmap; figures.csv, a plot, a video (docs/animate.md)");
    addSequenceOptions(cmd, *a);
    addOutputOptions(cmd, *a);
    CLI::App* enc = cmd->add_subcommand(
        "encode",
        "Assemble the video, figures.csv, the plot and index.html once every frame of the "
        "shards' folders is there (names any missing frame)");
    enc->add_option("DIR", a->dirs, "Folders the shards wrote (-o of each)")->required();
    enc->add_option("-o,--output", a->encodeDir, "Output folder (default: the first DIR)");
    enc->add_option("--video", a->encodeVideo, "mp4, webm or gif (default: as animate was told)")
        ->transform(enumValues(report::kVideoFormats));
    enc->add_option("--fps", a->encodeFps, "Frames per second (default: as animate was told)")
        ->check(CLI::Range(1, 120));
    cmd->require_subcommand(0, 1);
    return {{cmd, [a, enc] {
                 if (enc->parsed())
                     return encode(a->dirs, a->encodeDir.empty() ? a->dirs.front() : a->encodeDir,
                                   a->encodeVideo, a->encodeFps);
                 return animateJob(*a);
             }}};
}

}  // namespace shadediff::cli
