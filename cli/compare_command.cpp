#include "cli/compare_command.h"
#include "cli/compare_aovs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <future>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/compare.h"
#include "compare/diff_image.h"
#include "compare/flip.h"
#include "compare/images.h"
#include "compare/json.h"
#include "compare/perceptual.h"
#include "compare/read.h"
#include "compare/select.h"
#include "src/error.h"
#include "src/files.h"

namespace shadediff::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct CompareArgs {
    std::string reference;
    std::vector<std::string> tests;
    double warn = 1e-6, fail = 1e-6;  // idiff's defaults
    double warnPercent = 0, failPercent = 0;
    double hardWarn = kInf, hardFail = kInf;
    std::string heatmap, scaleBar, sideBySide, attribution, json, diff, idiffDiff, aovs;
    bool heatmapBar = false;
    std::string colormap = "magma";
    bool signedMap = false;
    double heatmapMax = 0;
    bool absolute = false, nonzeroOnly = false;
    float scale = 1.0f;
    std::string channels, mask;
    bool perceptual = false, quiet = false, verbose = false;
    int threads = 0;
    compare::RegionRule regions;
    // FLIP (compare/flip.h): --flip, or implied by any option below.
    bool flip = false;
    std::string flipMap;
    double ppd = 0;  // 0: the reference tool's default
    std::string toneMapper = "aces";
    double startExposure = kNaN, stopExposure = kNaN;  // NaN: from the reference
    int exposures = 0;                                 // 0: from the range
    compare::FlipRule flipRule;
    std::string flipPercentile;  // "P:T"

    bool wantsFlip() const { return flip || !flipMap.empty() || flipRule.any(); }
};

const char* kChannels[4] = {"R", "G", "B", "A"};

void printValues(std::FILE* out, const glm::vec4& v, int channels) {
    for (int c = 0; c < channels; ++c) std::fprintf(out, "%s%.6g", c ? ", " : "", v[c]);
}

void printSet(std::FILE* out, const char* name, const compare::SetStats& s) {
    std::fprintf(out, "  %-14s %9llu px", name, static_cast<unsigned long long>(s.pixels));
    if (s.finite == 0)
        std::fprintf(out, "  %s\n", s.pixels ? "no finite pixels" : "no pixels");
    else
        std::fprintf(out, "  mean %.6g  RMS %.6g  max %.6g  over fail %llu\n", s.meanError,
                     s.rmsError, s.maxError, static_cast<unsigned long long>(s.overFail));
}

