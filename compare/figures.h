// The error figures of a speed/accuracy sweep (shadediff sweep): a handful
// of numbers per comparison, over all pixels and over the interior, so that
// silhouette aliasing and shading error are reported apart. Conventions as in
// compare.h ("error" of a channel, "pixel error" = its max over the channels).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "compare/regions.h"
#include "src/image/frame.h"

namespace shadediff::compare {

// Over a set without finite pixels every figure is NaN (no figure, never 0);
// percentOver is NaN only without pixels (non-finite ones count as over).
struct ErrorFigures {
    std::uint64_t pixels = 0;     // pixels in the set (finite ones enter the figures)
    double rmse = 0;              // sqrt(mean over finite pixels x channels of (test - ref)^2)
    double meanAbs = 0;           // mean over finite pixels x channels of |test - ref|
    double p99 = 0;               // 99th percentile (nearest rank) of the pixel error
    double max = 0;               // largest pixel error
    double percentOver = 0;       // 100 * (pixels with pixel error > threshold) / pixels
    std::uint64_t nonFinite = 0;  // pixels with a NaN/Inf compared channel in either frame;
                                  // counted as over the threshold
};

struct SweepErrors {
    ErrorFigures all;       // every pixel
    ErrorFigures interior;  // the interior region (compare/regions.h): same object, no
                            // silhouette or depth jump nearby, triangle edges inside an object
                            // kept (tessellation shading error is what the interior measures)
};

// Memory sweepErrors works in, kept by a caller that compares many frames:
// fresh buffers of a frame's size page-fault in (about 12 us a 4 KiB page on
// this project's VM), which was half of a 480x360 comparison's time. One per
// thread that compares; its contents between calls mean nothing.
struct SweepScratch {
    std::vector<float> all, interior;
    std::vector<std::uint32_t> histogram;
    std::vector<Region> regions;
    std::vector<std::uint8_t> regionRows;
};

// Throws Error(SizeMismatch) when the sizes differ, Error(Usage) for channels
// other than 3 or 4, or for a bad rule. The interior needs object ids in both
// frames; without them it is empty. The figures do not depend on `scratch`
// (nullptr: its own).
SweepErrors sweepErrors(const Frame& ref, const Frame& test, double threshold, int channels = 3,
                        SweepScratch* scratch = nullptr, const RegionRule& rule = {});

// The least-squares line through (log10 x, log10 y) of the points with
// positive finite coordinates: y ~ x^slope (a convergence order, a growth
// exponent). NaN with fewer than two such points or when every x is the same.
struct LogLogFit {
    double slope = 0, intercept = 0;  // log10 y = intercept + slope * log10 x
    int points = 0;                   // the points that entered
};
LogLogFit fitLogLog(const std::vector<glm::dvec2>& points);

}  // namespace shadediff::compare
