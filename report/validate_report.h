// shadediff::report — what `shadediff validate` leaves for students and
// tools: validate.json (schema shadediff-validate/1), the probe images and
// heatmaps, and report.html, all from a pipeline::ValidateResult.
#pragma once

#include <string>

#include "pipeline/validate.h"

namespace shadediff::report {

inline constexpr const char* kValidateSchema = "shadediff-validate/1";

// validate.json's text. `images` true: each probe names its image files
// (as writeValidateReport writes them, relative to its folder).
std::string validateJson(const pipeline::ValidateResult& result, const std::string& commandLine,
                         bool images);

// What validate prints: a line per probe (verdict, error, what explains it)
// and each finding with its advice.
std::string validateSummary(const pipeline::ValidateResult& result);

// Writes the probe images (PROBE-reference.png, PROBE-yours.png,
// PROBE-heatmap.png and, where a finding explains it, PROBE-explained.png),
// validate.json and report.html into `dir` (created).
void writeValidateReport(const pipeline::ValidateResult& result, const std::string& dir,
                         const std::string& commandLine);

}  // namespace shadediff::report
