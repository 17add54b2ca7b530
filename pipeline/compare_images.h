// compare's work (the idiff-style command, docs/commands.md): read REF and
// each TEST, compare them (compare/compare.h), add FLIP and Yee's perceptual
// test when asked, write the files (pipeline/comparison.h) and the JSON.
// The command line only fills CompareImagesOptions and prints what the
// observer hears.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/compare.h"
#include "compare/flip.h"
#include "compare/perceptual.h"
#include "compare/regions.h"
#include "pipeline/comparison.h"

namespace shadediff::pipeline {

struct CompareImagesOptions {
    std::string reference;
    std::vector<std::string> tests;   // each compared with `reference`
    double warn = 1e-6, fail = 1e-6;  // idiff's defaults, linear
    double warnPercent = 0, failPercent = 0;
    double hardWarn = std::numeric_limits<double>::infinity();
    double hardFail = std::numeric_limits<double>::infinity();
    std::string channels;  // "RGB", "A", "R,G"...; empty: RGBA with alpha, else RGB
    std::string mask;      // an image of REF's size; empty: every pixel
    std::string aovs;      // a shadediff EXR whose ids, depth and normals both images take
    compare::RegionRule regions;
    bool perceptual = false;  // Yee's test (OIIO compare_Yee, idiff -p)
    int threads = 0;          // 0: all cores
    // The files of each comparison (names are paths; with several TESTs each
    // gets NAME-1.EXT, NAME-2.EXT... by position; "-" stays "-").
    ComparisonFiles files;
    std::string colormap = "magma";  // the unsigned heatmap's: magma, viridis, turbo
    std::string json;                // shadediff-compare/2; "-" is stdout; several TESTs: an array
    // FLIP (compare/flip.h): `flip`, or implied by the map or a rule.
    bool flip = false;
    double ppd = 0;  // 0: FLIP's default
    std::string toneMapper = "aces";
    double startExposure = std::numeric_limits<double>::quiet_NaN();  // NaN: from REF
    double stopExposure = std::numeric_limits<double>::quiet_NaN();
    int exposures = 0;  // 0: from the range
    compare::FlipRule flipRule;
    std::string flipPercentile;  // "P:T"

    bool wantsFlip() const { return flip || !files.flipMap.empty() || flipRule.any(); }
};

// FLIP of one pair, with what compare reports beside it.
struct FlipOutcome {
    compare::FlipResult result;
    compare::FlipVerdict verdict;
    bool hasRegions = false;  // false when the images carry no ids
    std::array<compare::FlipRegionStats, compare::kRegionCount> regions{};
};

// FLIP of a pair as compare reports it: the figures under `rule` (over the
// comparison's mask) and, when both frames carry ids, per region.
FlipOutcome flipPair(const Frame& ref, const Frame& test, const compare::FlipOptions& flip,
                     const compare::FlipRule& rule, const compare::CompareOptions& options);

// compare's JSON document for one pair (shadediff-compare/2): compare/json.h's,
// with FLIP and Yee's test added when given (and the verdict they may change).
nlohmann::ordered_json comparisonDocument(const compare::CompareResult& result,
                                          const compare::OutputFiles& files,
                                          const FlipOutcome* flip, const compare::FlipRule& rule,
                                          const std::string& flipMap,
                                          const compare::PerceptualResult* perceptual);

// What compare reports while it works, in this order for each TEST.
struct CompareObserver {
    std::function<void(const compare::CompareResult&, const FlipOutcome*,
                       const compare::PerceptualResult*)>
        compared;
    std::function<void(const ComparisonWrite&)> wrote;  // after each file
    std::function<void(compare::Verdict)> judged;
    std::function<void(const std::string&)> wroteJson;  // the JSON, once, at the end
};

// Compares; returns the exit code (the worst verdict: 0 pass, 1 warn, 2
// fail). Throws Error before reading anything for a bad option or output
// path, Error(BadInput) for an unreadable image, Error(SizeMismatch) when
// the sizes differ.
int compareImages(CompareImagesOptions& options, const CompareObserver& observer);

// True when the JSON goes to standard output, so the text must not.
bool jsonOnStdout(const CompareImagesOptions& options);

}  // namespace shadediff::pipeline
