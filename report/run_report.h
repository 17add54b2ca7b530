// shadediff::report — what `shadediff run` leaves for people and tools:
// STEM.json per comparison, run.json (schema shadediff-run/1) and
// report.html, all from a pipeline::RunResult; every sentence of the report
// is generated from the numbers it states.
#pragma once

#include <string>

#include "compare/compare.h"
#include "pipeline/run.h"

namespace shadediff::report {

inline constexpr const char* kRunSchema = "shadediff-run/1";

// "1.234e-05", "0.0123", "12.5", "114467": the report's number format
// (whole numbers print whole, measurements with 4 significant digits).
std::string formatNumber(double v);

// What a mode's picture shows against the reference, in words, with the
// figures of `vsReference` that show it.
std::string explanation(Shading mode, const compare::CompareResult& vsReference);

// Writes each comparison's JSON, run.json and report.html into `dir`.
// `commandLine` is recorded in run.json and shown in the report.
void writeRunReport(const pipeline::RunResult& run, const std::string& dir,
                    const std::string& commandLine);

}  // namespace shadediff::report