void printResult(std::FILE* out, const compare::CompareResult& r) {
    std::fprintf(out, "compare %s %s: %dx%d, channels", r.referenceLabel.c_str(),
                 r.testLabel.c_str(), r.width, r.height);
    for (int c = 0; c < 4; ++c)
        if (r.channelMask & (1u << c)) std::fprintf(out, " %s", kChannels[c]);
    if (r.maskedOut > 0)
        std::fprintf(out, ", %llu pixels outside the mask",
                     static_cast<unsigned long long>(r.maskedOut));
    std::fprintf(out, "\n");
    std::fprintf(out, "  mean error  %.6g\n", r.meanError);
    std::fprintf(out, "  RMS error   %.6g\n", r.rmsError);
    if (std::isfinite(r.psnr))
        std::fprintf(out, "  PSNR        %.6g dB (peak %.6g)\n", r.psnr, r.peak);
    else
        std::fprintf(out, "  PSNR        inf\n");
    std::fprintf(out, "  max error   %.6g", r.max.value);
    if (r.max.value > 0) {
        std::fprintf(out, " at (%d, %d) %s: ", r.max.x, r.max.y, kChannels[r.max.channel]);
        printValues(out, r.max.reference, r.channels);
        std::fprintf(out, " vs ");
        printValues(out, r.max.test, r.channels);
    }
    std::fprintf(out, "\n");
    std::fprintf(out, "  luminance   mean |dY| %.6g, mean dY %+.6g, max |dY| %.6g at (%d, %d)\n",
                 r.meanLuminanceError, r.meanSignedLuminanceError, r.maxLuminanceError,
                 r.maxLuminanceX, r.maxLuminanceY);
    const compare::Percentiles& p = r.pixelErrorPercentiles;
    std::fprintf(out, "  pixel error p50 %.6g  p95 %.6g  p99 %.6g  p99.9 %.6g\n", p.p50, p.p95,
                 p.p99, p.p999);
    std::fprintf(out, "  %llu pixels (%.3g%%) over warn %g\n",
                 static_cast<unsigned long long>(r.overWarn.count), r.overWarn.percent,
                 r.overWarn.threshold);
    std::fprintf(out, "  %llu pixels (%.3g%%) over fail %g\n",
                 static_cast<unsigned long long>(r.overFail.count), r.overFail.percent,
                 r.overFail.threshold);
    if (r.nonFinite.either > 0)
        std::fprintf(
            out,
            "  non-finite  %llu pixels excluded (reference %llu, test %llu, mismatched %llu)\n",
            static_cast<unsigned long long>(r.nonFinite.either),
            static_cast<unsigned long long>(r.nonFinite.reference),
            static_cast<unsigned long long>(r.nonFinite.test),
            static_cast<unsigned long long>(r.nonFinite.mismatched));
    if (r.hasIds) {
        std::fprintf(out, "  regions by %s\n",
                     compare::describeRule(r.regionRule, r.regionsUseDepth).c_str());
        for (int k = 0; k < compare::kRegionCount; ++k)
            if (compare::Region(k) != compare::Region::PrimitiveEdge || r.regionRule.twin)
                printSet(out, compare::regionWords(compare::Region(k)), r.regions[k]);
    }
    std::fprintf(out, "  causes     ");
    for (int k = 0; k < compare::kCauseCount; ++k)
        std::fprintf(out, " %s %llu%s", compare::toString(compare::Cause(k)),
                     static_cast<unsigned long long>(r.causes[k]),
                     k + 1 < compare::kCauseCount ? "," : "\n");
}

// FLIP of one pair, with what compare reports beside it.
struct FlipOutcome {
    compare::FlipResult result;
    compare::FlipVerdict verdict;
    bool hasRegions = false;
    std::array<compare::FlipRegionStats, compare::kRegionCount> regions{};
};

// 8-bit files are LDR-FLIP's input; a float file (EXR, float TIFF) on
// either side makes the pair HDR.
FlipOutcome runFlip(const CompareArgs& a, const compare::ImageFile& ref,
                    const compare::ImageFile& test, const compare::CompareOptions& options,
                    std::span<const std::uint8_t> mask) {
    compare::FlipOptions f;
    f.hdr = ref.floatColour || test.floatColour;
    f.ppd = float(a.ppd);
    f.toneMapper = compare::parseToneMapper(a.toneMapper).value_or(compare::ToneMapper::Aces);
    if (!std::isnan(a.startExposure)) f.startExposure = float(a.startExposure);
    if (!std::isnan(a.stopExposure)) f.stopExposure = float(a.stopExposure);
    f.exposures = a.exposures;
    f.threads = a.threads;
    f.mask = mask;
    FlipOutcome out;
    out.result = compare::flipFrames(ref.frame, test.frame, f);
    out.verdict = compare::applyFlipRule(out.result, a.flipRule, mask);
    if (ref.frame.hasIds() && test.frame.hasIds()) {
        const std::vector<compare::Region> regions = compare::classifyRegions(
            ref.frame, test.frame, options.regions, a.threads, options.transparentObjects);
        out.regions = compare::flipByRegion(out.result.map, regions, mask);
        out.hasRegions = true;
    }
    return out;
}

