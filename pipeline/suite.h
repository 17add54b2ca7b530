// shadediff::pipeline — a regression suite: every case of a manifest (or a
// shard of it) rendered, compared with its reference and judged by its
// bound; a failing case does not stop the others. Plain data in and out;
// progress as a callback; nothing printed. report/suite_report.h writes
// suite.json, JUnit XML and index.html, and reads suite.json back to merge
// shards.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "pipeline/manifest.h"

namespace shadediff::pipeline {

// The shard (1-based, of count) a case belongs to: FNV-1a of its name, so
// adding or removing other cases never moves it.
int shardOf(const std::string& caseName, int count);

struct SuiteResult;

struct SuiteOptions {
    std::string dir = "out/suite";       // output folder: DIR/cases/NAME/ per case
    int shardIndex = 1, shardCount = 1;  // run the cases with shardOf(name, count) == index
    std::string filter;                  // ECMAScript regex searched in the case name; empty: all
    int jobs = 1;                        // cases run at once (threads in this process), >= 1
    int threads = 0;                     // the thread budget, split over the jobs; 0 = all cores
    bool update = false;    // golden cases: write the render as the golden (see CaseUpdate)
    int referenceSpp = 16;  // samples per pixel of the supersampled (pixel-error) reference
    // false: a passing case writes no files (its figures are in suite.json):
    // each file costs two fsyncs (writeOutput), most of a small case's time.
    bool passingImages = true;
    raster::Backend backend = raster::Backend::OSMesa;
    // Called after each case, from the worker that ran it (serialised).
    std::function<void(std::size_t done, std::size_t total)> progress;
    // Called once the folder exists, before any scene loads, with the result
    // as it stands (finished false, no cases): the CLI writes it as the
    // shard's suite.json, so that a shard killed or failed before its end
    // leaves a record that merge reports as unfinished, never as passed.
    std::function<void(const SuiteResult& started)> started;
};

enum class CaseStatus { Pass, Fail, Error };
const char* toString(CaseStatus s);  // "pass", "fail", "error"

// The figures of a case's comparison (pixel error: max over RGB of |test - ref|,
// linear units).
struct CaseFigures {
    std::uint64_t pixels = 0;           // in the mask
    std::uint64_t over = 0;             // of those, with pixel error > the case's `fail`
    double percentOver = 0;             // 100 * over / pixels
    double max = 0, rms = 0, mean = 0;  // channel errors over the mask
    int maxX = 0, maxY = 0;             // where max is
    double allMax = 0, allRms = 0;      // every pixel
    double psnr = 0;                    // dB, every pixel; +inf for equal images
    double interiorMax = 0;             // interior pixels; NaN without ids or interior pixels
    // HDR-FLIP over the mask, with the case's "flip" rule only; NaN without
    // it (and flipPercentile NaN when the rule has no percentile).
    double flipMean = std::numeric_limits<double>::quiet_NaN();
    double flipMax = std::numeric_limits<double>::quiet_NaN();
    double flipPercentile = std::numeric_limits<double>::quiet_NaN();
};

struct CaseTimings {
    double sceneSeconds = 0;      // loading the scene: 0, scenes load before the cases
                                  // (SuiteResult::sceneSeconds)
    double setupSeconds = 0;      // the test render's setup (GL context, program, BVH)
    double contextSeconds = 0;    // of which making the GL context (~0 when the thread's kept one
                                  // was reused; raster only)
    double renderSeconds = 0;     // its draw/cast and readback
    double referenceSeconds = 0;  // the reference (0 when another case rendered it)
    double compareSeconds = 0;    // compare (figures, masks, attribution)
    double writeSeconds = 0;      // heatmap drawn; test, reference and heatmap PNGs and the
                                  // compare JSON written
    double totalSeconds = 0;      // wall time of the case
};

// What --update did to a golden.
struct CaseUpdate {
    std::string action;       // "created", "changed", "unchanged" (not rewritten); empty: no update
    double max = 0, rms = 0;  // changed: the old golden against the new render, every pixel
    std::uint64_t differing = 0;  // changed: pixels with any difference
};

struct CaseResult {
    SuiteCase spec;
    CaseStatus status = CaseStatus::Pass;
    int errorCode = 0;    // Error: the exit code of what went wrong (4 bad input, 5 render)
    std::string message;  // failure: the figures against the bound; error: what went wrong
    CaseFigures figures;
    CaseTimings timings;
    CaseUpdate update;
    // Files relative to SuiteResult::dir (empty where not written).
    std::string test, reference, heatmap, json;  // PNG, PNG, PNG, compare JSON
    std::string referenceKind;  // "exact at pixel centres", "twin", "golden FILE", ...
    int threads = 1;            // threads the case ran with
};

struct SuiteResult {
    std::string manifest, description;
    std::uint64_t fingerprint = 0;       // the manifest's
    std::string dir;                     // where the case files are (merge: relative to its output)
    int shardIndex = 1, shardCount = 1;  // merged: index 0, count the shards' count
    std::size_t manifestCases = 0;       // in the whole manifest
    std::string filter;                  // --filter ("" = every case)
    std::size_t filtered = 0;            // left out by --filter
    int jobs = 1, threadsPerJob = 1;
    // false: the record a run writes when it starts (SuiteOptions::started),
    // left as it was by a run that was killed or failed before its end.
    bool finished = true;
    double startedAt = 0, endedAt = 0;  // Unix seconds; merged: first start, last end
    double wallSeconds = 0;             // endedAt - startedAt
    double cpuSeconds = 0;              // the process's CPU time (every thread); merged: the sum
    std::size_t scenes = 0;             // scenes loaded (once each, before the cases)
    double sceneSeconds = 0;            // loading them
    std::vector<CaseResult> cases;      // this shard's, in manifest order
    // merged (else empty): the folders merged, the shards (1-based, of
    // shardCount) whose finished results are in `cases`, the shards that are
    // not (no folder, or one whose run did not finish), and what was found
    // of each of those.
    std::vector<std::string> shards;
    std::vector<int> mergedShards, missingShards;
    std::vector<std::string> missingNotes;  // "shard 2/3: out/shard-2 started ..., did not finish"
};

// The cases of `manifest` this shard and filter select (manifest order).
std::vector<SuiteCase> selectCases(const Manifest& manifest, const SuiteOptions& options,
                                   std::size_t* filtered = nullptr);

// Runs the selection. Throws Error(Usage) for a bad filter or shard,
// Error(BadInput) when the folder cannot be made or a scene does not load;
// a case's own failure (render, missing golden) is its status, not a throw.
SuiteResult runSuite(const Manifest& manifest, const SuiteOptions& options);

// llvmpipe's threads come from the environment (LP_NUM_THREADS), read when
// the first context is made: sets them to each job's share of the thread
// budget, unless the user set them. Call it before runSuite.
void shareLlvmpipeThreads(const SuiteOptions& options);

// The exit code of a result: 5 if a case could not render, else 4 if a case
// had bad input (a missing golden), else 2 if a case failed or a merge is
// missing shards (or the run did not finish), else 0.
int suiteExitCode(const SuiteResult& result);

// Shards' results as one, each case's files prefixed with its shard's
// folder (give the folders as seen from where the merged files go); cases
// in manifest order (SuiteCase::order; for older records by line, then name). An unfinished shard
// (finished false; shardIndex 0 when not even its start was recorded) contributes no case: it and
// every shard of the count that is absent are missingShards, and the result is partial (exit 2 at
// least). Wall time: the first start to the last end; CPU: the sum (of the finished shards). Throws
// Error(BadInput) when they come from different manifests (or filters), are shards of different
// counts, a shard or a case appears twice.
SuiteResult mergeSuites(const std::vector<SuiteResult>& shards);

}  // namespace shadediff::pipeline
