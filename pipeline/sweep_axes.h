// shadediff::pipeline — sweep's --vary KEY=V1,V2,... (docs/sweep.md): the
// axes of the configurations, every value checked.
#pragma once

#include <string>
#include <vector>

#include "pipeline/sweep.h"

namespace shadediff::pipeline {

// Adds each KEY=V1,V2,... of `vary` to its axis of `axes` (KEY: renderer,
// shading, reflection, tessellation, msaa, spp, size). Throws Error(Usage)
// "sweep: --vary ...", naming the argument and what is wrong with it: no
// "=", an unknown or repeated key, an empty value, or one out of its range.
void addSweepAxes(SweepAxes& axes, const std::vector<std::string>& vary);

}  // namespace shadediff::pipeline