void printFlip(std::FILE* out, const FlipOutcome& o) {
    const compare::FlipResult& f = o.result;
    const compare::FlipStats& s = f.stats;
    std::fprintf(out, "  FLIP        %s, %.4g pixels per degree", f.hdr ? "HDR" : "LDR", f.ppd);
    if (f.hdr)
        std::fprintf(out, ", %s, exposures %.4f to %.4f in %d%s", compare::toString(f.toneMapper),
                     f.startExposure, f.stopExposure, f.exposures,
                     f.medianOfPositive ? " (stop from the median of the lit pixels)" : "");
    std::fprintf(out, "\n");
    if (s.pixels == 0) {
        std::fprintf(out, "              no pixels\n");
        return;
    }
    std::fprintf(out,
                 "              mean %.6f  weighted median %.6f  weighted quartiles %.6f, %.6f\n",
                 s.mean, s.weightedMedian, s.weightedQuartile1, s.weightedQuartile3);
    std::fprintf(out, "              min %.6f  max %.6f\n", s.min, s.max);
    if (o.verdict.percentileValue == o.verdict.percentileValue)
        std::fprintf(out, "              weighted percentile value %.6f\n",
                     o.verdict.percentileValue);
    if (o.hasRegions) {
        std::fprintf(out, "  FLIP by region\n");
        for (int k = 0; k < compare::kRegionCount; ++k) {
            const compare::FlipRegionStats& r = o.regions[std::size_t(k)];
            std::fprintf(out, "  %-14s %9llu px", compare::regionWords(compare::Region(k)),
                         static_cast<unsigned long long>(r.pixels));
            if (r.pixels)
                std::fprintf(out, "  mean %.6f  max %.6f\n", r.mean, r.max);
            else
                std::fprintf(out, "  no pixels\n");
        }
    }
    if (o.verdict.failed) std::fprintf(out, "  FLIP fails its rule\n");
}

compare::Colormap parseColormap(const std::string& s) {
    if (s == "viridis") return compare::Colormap::Viridis;
    if (s == "turbo") return compare::Colormap::Turbo;
    return compare::Colormap::Magma;
}

// With several TEST images, each gets its own outputs: NAME.EXT becomes
// NAME-1.EXT, NAME-2.EXT, ... (by TEST's position); "-" stays "-".
std::string outputFor(const std::string& path, std::size_t index, std::size_t count) {
    if (path.empty() || path == "-" || count == 1) return path;
    const std::filesystem::path p(path);
    return (p.parent_path() /
            (p.stem().string() + "-" + std::to_string(index + 1) + p.extension().string()))
        .string();
}

// Reads REF and the first TEST at the same time; the reference's error first.
std::pair<compare::ImageFile, compare::ImageFile> readPair(const std::string& reference,
                                                           const std::string& test) {
    std::future<compare::ImageFile> refFuture =
        std::async(std::launch::async, compare::readImageFile, reference);
    compare::ImageFile t;
    std::exception_ptr testFailure;
    try {
        t = compare::readImageFile(test);
    } catch (...) {
        testFailure = std::current_exception();
    }
    compare::ImageFile ref = refFuture.get();
    if (testFailure) std::rethrow_exception(testFailure);
    return {std::move(ref), std::move(t)};
}

// The options for one TEST; with --aovs, both frames take that EXR's AOVs.
compare::CompareOptions compareOptions(const CompareArgs& a, compare::ImageFile& ref,
                                       compare::ImageFile& test, unsigned channelMask) {
    compare::CompareOptions options;
    if (!a.aovs.empty()) lendAovs(a.aovs, ref.frame, test.frame, options.objectNames);
    options.warnThreshold = a.warn;
    options.failThreshold = a.fail;
    options.warnPercent = a.warnPercent;
    options.failPercent = a.failPercent;
    options.hardWarn = a.hardWarn;
    options.hardFail = a.hardFail;
    options.channels =
        channelMask ? compare::loopChannels(channelMask) : compare::comparedChannels(ref, test);
    options.channelMask = channelMask;
    options.threads = a.threads;
    options.regions = a.regions;
    options.referenceLabel = a.reference;
    return options;
}

