// shadediff::report — what `shadediff sweep` leaves: sweep.csv, sweep.json
// (schema shadediff-sweep/3) and the plots (sweep.svg/png: error against
// frame time with the Pareto front; sweep-convergence.svg/png: error
// against tessellation with the fitted slopes), from a pipeline::SweepResult.
// docs/sweep.md documents every column and key.
#pragma once

#include <string>

#include "pipeline/sweep.h"

namespace shadediff::report {

inline constexpr const char* kSweepSchema = "shadediff-sweep/3";

// Writes the files into `dir`; `commandLine` is recorded in sweep.json.
void writeSweepReport(const pipeline::SweepResult& result, const std::string& dir,
                      const std::string& commandLine);

// The table `shadediff sweep` prints: a row per configuration, the errors
// named, the convergence slopes and the references.
std::string sweepTable(const pipeline::SweepResult& result);

// "target rmse <= 0.01: raster phong t=2 (rmse 0.0042, 3.1 ms/frame, 7680
// triangles): 41.2x cheaper than the reference (128 ms)", or that none
// meets it; empty without a target.
std::string targetLine(const pipeline::SweepResult& result);

}  // namespace shadediff::report
