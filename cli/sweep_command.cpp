// shadediff sweep: the command line of pipeline::sweep (docs/sweep.md).
#include "cli/sweep_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include "cli/progress.h"
#include "pipeline/sweep.h"
#include "report/sweep_report.h"
#include "src/error.h"

namespace shadediff::cli {
namespace {

struct SweepArgs {
    std::string scene;
    std::vector<std::string> vary;
    std::string size;
    pipeline::SweepOptions options;
    double targetError = -1;  // < 0: none
};

const char* const kKeys[] = {"renderer", "shading", "reflection", "tessellation",
                             "msaa",     "spp",     "size"};

[[noreturn]] void usage(const std::string& what) { throw Error(ExitCode::Usage, "sweep: " + what); }

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) out.push_back(item);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
}

double positiveNumber(const std::string& key, const std::string& v) {
    std::size_t used = 0;
    double d = 0;
    try {
        d = std::stod(v, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != v.size() || !(d > 0) || !std::isfinite(d))
        usage("--vary " + key + ": \"" + v + "\" is not a positive number");
    return d;
}

int positiveInt(const std::string& key, const std::string& v, int max) {
    const double d = positiveNumber(key, v);
    if (d != std::floor(d) || d > max)
        usage("--vary " + key + ": \"" + v + "\" is not a whole number in 1.." +
              std::to_string(max));
    return int(d);
}

template <typename E, std::size_t N>
E enumValue(const std::string& key, const std::string& v, const E (&values)[N]) {
    if (auto e = parseEnum(v, values)) return *e;
    usage("--vary " + key + ": \"" + v + "\" is not one of " + enumNames(values));
}

// One --vary KEY=V1,V2,... into its axis, every value checked.
void addAxis(pipeline::SweepAxes& axes, const std::string& arg, std::set<std::string>& seen) {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos) usage("--vary \"" + arg + "\": expected KEY=V1,V2,...");
    const std::string key = arg.substr(0, eq);
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
        usage("--vary \"" + arg + "\": unknown key \"" + key +
              "\" (keys: renderer, shading, reflection, tessellation, msaa, spp, size)");
    if (!seen.insert(key).second) usage("--vary " + key + " given twice");
    const std::vector<std::string> values = splitList(arg.substr(eq + 1));
    if (values.empty()) usage("--vary " + key + ": no values");
    for (const std::string& v : values) {
        if (v.empty()) usage("--vary " + key + ": an empty value in \"" + arg + "\"");
        if (key == "renderer") axes.renderer.push_back(enumValue(key, v, pipeline::kRenderers));
        if (key == "shading") axes.shading.push_back(enumValue(key, v, kShadings));
        if (key == "reflection") axes.reflection.push_back(enumValue(key, v, kReflections));
        if (key == "tessellation") axes.tessellation.push_back(positiveNumber(key, v));
        if (key == "msaa") axes.msaa.push_back(positiveInt(key, v, 16));
        if (key == "spp") axes.spp.push_back(positiveInt(key, v, 256));
        if (key == "size") {
            glm::ivec2 s;
            parseSize(v, s.x, s.y);
            axes.size.push_back(s);
        }
    }
}

int sweepJob(SweepArgs a) {
    std::set<std::string> seen;
    for (const std::string& v : a.vary) addAxis(a.options.axes, v, seen);
    if (!a.size.empty()) parseSize(a.size, a.options.width, a.options.height);
    if (a.targetError >= 0) a.options.targetError = a.targetError;
    const Scene scene = loadSceneArgument(a.scene);
    ProgressBar bar("sweep " + scene.name);
    a.options.progress = [&bar](double f) { bar.update(f); };
    const pipeline::SweepResult r = pipeline::sweep(scene, a.options);
    if (r.skipped)
        std::fprintf(stderr,
                     "shadediff: note: %d configuration(s) skipped: the rasterizer has "
                     "no exact mode\n",
                     r.skipped);
    report::writeSweepReport(r, a.options.dir, commandLine());
    std::fputs(report::sweepTable(r).c_str(), stdout);
    if (r.target) std::printf("%s\n", report::targetLine(r).c_str());
    namespace fs = std::filesystem;
    std::printf("sweep: %s\n", fs::absolute(fs::path(a.options.dir) / "sweep.json").c_str());
    return r.target && !r.target->best ? 2 : 0;
}

}  // namespace

std::vector<Command> registerSweepCommands(CLI::App& app) {
    auto a = std::make_shared<SweepArgs>();
    pipeline::SweepOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "sweep",
        "Speed versus accuracy: render configurations, time them, compare each with exact "
        "references (shading and pixel error); DIR/sweep.csv, sweep.json, sweep.svg/png");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->required();
    cmd->add_option("-o,--output", o.dir, "Output folder (the reference cache is DIR/cache)")
        ->default_str("out/sweep");
    cmd->add_option("--vary", a->vary,
                    "KEY=V1,V2,... (repeatable); keys: renderer (raster, raytrace), shading, "
                    "reflection, tessellation (factor on every primitive's segments), msaa, spp, "
                    "size (WxH). Default: shading=flat,gouraud,phong "
                    "tessellation=1,2,4,8,16 on the rasterizer");
    cmd->add_option("--target-error", a->targetError,
                    "Print the cheapest configuration whose error is at most E (exit 2 if none)")
        ->check(nonNegativeNumber());
    addEnumOption(cmd, "--target-metric", o.targetMetric, pipeline::kSweepMetrics,
                  "The error --target-error reads (rmse...percent-over: pixel error, all "
                  "pixels; interior-*: shading error, interior; flip-mean: HDR-FLIP against the "
                  "supersampled reference, computed only then or with --flip)")
        ->default_str("rmse");
    cmd->add_flag("--flip", o.flip,
                  "Also HDR-FLIP of each configuration against the supersampled reference: a "
                  "flip_mean column in sweep.csv, \"flip\" in sweep.json (~2 s per Mpixel per "
                  "configuration)");
    cmd->add_option("--repeat", o.repeat, "Timed frames per configuration, after one warm-up")
        ->check(CLI::Range(1, 1000))
        ->default_str("5");
    cmd->add_option("--reference-spp", o.referenceSpp,
                    "Samples per pixel of the pixel-error reference")
        ->check(CLI::Range(1, 256))
        ->default_str("16");
    cmd->add_option("--reference-tessellation", o.referenceTessellation,
                    "Tessellation factor of the references' scene (exact surfaces do not depend "
                    "on it); default 1")
        ->check(positiveNumber());
    cmd->add_option("--silhouette-depth", o.silhouetteDepth,
                    "Neighbouring pixels lie on one surface when their depths differ by at most "
                    "this fraction of the larger (default 0.02): the interior's rule")
        ->check(numberIn(0.0, 0.999999));
    cmd->add_option("--threshold", o.threshold, "Pixel error counted in % over (linear units)")
        ->check(positiveNumber())
        ->default_str("0.01");
    cmd->add_option("--size", a->size, "Image size WxH unless --vary size (default: the scene's)");
    addEnumOption(cmd, "--gl-backend", o.backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");
    cmd->add_option("--threads", o.threads, "Ray tracer threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    return {{cmd, [a] { return sweepJob(*a); }}};
}

}  // namespace shadediff::cli