void checkOutputs(const CompareArgs& a) {
    for (std::size_t t = 0; t < a.tests.size(); ++t) {
        const std::size_t n = a.tests.size();
        for (const std::string* p : {&a.heatmap, &a.scaleBar, &a.sideBySide, &a.attribution})
            if (!p->empty()) compare::checkImagePath(outputFor(*p, t, n));
        if (!a.flipMap.empty()) compare::checkImagePath(outputFor(a.flipMap, t, n));
        for (const std::string* p : {&a.diff, &a.idiffDiff})
            if (!p->empty()) compare::checkDifferenceImagePath(outputFor(*p, t, n));
    }
    if (!a.json.empty()) compare::checkJsonPath(a.json);
}

// The pictures and difference images of one comparison; returns what was written.
compare::OutputFiles writeOutputs(const CompareArgs& a, std::size_t t,
                                  const compare::ImageFile& ref, const compare::ImageFile& test,
                                  const compare::CompareResult& result,
                                  const compare::CompareOptions& options,
                                  std::span<const std::uint8_t> mask, std::FILE* out) {
    const std::size_t n = a.tests.size();
    auto say = [&a, out](const std::string& what) {
        if (!a.quiet) std::fprintf(out, "wrote %s\n", what.c_str());
    };
    compare::HeatmapOptions heat;
    heat.colormap = parseColormap(a.colormap);
    heat.signedMap = a.signedMap;
    heat.scale = a.heatmapMax;
    heat.threads = a.threads;
    heat.mask = mask;
    compare::OutputFiles outputs;
    outputs.colormap = a.signedMap ? "cool-warm" : a.colormap;
    outputs.signedHeatmap = a.signedMap;
    outputs.heatmapScale = compare::heatmapScale(result, heat);
    char scale[64];
    std::snprintf(scale, sizeof scale, " (%s, scale %g)", outputs.colormap.c_str(),
                  outputs.heatmapScale);
    if (!a.heatmap.empty()) {
        outputs.heatmap = outputFor(a.heatmap, t, n);
        compare::writeImage(a.heatmapBar
                                ? compare::renderHeatmap(ref.frame, test.frame, result, heat)
                                : compare::renderErrorMap(ref.frame, test.frame, result, heat),
                            outputs.heatmap);
        say(outputs.heatmap + scale);
    }
    if (!a.scaleBar.empty()) {
        outputs.scaleBar = outputFor(a.scaleBar, t, n);
        compare::writeImage(compare::renderScaleBar(result, heat, ref.frame.width),
                            outputs.scaleBar);
        say(outputs.scaleBar + scale);
    }
    if (!a.sideBySide.empty()) {
        outputs.sideBySide = outputFor(a.sideBySide, t, n);
        compare::writeImage(compare::renderSideBySide(ref.frame, test.frame, result, heat),
                            outputs.sideBySide);
        say(outputs.sideBySide);
    }
    if (!a.attribution.empty()) {
        outputs.attribution = outputFor(a.attribution, t, n);
        compare::writeImage(compare::renderAttributionMap(ref.frame, test.frame, result, options),
                            outputs.attribution);
        say(outputs.attribution);
    }
    if (!a.diff.empty()) {
        compare::DifferenceImageOptions d;
        d.channels = options.channels;
        d.mask = mask;
        outputs.difference = outputFor(a.diff, t, n);
        compare::writeDifferenceImage(ref.frame, test.frame, d, outputs.difference);
        say(outputs.difference);
    }
    // idiff's -o: REF - TEST (its first image minus its second), -abs, -scale,
    // not written with -od when nothing differs.
    if (!a.idiffDiff.empty() && (result.max.value != 0 || !a.nonzeroOnly)) {
        compare::DifferenceImageOptions d;
        d.absolute = a.absolute;
        d.scale = a.scale;
        d.channels = options.channels;
        d.luminance = false;
        d.mask = mask;
        const std::string path = outputFor(a.idiffDiff, t, n);
        compare::writeDifferenceImage(ref.frame, test.frame, d, path);
        if (outputs.difference.empty()) outputs.difference = path;
        say(path);
    }
    return outputs;
}

