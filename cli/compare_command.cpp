#include "cli/compare_command.h"
#include "cli/compare_aovs.h"

#include <cstdio>
#include <exception>
#include <future>
#include <limits>
#include <memory>
#include <string>

#include "compare/compare.h"
#include "compare/images.h"
#include "compare/json.h"
#include "compare/read.h"
#include "src/error.h"

namespace shadediff::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct CompareArgs {
    std::string reference, test;
    double warn = 1e-6, fail = 1e-6;  // idiff's defaults
    double warnPercent = 0, failPercent = 0;
    double hardWarn = kInf, hardFail = kInf;
    std::string heatmap, sideBySide, attribution, json, aovs;
    std::string colormap = "magma";
    bool signedMap = false;
    double heatmapMax = 0;
    int threads = 0;
};

const char* kChannels[4] = {"R", "G", "B", "A"};

void printValues(const glm::vec4& v, int channels) {
    for (int c = 0; c < channels; ++c) std::printf("%s%.6g", c ? ", " : "", v[c]);
}

void printSet(const char* name, const compare::SetStats& s) {
    std::printf("  %-11s %9llu px  mean %.6g  RMS %.6g  max %.6g  over fail %llu\n", name,
                static_cast<unsigned long long>(s.pixels), s.meanError, s.rmsError, s.maxError,
                static_cast<unsigned long long>(s.overFail));
}

void printResult(const compare::CompareResult& r) {
    std::printf("compare %s %s: %dx%d, channels", r.referenceLabel.c_str(), r.testLabel.c_str(),
                r.width, r.height);
    for (int c = 0; c < r.channels; ++c) std::printf(" %s", kChannels[c]);
    std::printf("\n");
    std::printf("  mean error  %.6g\n", r.meanError);
    std::printf("  RMS error   %.6g\n", r.rmsError);
    if (std::isfinite(r.psnr))
        std::printf("  PSNR        %.6g dB (peak %.6g)\n", r.psnr, r.peak);
    else
        std::printf("  PSNR        inf\n");
    std::printf("  max error   %.6g", r.max.value);
    if (r.max.value > 0) {
        std::printf(" at (%d, %d) %s: ", r.max.x, r.max.y, kChannels[r.max.channel]);
        printValues(r.max.reference, r.channels);
        std::printf(" vs ");
        printValues(r.max.test, r.channels);
    }
    std::printf("\n");
    std::printf("  luminance   mean |dY| %.6g, mean dY %+.6g, max |dY| %.6g at (%d, %d)\n",
                r.meanLuminanceError, r.meanSignedLuminanceError, r.maxLuminanceError,
                r.maxLuminanceX, r.maxLuminanceY);
    const compare::Percentiles& p = r.pixelErrorPercentiles;
    std::printf("  pixel error p50 %.6g  p95 %.6g  p99 %.6g  p99.9 %.6g\n", p.p50, p.p95, p.p99,
                p.p999);
    std::printf("  %llu pixels (%.3g%%) over warn %g\n",
                static_cast<unsigned long long>(r.overWarn.count), r.overWarn.percent,
                r.overWarn.threshold);
    std::printf("  %llu pixels (%.3g%%) over fail %g\n",
                static_cast<unsigned long long>(r.overFail.count), r.overFail.percent,
                r.overFail.threshold);
    if (r.nonFinite.either > 0)
        std::printf(
            "  non-finite  %llu pixels excluded (reference %llu, test %llu, mismatched %llu)\n",
            static_cast<unsigned long long>(r.nonFinite.either),
            static_cast<unsigned long long>(r.nonFinite.reference),
            static_cast<unsigned long long>(r.nonFinite.test),
            static_cast<unsigned long long>(r.nonFinite.mismatched));
    if (r.hasIds)
        for (int k = 0; k < compare::kRegionCount; ++k)
            printSet(compare::toString(compare::Region(k)), r.regions[k]);
    std::printf("  causes     ");
    for (int k = 0; k < compare::kCauseCount; ++k)
        std::printf(" %s %llu%s", compare::toString(compare::Cause(k)),
                    static_cast<unsigned long long>(r.causes[k]),
                    k + 1 < compare::kCauseCount ? "," : "\n");
}

compare::Colormap parseColormap(const std::string& s) {
    if (s == "viridis") return compare::Colormap::Viridis;
    if (s == "turbo") return compare::Colormap::Turbo;
    return compare::Colormap::Magma;
}

