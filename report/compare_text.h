// compare's text (docs/commands.md): the figures of one comparison as idiff
// prints them, then the regions, the causes and FLIP.
#pragma once

#include <functional>
#include <string>

#include "compare/compare.h"
#include "pipeline/compare_images.h"

namespace shadediff::report {

// The comparison's figures, one per line, each line ending in a newline.
std::string comparisonText(const compare::CompareResult& result);

// FLIP's figures (and per region when the images carry ids).
std::string flipText(const pipeline::FlipOutcome& flip);

// The observer that prints compare's text as it goes (each comparison's
// figures, the files written, the verdict, the JSON's path), handing every
// piece to `print`; `toStdout` false: the text goes elsewhere than
// standard output (the JSON is there), and the JSON's path is not printed.
pipeline::CompareObserver compareTextObserver(std::function<void(const std::string&)> print,
                                              bool toStdout);

}  // namespace shadediff::report
