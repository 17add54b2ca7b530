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

// idiff's thresholds.
void addThresholdOptions(CLI::App* cmd, CompareArgs* a) {
    cmd->add_option("--warn", a->o.warn,
                    "Warn threshold on a pixel's max channel error (linear; idiff -warn)")
        ->check(nonNegativeNumber())
        ->default_str("1e-06");
    cmd->add_option("--fail", a->o.fail,
                    "Fail threshold on a pixel's max channel error (linear; idiff -fail)")
        ->check(nonNegativeNumber())
        ->default_str("1e-06");
    cmd->add_option("--warn-percent", a->o.warnPercent,
                    "Percentage of pixels allowed over --warn (idiff -warnpercent)")
        ->check(numberIn(0.0, 100.0))
        ->default_str("0");
    cmd->add_option("--fail-percent", a->o.failPercent,
                    "Percentage of pixels allowed over --fail, and failing the perceptual test "
                    "(idiff -failpercent)")
        ->check(numberIn(0.0, 100.0))
        ->default_str("0");
    cmd->add_option("--hard-warn", a->o.hardWarn,
                    "Warn if any channel error exceeds this (idiff -hardwarn)")
        ->check(nonNegativeNumber(/*allowInfinity=*/true));
    cmd->add_option("--hard-fail", a->o.hardFail,
                    "Fail if any channel error exceeds this (idiff -hardfail)")
        ->check(nonNegativeNumber(/*allowInfinity=*/true));
}

// Which pixels and channels, and how regions are drawn.
void addSelectionOptions(CLI::App* cmd, CompareArgs* a) {
    cmd->add_option("--channels", a->o.channels,
                    "Compare only these channels, e.g. RGB, A, R,G (default: RGBA when either "
                    "file has alpha, else RGB)");
    cmd->add_option("--mask", a->o.mask,
                    "Compare only the pixels where this image (REF's size) is non-zero in R, G "
                    "or B");
    addSilhouetteDepthOption(cmd, a->o.regions.silhouetteDepth);
    cmd->add_flag("--twin", a->o.regions.twin,
                  "The images render the same mesh: a pixel whose centre hits different "
                  "primitives is a tie-break (primitive-edge), not interior");
    cmd->add_flag("-p,--perceptual", a->o.perceptual,
                  "Also count the pixels Yee's perceptual metric finds visible (OIIO "
                  "compare_Yee, as idiff -p); more than --fail-percent of them fail");
}

// What is printed and written.
void addOutputOptions(CLI::App* cmd, CompareArgs* a) {
    cmd->add_flag("-q,--quiet", a->quiet, "Print nothing; the exit code is the verdict");
    cmd->add_flag("-v,--verbose", a->verbose,
                  "Accepted for idiff's sake: every figure is always printed");
    cmd->add_option("--heatmap", a->o.files.heatmap,
                    "Write the error heatmap at the images' size (.png)");
    cmd->add_flag("--heatmap-bar", a->o.files.heatmapBar,
                  "Put the scale bar and caption under the heatmap (the image gets taller)");
    cmd->add_option("--scale-bar", a->o.files.scaleBar,
                    "Write the heatmap's scale bar and caption as their own image (.png)");
    cmd->add_flag("--signed", a->o.files.heat.signedMap,
                  "Heatmap of the signed luminance error (blue: test darker, red: brighter)");
    cmd->add_option("--colormap", a->o.colormap, "Colour map of the unsigned heatmap")
        ->check(CLI::IsMember({"magma", "viridis", "turbo"}))
        ->default_str("magma");
    cmd->add_option("--heatmap-max", a->o.files.heat.scale,
                    "Error at the top of the heatmap scale (default: p99.9, rounded up)")
        ->check(positiveNumber());
    cmd->add_option("--diff", a->o.files.difference,
                    "Write |TEST - REF| per compared channel plus Y, the luminance difference, "
                    "as float at the images' size (.exr)");
    cmd->add_option("-o", a->o.files.refMinusTest,
                    "idiff's difference image: REF - TEST per compared channel (-abs: "
                    "absolute, -scale: times a factor), float (.exr, .tif)");
    cmd->add_flag("--abs", a->o.files.absolute, "-o writes |REF - TEST| (idiff -abs)");
    cmd->add_option("--scale", a->o.files.scale,
                    "-o multiplies the difference by this (idiff -scale)")
        ->check(finiteNumber())
        ->default_str("1");
    cmd->add_flag("--diff-nonzero-only", a->o.files.nonzeroOnly,
                  "-o writes nothing when the images are equal (idiff -od)");
    cmd->add_option("--side-by-side", a->o.files.sideBySide,
                    "Write reference | test | heatmap with captions (.png)");
    cmd->add_option("--attribution", a->o.files.attribution,
                    "Write the attribution map: the cause of each pixel's difference (.png)");
    cmd->add_option("--json", a->o.json,
                    "Write every figure as JSON (schema shadediff-compare/2; - is stdout, the text "
                    "summary then on stderr)");
    cmd->add_option("--aovs", a->o.aovs,
                    "A shadediff EXR of the same view whose ids, depth and normals both images "
                    "use (masks and attribution for a test image from elsewhere)");
}

// FLIP (compare/flip.h).
void addFlipOptions(CLI::App* cmd, CompareArgs* a) {
    cmd->add_flag("--flip", a->o.flip,
                  "Also report FLIP (NVIDIA's perceptual difference, HPG 2020): LDR-FLIP for "
                  "8-bit images, HDR-FLIP when either holds float colour");
    cmd->add_option("--flip-map", a->o.files.flipMap,
                    "Write the FLIP error map in magma, as NVIDIA's flip tool (.png; implies "
                    "--flip)");
    cmd->add_option("--ppd", a->o.ppd,
                    "FLIP's pixels per degree of visual angle (default 67.02: 0.7 m from a "
                    "0.7 m wide 3840-pixel monitor)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--flip-tonemapper", a->o.toneMapper, "HDR-FLIP's tone mapper")
        ->check(CLI::IsMember({"aces", "hable", "reinhard"}, CLI::ignore_case))
        ->default_str("aces");
    cmd->add_option("--flip-start-exposure", a->o.startExposure,
                    "HDR-FLIP's first exposure, stops (default: from the reference's maximum "
                    "luminance)");
    cmd->add_option("--flip-stop-exposure", a->o.stopExposure,
                    "HDR-FLIP's last exposure, stops (default: from the reference's median "
                    "luminance)");
    cmd->add_option("--flip-exposures", a->o.exposures,
                    "HDR-FLIP's number of exposures (default: max(2, ceil(stop - start)))")
        ->check(CLI::Range(2, 1000));
    cmd->add_option("--fail-flip-mean", a->o.flipRule.failMean,
                    "Fail when the mean FLIP exceeds this (implies --flip)")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--fail-flip-percentile", a->o.flipPercentile,
                    "P:T: fail when FLIP's weighted percentile P (0-100, as the flip tool's "
                    "weighted median and quartiles) exceeds T (implies --flip)");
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
    addSelectionOptions(cmd, a.get());
    addOutputOptions(cmd, a.get());
    addFlipOptions(cmd, a.get());
    addThreadsOption(cmd, a->o.threads);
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