int run(const CompareArgs& a) {
    // Fail on a bad output path before reading anything.
    for (const std::string* p : {&a.heatmap, &a.sideBySide, &a.attribution})
        if (!p->empty()) compare::checkImagePath(*p);
    if (!a.json.empty()) compare::checkJsonPath(a.json);

    // The two files are decoded at the same time.
    std::future<compare::ImageFile> refFuture =
        std::async(std::launch::async, compare::readImageFile, a.reference);
    compare::ImageFile test;
    std::exception_ptr testFailure;
    try {
        test = compare::readImageFile(a.test);
    } catch (...) {
        testFailure = std::current_exception();
    }
    compare::ImageFile ref = refFuture.get();  // the reference's error first
    if (testFailure) std::rethrow_exception(testFailure);

    compare::CompareOptions options;
    if (!a.aovs.empty()) lendAovs(a.aovs, ref.frame, test.frame, options.objectNames);
    options.warnThreshold = a.warn;
    options.failThreshold = a.fail;
    options.warnPercent = a.warnPercent;
    options.failPercent = a.failPercent;
    options.hardWarn = a.hardWarn;
    options.hardFail = a.hardFail;
    options.channels = compare::comparedChannels(ref, test);
    options.threads = a.threads;
    options.referenceLabel = a.reference;
    options.testLabel = a.test;
    const compare::CompareResult result = compare::compareFrames(ref.frame, test.frame, options);
    printResult(result);

    compare::HeatmapOptions heat;
    heat.colormap = parseColormap(a.colormap);
    heat.signedMap = a.signedMap;
    heat.scale = a.heatmapMax;
    heat.threads = a.threads;
    compare::OutputFiles outputs;
    if (!a.heatmap.empty()) {
        compare::writeImage(compare::renderHeatmap(ref.frame, test.frame, result, heat), a.heatmap);
        outputs.heatmap = a.heatmap;
        outputs.colormap = a.signedMap ? "cool-warm" : a.colormap;
        outputs.signedHeatmap = a.signedMap;
        outputs.heatmapScale = compare::heatmapScale(result, heat);
        std::printf("wrote %s (%s, scale %g)\n", a.heatmap.c_str(), outputs.colormap.c_str(),
                    outputs.heatmapScale);
    }
    if (!a.sideBySide.empty()) {
        compare::writeImage(compare::renderSideBySide(ref.frame, test.frame, result, heat),
                            a.sideBySide);
        outputs.sideBySide = a.sideBySide;
        std::printf("wrote %s\n", a.sideBySide.c_str());
    }
    if (!a.attribution.empty()) {
        compare::writeImage(compare::renderAttributionMap(ref.frame, test.frame, result, options),
                            a.attribution);
        outputs.attribution = a.attribution;
        std::printf("wrote %s\n", a.attribution.c_str());
    }
    if (!a.json.empty()) {
        compare::writeJson(result, outputs, a.json);
        std::printf("wrote %s\n", a.json.c_str());
    }
    std::printf("%s\n", result.verdict == compare::Verdict::Pass   ? "PASS"
                        : result.verdict == compare::Verdict::Warn ? "WARN"
                                                                   : "FAIL");
    return int(result.verdict);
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
    cmd->add_option("TEST", a->test, "Test image")->required();
    cmd->add_option("--warn", a->warn, "Warn threshold on a pixel's max channel error (linear)")
        ->check(CLI::NonNegativeNumber)
        ->default_str("1e-06");
    cmd->add_option("--fail", a->fail, "Fail threshold on a pixel's max channel error (linear)")
        ->check(CLI::NonNegativeNumber)
        ->default_str("1e-06");
    cmd->add_option("--warn-percent", a->warnPercent, "Percentage of pixels allowed over --warn")
        ->check(CLI::Range(0.0, 100.0))
        ->default_str("0");
    cmd->add_option("--fail-percent", a->failPercent, "Percentage of pixels allowed over --fail")
        ->check(CLI::Range(0.0, 100.0))
        ->default_str("0");
    cmd->add_option("--hard-warn", a->hardWarn, "Warn if any channel error exceeds this")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--hard-fail", a->hardFail, "Fail if any channel error exceeds this")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--heatmap", a->heatmap, "Write the error heatmap with its scale bar (.png)");
    cmd->add_flag("--signed", a->signedMap,
                  "Heatmap of the signed luminance error (blue: test darker, red: brighter)");
    cmd->add_option("--colormap", a->colormap, "Colour map of the unsigned heatmap")
        ->check(CLI::IsMember({"magma", "viridis", "turbo"}))
        ->default_str("magma");
    cmd->add_option("--heatmap-max", a->heatmapMax,
                    "Error at the top of the heatmap scale (default: p99.9, rounded up)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--side-by-side", a->sideBySide,
                    "Write reference | test | heatmap with captions (.png)");
    cmd->add_option("--attribution", a->attribution,
                    "Write the attribution map: the cause of each pixel's difference (.png)");
    cmd->add_option("--json", a->json, "Write every figure as JSON (schema shadediff-compare/1)");
    cmd->add_option("--aovs", a->aovs,
                    "A shadediff EXR of the same view whose ids, depth and normals both images "
                    "use (masks and attribution for a test image from elsewhere)");
    cmd->add_option("--threads", a->threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    return {{cmd, [a] { return run(*a); }}};
}

}  // namespace shadediff::cli
