// The comparison as JSON: every figure of CompareResult, in the schema
// compare/compare_result.schema.json ("shadediff-compare/2"), documented in
// docs/compare.md. Numbers that are infinite (PSNR of equal images, absent
// hard thresholds) are written as null.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "compare/compare.h"
#include "compare/flip.h"

namespace shadediff::compare {

inline constexpr const char* kJsonSchemaVersion = "shadediff-compare/2";

// The pictures written beside the JSON, so a report can find and label them.
struct OutputFiles {
    std::string heatmap;   // path, or empty when none was written
    std::string colormap;  // the heatmap's map: "magma", "viridis", "turbo", "cool-warm"
    bool signedHeatmap = false;
    double heatmapScale = 0;  // linear error at the top of the heatmap's scale
    std::string scaleBar;     // the heatmap's scale bar as its own image: path or empty
    std::string difference;   // the float difference image (--diff, -o): path or empty
    std::string sideBySide;   // path or empty
    std::string attribution;  // path or empty
};

// The comparison as a JSON document (the schema above), for a caller that
// embeds it in a document of its own (run.json) without printing and
// parsing it again.
nlohmann::ordered_json toJson(const CompareResult& result, const OutputFiles& outputs = {});

// The optional `flip` object (compare --flip): the figures of `flip` (its
// mode, ppd and, for HDR, the exposures), the rule and whether it failed,
// the mean and max per region when `regions` is given (frames with ids),
// and the map's path when one was written.
nlohmann::ordered_json flipJson(const FlipResult& flip, const FlipRule& rule,
                                const FlipVerdict& verdict,
                                const std::array<FlipRegionStats, kRegionCount>* regions,
                                const std::string& mapPath);

// Pretty-printed (2-space indent) JSON text, ending with a newline.
std::string toJsonText(const CompareResult& result, const OutputFiles& outputs = {});

// Writes toJsonText through writeOutput (src/util/files.h): "-" is standard output.
// Throws Error(BadInput) "cannot write PATH: reason".
void writeJson(const CompareResult& result, const OutputFiles& outputs, const std::string& path);

// Throws what writeJson would for a missing directory, before any work.
void checkJsonPath(const std::string& path);

}  // namespace shadediff::compare
