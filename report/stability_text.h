// shadediff::report — `shadediff stability`'s table: each case of the
// shading model at its extremes, float and GLSL against double, and what
// the figures say (pipeline/stability.h).
#pragma once

#include <string>

#include "pipeline/stability.h"

namespace shadediff::report {

// The table and the lines under it, as the terminal shows them.
std::string stabilityText(const pipeline::StabilityResult& r);

}  // namespace shadediff::report