int run(CompareArgs& a) {
    // Fail on a bad output path or option before reading anything.
    if (!a.flipPercentile.empty()) compare::parseFlipPercentileRule(a.flipPercentile, a.flipRule);
    const unsigned channelMask = a.channels.empty() ? 0u : compare::parseChannelList(a.channels);
    checkOutputs(a);
    // With the JSON on standard output (--json -), stdout is that document
    // alone: the text summary goes to stderr.
    std::FILE* out = stdout;
    if (!a.json.empty()) {
        const OutputTarget json = resolveOutput(a.json, OutputKind::Text);
        if (json.kind == OutputTarget::Kind::Descriptor && json.descriptor == 1) out = stderr;
    }

    auto [ref, firstTest] = readPair(a.reference, a.tests.front());
    if (channelMask) compare::clearUnselectedChannels(ref.frame, channelMask);
    std::vector<std::uint8_t> mask;
    if (!a.mask.empty()) mask = compare::readMaskFile(a.mask, ref.frame.width, ref.frame.height);

    nlohmann::ordered_json documents = nlohmann::ordered_json::array();
    int exitCode = 0;
    for (std::size_t t = 0; t < a.tests.size(); ++t) {
        compare::ImageFile test =
            t == 0 ? std::move(firstTest) : compare::readImageFile(a.tests[t]);
        if (channelMask) compare::clearUnselectedChannels(test.frame, channelMask);
        compare::CompareOptions options = compareOptions(a, ref, test, channelMask);
        options.testLabel = a.tests[t];
        options.mask = mask;
        compare::CompareResult result = compare::compareFrames(ref.frame, test.frame, options);
        std::optional<compare::PerceptualResult> perceptual;
        if (a.perceptual) {
            compare::PerceptualOptions p;
            p.mask = mask;
            p.threads = a.threads;
            perceptual = compare::perceptualCompare(ref.frame, test.frame, p);
            // idiff's rule: more failures than -failpercent allows fail.
            if (double(perceptual->failures) > a.failPercent / 100.0 * double(result.pixels))
                result.verdict = compare::Verdict::Fail;
        }
        std::optional<FlipOutcome> flip;
        if (a.wantsFlip()) {
            flip = runFlip(a, ref, test, options, mask);
            if (flip->verdict.failed) result.verdict = compare::Verdict::Fail;
        }
        if (!a.quiet) {
            printResult(out, result);
            if (flip) printFlip(out, *flip);
            if (perceptual)
                std::fprintf(out, "  %llu pixels (%.3g%%) failed the perceptual test\n",
                             static_cast<unsigned long long>(perceptual->failures),
                             perceptual->percent);
        }
        const compare::OutputFiles outputs =
            writeOutputs(a, t, ref, test, result, options, mask, out);
        std::string flipMap;
        if (flip && !a.flipMap.empty()) {
            flipMap = outputFor(a.flipMap, t, a.tests.size());
            compare::writeImage(compare::renderFlipMap(flip->result), flipMap);
            if (!a.quiet) std::fprintf(out, "wrote %s (FLIP, magma)\n", flipMap.c_str());
        }
        if (!a.json.empty()) {
            nlohmann::ordered_json doc = compare::toJson(result, outputs);
            if (flip) {
                doc["flip"] =
                    compare::flipJson(flip->result, a.flipRule, flip->verdict,
                                      flip->hasRegions ? &flip->regions : nullptr, flipMap);
                doc["verdict"] = compare::toString(result.verdict);
                doc["exit_code"] = int(result.verdict);
            }
            if (perceptual) {
                doc["perceptual"] = {{"failures", perceptual->failures},
                                     {"percent", perceptual->percent},
                                     {"luminance", compare::PerceptualOptions{}.luminance},
                                     {"fov_deg", compare::PerceptualOptions{}.fieldOfView}};
                doc["verdict"] = compare::toString(result.verdict);
                doc["exit_code"] = int(result.verdict);
            }
            documents.push_back(std::move(doc));
        }
        if (!a.quiet)
            std::fprintf(out, "%s\n",
                         result.verdict == compare::Verdict::Pass   ? "PASS"
                         : result.verdict == compare::Verdict::Warn ? "WARN"
                                                                    : "FAIL");
        exitCode = std::max(exitCode, int(result.verdict));
    }
    if (!a.json.empty()) {
        // One TEST: its document; several: an array of them, in TEST order.
        const nlohmann::ordered_json& doc = a.tests.size() == 1 ? documents[0] : documents;
        writeOutput(a.json, doc.dump(2) + "\n", OutputKind::Text);
        if (!a.quiet && out == stdout) std::fprintf(out, "wrote %s\n", a.json.c_str());
    }
    return exitCode;
}

}  // namespace

