// shadediff::report — what `shadediff run` leaves for people and tools:
// STEM.json per comparison, run.json (schema shadediff-run/2) and
// report.html, all from a pipeline::RunResult; every sentence of the report
// is generated from the numbers it states.
#pragma once

#include <string>
#include <vector>

#include "compare/compare.h"
#include "pipeline/run.h"

namespace shadediff::report {

inline constexpr const char* kRunSchema = "shadediff-run/2";

// "1.234e-05", "0.0123", "12.5", "114467": the report's number format
// (whole numbers print whole, measurements with 4 significant digits).
std::string formatNumber(double v);

// One figure a sentence states: `value` is the number in the text
// (formatNumber), read from run.json's mode entry at the JSON pointer
// `numerator`, as 100 * numerator / denominator where `denominator` names a
// second pointer (a percentage), else as it is.
struct ClaimFigure {
    std::string numerator, denominator;
    double value = 0;
};
// A sentence of a mode's paragraph and the figures it states (none for a
// sentence that only says what the mode does).
struct Claim {
    std::string text;
    std::vector<ClaimFigure> figures;
};

// What a mode's picture shows, sentence by sentence, every number from the
// result; run.json keeps the claims beside the text, so a test can check
// each against the figures.
std::vector<Claim> explanation(const pipeline::RunResult& run, const pipeline::ModeRun& mode);
std::string explanationText(const std::vector<Claim>& claims);

// The summary `shadediff run` prints: per mode the interior shading error,
// the all-pixel pixel error, the twin agreement and the gate, each labelled.
std::string runSummary(const pipeline::RunResult& run);

// What `shadediff run` prints on stderr after the summary: each mode's gate
// error and coverage gaps, and a line when the gate failed; empty if none.
std::string runProblems(const pipeline::RunResult& run);

// Writes each comparison's JSON, run.json and report.html into `dir`.
// `commandLine` is recorded in run.json and shown in the report.
void writeRunReport(const pipeline::RunResult& run, const std::string& dir,
                    const std::string& commandLine);

}  // namespace shadediff::report
