#include "cli/commands.h"

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/compare_images.h"
#include "report/compare_text.h"

namespace shadediff::cli {
namespace {

using pipeline::CompareImagesOptions;

// compare's text (report/compare_text.h) as it goes, unless --quiet.
int run(CompareImagesOptions& a, bool quiet) {
    // With the JSON on standard output (--json -), stdout is that document
    // alone: the text goes to stderr.
    const bool toStdout = !pipeline::jsonOnStdout(a);
    std::FILE* out = toStdout ? stdout : stderr;
    const auto print = [out](const std::string& text) { std::fputs(text.c_str(), out); };
    return pipeline::compareImages(
        a, quiet ? pipeline::CompareObserver{} : report::compareTextObserver(print, toStdout));
}

struct CompareArgs {
    CompareImagesOptions o;
    bool quiet = false, verbose = false;
};

// idiff's thresholds; which pixels and channels, and how regions are drawn.
void addThresholdOptions(CLI::App* cmd, CompareArgs* a) {
    namespace opt = pipeline::options;
    add(cmd, opt::kWarn, a->o.warn);
    add(cmd, opt::kFail, a->o.fail);
    add(cmd, opt::kWarnPercent, a->o.warnPercent);
    add(cmd, opt::kFailPercent, a->o.failPercent);
    add(cmd, opt::kHardWarn, a->o.hardWarn);
    add(cmd, opt::kHardFail, a->o.hardFail);
    add(cmd, opt::kChannels, a->o.channels);
    add(cmd, opt::kMask, a->o.mask);
    add(cmd, opt::kSilhouetteDepth, a->o.regions.silhouetteDepth);
    add(cmd, opt::kTwin, a->o.regions.twin);
    add(cmd, opt::kPerceptual, a->o.perceptual);
}

// What is printed and written, FLIP (compare/flip.h) included.
void addOutputOptions(CLI::App* cmd, CompareArgs* a) {
    namespace opt = pipeline::options;
    add(cmd, opt::kQuiet, a->quiet);
    add(cmd, opt::kVerbose, a->verbose);
    add(cmd, opt::kHeatmap, a->o.files.heatmap);
    add(cmd, opt::kHeatmapBar, a->o.files.heatmapBar);
    add(cmd, opt::kScaleBar, a->o.files.scaleBar);
    add(cmd, opt::kSigned, a->o.files.heat.signedMap);
    add(cmd, opt::kColormap, a->o.colormap)->check(CLI::IsMember({"magma", "viridis", "turbo"}));
    add(cmd, opt::kHeatmapMax, a->o.files.heat.scale);
    add(cmd, opt::kDiff, a->o.files.difference);
    add(cmd, opt::kRefMinusTest, a->o.files.refMinusTest);
    add(cmd, opt::kAbs, a->o.files.absolute);
    add(cmd, opt::kScale, a->o.files.scale);
    add(cmd, opt::kDiffNonzeroOnly, a->o.files.nonzeroOnly);
    add(cmd, opt::kSideBySide, a->o.files.sideBySide);
    add(cmd, opt::kAttribution, a->o.files.attribution);
    add(cmd, opt::kCompareJson, a->o.json);
    add(cmd, opt::kAovs, a->o.aovs);
    add(cmd, opt::kCompareFlip, a->o.flip);
    add(cmd, opt::kFlipMap, a->o.files.flipMap);
    add(cmd, opt::kPpd, a->o.ppd);
    add(cmd, opt::kFlipToneMapper, a->o.toneMapper)
        ->check(CLI::IsMember({"aces", "hable", "reinhard"}, CLI::ignore_case));
    add(cmd, opt::kFlipStartExposure, a->o.startExposure);
    add(cmd, opt::kFlipStopExposure, a->o.stopExposure);
    add(cmd, opt::kFlipExposures, a->o.exposures);
    add(cmd, opt::kFailFlipMean, a->o.flipRule.failMean);
    add(cmd, opt::kFailFlipPercentile, a->o.flipPercentile);
}

}  // namespace

std::vector<Command> registerCompareCommands(CLI::App& app) {
    auto a = std::make_shared<CompareArgs>();
    a->o.files.heatmapBar = false;  // --heatmap is the map alone unless --heatmap-bar
    CLI::App* cmd = app.add_subcommand(
        "compare",
        "Compare two images (anything OIIO reads): statistics as idiff, heatmap, masks and "
        "attribution when both carry shadediff's ids; exit 0 pass, 1 warn, 2 fail, 3 sizes "
        "differ, 4 unreadable");
    cmd->add_option("REF", a->o.reference, "Reference image")->required();
    cmd->add_option("TEST", a->o.tests,
                    "Test image(s); several are each compared against REF (JSON: an array)")
        ->required();
    addThresholdOptions(cmd, a.get());
    addOutputOptions(cmd, a.get());
    add(cmd, pipeline::options::kThreads, a->o.threads);
    return {{cmd, [a] { return run(a->o, a->quiet); }}};
}

std::vector<std::string> translateIdiffFlags(int argc, char** argv) {
    static const std::map<std::string, std::string> kAliases = {
        {"-fail", "--fail"},
        {"-failpercent", "--fail-percent"},
        {"-hardfail", "--hard-fail"},
        {"-warn", "--warn"},
        {"-warnpercent", "--warn-percent"},
        {"-hardwarn", "--hard-warn"},
        {"-abs", "--abs"},
        {"-scale", "--scale"},
        {"-od", "--diff-nonzero-only"},
    };
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] != "compare") return args;
    for (std::size_t i = 1; i < args.size(); ++i) {
        if (args[i] == "--") break;  // what follows is file names
        if (auto it = kAliases.find(args[i]); it != kAliases.end()) args[i] = it->second;
    }
    return args;
}

}  // namespace shadediff::cli
