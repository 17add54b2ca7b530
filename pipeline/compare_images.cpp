#include "pipeline/compare_images.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <future>
#include <utility>

#include <nlohmann/json.hpp>

#include "compare/diff_image.h"
#include "compare/images.h"
#include "compare/json.h"
#include "compare/read.h"
#include "compare/select.h"
#include "src/scene/frame_info.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::pipeline {
namespace {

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

// The files of TEST number `t` of `count`.
ComparisonFiles filesFor(const CompareImagesOptions& a, std::size_t t, std::size_t count) {
    ComparisonFiles f = a.files;
    for (std::string* p : {&f.heatmap, &f.scaleBar, &f.sideBySide, &f.attribution, &f.difference,
                           &f.refMinusTest, &f.flipMap})
        *p = outputFor(*p, t, count);
    f.heat.colormap = parseColormap(a.colormap);
    f.heat.threads = a.threads;
    return f;
}

void checkOutputs(const CompareImagesOptions& a) {
    for (std::size_t t = 0; t < a.tests.size(); ++t) {
        const ComparisonFiles f = filesFor(a, t, a.tests.size());
        for (const std::string* p :
             {&f.heatmap, &f.scaleBar, &f.sideBySide, &f.attribution, &f.flipMap})
            if (!p->empty()) compare::checkImagePath(*p);
        for (const std::string* p : {&f.difference, &f.refMinusTest})
            if (!p->empty()) compare::checkDifferenceImagePath(*p);
    }
    if (!a.json.empty()) compare::checkJsonPath(a.json);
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

// --aovs: both frames take the ids, depth and normals of the EXR at `path`,
// and its object names.
void lendAovs(const std::string& path, Frame& ref, Frame& test,
              std::vector<std::string>& objectNames) {
    FrameInfo info;
    const Frame aovs = readFrame(path, &info);
    if (!aovs.hasIds())
        throw Error(ExitCode::BadInput,
                    "compare: --aovs " + path +
                        " has no object and primitive ids (an EXR written by shadediff render "
                        "or run carries them)");
    for (const Frame* f : {&ref, &test})
        if (f->width != aovs.width || f->height != aovs.height)
            throw Error(ExitCode::SizeMismatch,
                        "compare: image sizes differ: --aovs " + std::to_string(aovs.width) + "x" +
                            std::to_string(aovs.height) + ", " +
                            (f == &ref ? "reference " : "test ") + std::to_string(f->width) + "x" +
                            std::to_string(f->height));
    for (Frame* f : {&ref, &test}) {
        f->objectId = aovs.objectId;
        f->primitiveId = aovs.primitiveId;
        f->depth = aovs.depth;
        f->normal = aovs.normal;
    }
    objectNames = info.objectNames;
}

// The options for one TEST; with --aovs, both frames take that EXR's AOVs.
compare::CompareOptions compareOptions(const CompareImagesOptions& a, compare::ImageFile& ref,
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

// 8-bit files are LDR-FLIP's input; a float file (EXR, float TIFF) on
// either side makes the pair HDR.
FlipOutcome runFlip(const CompareImagesOptions& a, const compare::ImageFile& ref,
                    const compare::ImageFile& test, const compare::CompareOptions& options) {
    compare::FlipOptions f;
    f.hdr = ref.floatColour || test.floatColour;
    f.ppd = float(a.ppd);
    f.toneMapper = compare::parseToneMapper(a.toneMapper).value_or(compare::ToneMapper::Aces);
    if (!std::isnan(a.startExposure)) f.startExposure = float(a.startExposure);
    if (!std::isnan(a.stopExposure)) f.stopExposure = float(a.stopExposure);
    f.exposures = a.exposures;
    f.threads = a.threads;
    return flipPair(ref.frame, test.frame, f, a.flipRule, options);
}

}  // namespace

FlipOutcome flipPair(const Frame& ref, const Frame& test, const compare::FlipOptions& flip,
                     const compare::FlipRule& rule, const compare::CompareOptions& options) {
    compare::FlipOptions f = flip;
    f.mask = options.mask;
    FlipOutcome out;
    out.result = compare::flipFrames(ref, test, f);
    out.verdict = compare::applyFlipRule(out.result, rule, options.mask);
    if (ref.hasIds() && test.hasIds()) {
        const std::vector<compare::Region> regions = compare::classifyRegions(
            ref, test, options.regions, f.threads, options.transparentObjects);
        out.regions = compare::flipByRegion(out.result.map, regions, options.mask);
        out.hasRegions = true;
    }
    return out;
}

nlohmann::ordered_json comparisonDocument(const compare::CompareResult& result,
                                          const compare::OutputFiles& files,
                                          const FlipOutcome* flip, const compare::FlipRule& rule,
                                          const std::string& flipMap,
                                          const compare::PerceptualResult* perceptual) {
    nlohmann::ordered_json doc = compare::toJson(result, files);
    if (flip)
        doc["flip"] = compare::flipJson(flip->result, rule, flip->verdict,
                                        flip->hasRegions ? &flip->regions : nullptr, flipMap);
    if (perceptual)
        doc["perceptual"] = {{"failures", perceptual->failures},
                             {"percent", perceptual->percent},
                             {"luminance", compare::PerceptualOptions{}.luminance},
                             {"fov_deg", compare::PerceptualOptions{}.fieldOfView}};
    if (flip || perceptual) {
        doc["verdict"] = compare::toString(result.verdict);
        doc["exit_code"] = int(result.verdict);
    }
    return doc;
}

bool jsonOnStdout(const CompareImagesOptions& a) {
    if (a.json.empty()) return false;
    const OutputTarget json = resolveOutput(a.json, OutputKind::Text);
    return json.kind == OutputTarget::Kind::Descriptor && json.descriptor == 1;
}

int compareImages(CompareImagesOptions& a, const CompareObserver& observer) {
    // Fail on a bad output path or option before reading anything.
    if (!a.flipPercentile.empty()) compare::parseFlipPercentileRule(a.flipPercentile, a.flipRule);
    const unsigned channelMask = a.channels.empty() ? 0u : compare::parseChannelList(a.channels);
    checkOutputs(a);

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
            flip = runFlip(a, ref, test, options);
            if (flip->verdict.failed) result.verdict = compare::Verdict::Fail;
        }
        const FlipOutcome* flipPtr = flip ? &*flip : nullptr;
        const compare::PerceptualResult* perceptualPtr = perceptual ? &*perceptual : nullptr;
        if (observer.compared) observer.compared(result, flipPtr, perceptualPtr);
        const ComparisonFiles files = filesFor(a, t, a.tests.size());
        const ComparisonOutputs outputs = renderComparisonFiles(
            ref.frame, test.frame, result, options, files, flip ? &flip->result : nullptr);
        for (const ComparisonWrite& w : outputs.writes) {
            w.write();
            if (observer.wrote) observer.wrote(w);
        }
        if (!a.json.empty())
            documents.push_back(comparisonDocument(result, outputs.files, flipPtr, a.flipRule,
                                                   flip ? files.flipMap : "", perceptualPtr));
        if (observer.judged) observer.judged(result.verdict);
        exitCode = std::max(exitCode, int(result.verdict));
    }
    if (!a.json.empty()) {
        // One TEST: its document; several: an array of them, in TEST order.
        const nlohmann::ordered_json& doc = a.tests.size() == 1 ? documents[0] : documents;
        writeOutput(a.json, doc.dump(2) + "\n", OutputKind::Text);
        if (observer.wroteJson) observer.wroteJson(a.json);
    }
    return exitCode;
}

}  // namespace shadediff::pipeline
