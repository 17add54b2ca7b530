// The one place that turns a comparison of two frames into its files: the
// heatmap (with or without its scale bar), the scale bar alone, the side by
// side, the attribution map, the two difference images, the FLIP map and the
// JSON. compare, run, suite and validate all call it, so a file of one kind
// is the same whichever command wrote it.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "compare/flip.h"
#include "compare/images.h"
#include "compare/json.h"
#include "src/image/frame.h"

namespace shadediff::pipeline {

// What to write. Each name is a file in `dir` (or a path, `dir` empty);
// an empty name writes nothing.
struct ComparisonFiles {
    std::string dir;
    std::string heatmap;      // PNG: the error map, with its scale bar and caption below
    bool heatmapBar = true;   // false: the error map alone (compare's --heatmap)
    std::string scaleBar;     // PNG: the scale bar and caption alone
    std::string sideBySide;   // PNG: reference | test | heatmap, captioned
    std::string attribution;  // PNG: the cause of each pixel's difference
    std::string difference;   // float: |TEST - REF| per compared channel, plus Y
    // float: REF - TEST per compared channel (idiff's -o), |REF - TEST| with
    // `absolute`, times `scale`; with `nonzeroOnly`, not written when equal.
    std::string refMinusTest;
    bool absolute = false, nonzeroOnly = false;
    float scale = 1.0f;
    std::string flipMap;  // PNG: the FLIP map in magma (needs the FLIP result)
    std::string json;     // the comparison as JSON (compare/json.h, shadediff-compare/2)
    // The heatmap's colours and scale; its mask is the comparison's.
    compare::HeatmapOptions heat;
};

// The pictures of a comparison, in memory (the Python module returns them
// as arrays; renderComparisonFiles writes them).
enum class Picture {
    Heatmap,      // the error map with its scale bar and caption below
    ErrorMap,     // the error map alone, at the images' size
    ScaleBar,     // the scale bar and caption alone, the images' width
    SideBySide,   // reference | test | heatmap, captioned
    Attribution,  // the cause of each pixel's difference
    FlipMap,      // FLIP in magma, as NVIDIA's tool writes it (needs `flip`)
};
// `heat`'s mask and threads default to the comparison's.
compare::RgbImage renderPicture(Picture picture, const Frame& ref, const Frame& test,
                                const compare::CompareResult& result,
                                const compare::CompareOptions& options,
                                compare::HeatmapOptions heat,
                                const compare::FlipResult* flip = nullptr);

// One file, rendered, waiting to be written at `path`. `note` is what
// compare prints after "wrote PATH" (" (magma, scale 0.05)" for a heatmap).
struct ComparisonWrite {
    std::string path;
    std::string note;
    std::function<void()> write;
};

struct ComparisonOutputs {
    compare::OutputFiles files;           // the names as the JSON records them
    std::vector<ComparisonWrite> writes;  // in ComparisonFiles' order
};

// Renders the files `files` asks for from a comparison made with `options`
// (and `flip`, for the FLIP map). The pictures are rendered here; the
// difference images and the JSON read `ref`, `test` and `result` when
// written, so those must outlive the writes.
ComparisonOutputs renderComparisonFiles(const Frame& ref, const Frame& test,
                                        const compare::CompareResult& result,
                                        const compare::CompareOptions& options,
                                        const ComparisonFiles& files,
                                        const compare::FlipResult* flip = nullptr);

// Writes every file of `outputs`, in order, on this thread.
void writeComparisonFiles(const ComparisonOutputs& outputs);

// A comparison and its files, written.
struct Comparison {
    compare::CompareResult result;
    compare::OutputFiles files;
};
Comparison compareAndWrite(const Frame& ref, const Frame& test,
                           const compare::CompareOptions& options, const ComparisonFiles& files);

}  // namespace shadediff::pipeline