std::vector<Command> registerCompareCommands(CLI::App& app) {
    auto a = std::make_shared<CompareArgs>();
    CLI::App* cmd = app.add_subcommand(
        "compare",
        "Compare two images (anything OIIO reads): statistics as idiff, heatmap, masks and "
        "attribution when both carry shadediff's ids; exit 0 pass, 1 warn, 2 fail, 3 sizes "
        "differ, 4 unreadable");
    cmd->add_option("REF", a->reference, "Reference image")->required();
    cmd->add_option("TEST", a->tests,
                    "Test image(s); several are each compared against REF (JSON: an array)")
        ->required();
    cmd->add_option("--warn", a->warn,
                    "Warn threshold on a pixel's max channel error (linear; idiff -warn)")
        ->check(nonNegativeNumber())
        ->default_str("1e-06");
    cmd->add_option("--fail", a->fail,
                    "Fail threshold on a pixel's max channel error (linear; idiff -fail)")
        ->check(nonNegativeNumber())
        ->default_str("1e-06");
    cmd->add_option("--warn-percent", a->warnPercent,
                    "Percentage of pixels allowed over --warn (idiff -warnpercent)")
        ->check(numberIn(0.0, 100.0))
        ->default_str("0");
    cmd->add_option("--fail-percent", a->failPercent,
                    "Percentage of pixels allowed over --fail, and failing the perceptual test "
                    "(idiff -failpercent)")
        ->check(numberIn(0.0, 100.0))
        ->default_str("0");
    cmd->add_option("--hard-warn", a->hardWarn,
                    "Warn if any channel error exceeds this (idiff -hardwarn)")
        ->check(nonNegativeNumber(/*allowInfinity=*/true));
    cmd->add_option("--hard-fail", a->hardFail,
                    "Fail if any channel error exceeds this (idiff -hardfail)")
        ->check(nonNegativeNumber(/*allowInfinity=*/true));
    cmd->add_option("--channels", a->channels,
                    "Compare only these channels, e.g. RGB, A, R,G (default: RGBA when either "
                    "file has alpha, else RGB)");
    cmd->add_option("--mask", a->mask,
                    "Compare only the pixels where this image (REF's size) is non-zero in R, G "
                    "or B");
    cmd->add_option("--silhouette-depth", a->regions.silhouetteDepth,
                    "Two neighbouring pixels lie on one surface when their depths differ by at "
                    "most this fraction of the larger (default 0.02)")
        ->check(numberIn(0.0, 0.999999));
    cmd->add_flag("--twin", a->regions.twin,
                  "The images render the same mesh: a pixel whose centre hits different "
                  "primitives is a tie-break (primitive-edge), not interior");
    cmd->add_flag("-p,--perceptual", a->perceptual,
                  "Also count the pixels Yee's perceptual metric finds visible (OIIO "
                  "compare_Yee, as idiff -p); more than --fail-percent of them fail");
    cmd->add_flag("-q,--quiet", a->quiet, "Print nothing; the exit code is the verdict");
    cmd->add_flag("-v,--verbose", a->verbose,
                  "Accepted for idiff's sake: every figure is always printed");
    cmd->add_option("--heatmap", a->heatmap, "Write the error heatmap at the images' size (.png)");
    cmd->add_flag("--heatmap-bar", a->heatmapBar,
                  "Put the scale bar and caption under the heatmap (the image gets taller)");
    cmd->add_option("--scale-bar", a->scaleBar,
                    "Write the heatmap's scale bar and caption as their own image (.png)");
    cmd->add_flag("--signed", a->signedMap,
                  "Heatmap of the signed luminance error (blue: test darker, red: brighter)");
    cmd->add_option("--colormap", a->colormap, "Colour map of the unsigned heatmap")
        ->check(CLI::IsMember({"magma", "viridis", "turbo"}))
        ->default_str("magma");
    cmd->add_option("--heatmap-max", a->heatmapMax,
                    "Error at the top of the heatmap scale (default: p99.9, rounded up)")
        ->check(positiveNumber());
    cmd->add_option("--diff", a->diff,
                    "Write |TEST - REF| per compared channel plus Y, the luminance difference, "
                    "as float at the images' size (.exr)");
    cmd->add_option("-o", a->idiffDiff,
                    "idiff's difference image: REF - TEST per compared channel (-abs: "
                    "absolute, -scale: times a factor), float (.exr, .tif)");
    cmd->add_flag("--abs", a->absolute, "-o writes |REF - TEST| (idiff -abs)");
    cmd->add_option("--scale", a->scale, "-o multiplies the difference by this (idiff -scale)")
        ->check(finiteNumber())
        ->default_str("1");
    cmd->add_flag("--diff-nonzero-only", a->nonzeroOnly,
                  "-o writes nothing when the images are equal (idiff -od)");
    cmd->add_option("--side-by-side", a->sideBySide,
                    "Write reference | test | heatmap with captions (.png)");
    cmd->add_option("--attribution", a->attribution,
                    "Write the attribution map: the cause of each pixel's difference (.png)");
    cmd->add_option("--json", a->json,
                    "Write every figure as JSON (schema shadediff-compare/2; - is stdout, the text "
                    "summary then on stderr)");
    cmd->add_option("--aovs", a->aovs,
                    "A shadediff EXR of the same view whose ids, depth and normals both images "
                    "use (masks and attribution for a test image from elsewhere)");
    cmd->add_flag("--flip", a->flip,
                  "Also report FLIP (NVIDIA's perceptual difference, HPG 2020): LDR-FLIP for "
                  "8-bit images, HDR-FLIP when either holds float colour");
    cmd->add_option("--flip-map", a->flipMap,
                    "Write the FLIP error map in magma, as NVIDIA's flip tool (.png; implies "
                    "--flip)");
    cmd->add_option("--ppd", a->ppd,
                    "FLIP's pixels per degree of visual angle (default 67.02: 0.7 m from a "
                    "0.7 m wide 3840-pixel monitor)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--flip-tonemapper", a->toneMapper, "HDR-FLIP's tone mapper")
        ->check(CLI::IsMember({"aces", "hable", "reinhard"}, CLI::ignore_case))
        ->default_str("aces");
    cmd->add_option("--flip-start-exposure", a->startExposure,
                    "HDR-FLIP's first exposure, stops (default: from the reference's maximum "
                    "luminance)");
    cmd->add_option("--flip-stop-exposure", a->stopExposure,
                    "HDR-FLIP's last exposure, stops (default: from the reference's median "
                    "luminance)");
    cmd->add_option("--flip-exposures", a->exposures,
                    "HDR-FLIP's number of exposures (default: max(2, ceil(stop - start)))")
        ->check(CLI::Range(2, 1000));
    cmd->add_option("--fail-flip-mean", a->flipRule.failMean,
                    "Fail when the mean FLIP exceeds this (implies --flip)")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--fail-flip-percentile", a->flipPercentile,
                    "P:T: fail when FLIP's weighted percentile P (0-100, as the flip tool's "
                    "weighted median and quartiles) exceeds T (implies --flip)");
    cmd->add_option("--threads", a->threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    return {{cmd, [a] { return run(*a); }}};
}

}  // namespace shadediff::cli
