// shadediff::compare — FLIP, the perceptual difference evaluator of
// Andersson et al. ("FLIP: A Difference Evaluator for Alternating Images",
// HPG 2020) and its HDR extension ("Visualizing Errors in Rendered High
// Dynamic Range Images", Eurographics 2021), with the constants and the
// documented behaviour of NVIDIA's reference tool (NVlabs/flip, v1.6), so
// that its figures can be compared with ours to 1e-4. Plain data in, plain
// data out. docs/compare.md ("FLIP") says what the figures mean.
//
// LDR-FLIP takes two images in linear RGB, clamped to [0, 1] (alpha is not
// looked at), and gives per pixel an error in [0, 1]:
// - colour: YCxCz (linear opponent space, D65), each channel filtered by its
//   contrast sensitivity function at `ppd` pixels per degree (Gaussians;
//   the blue-yellow one a sum of two), back to linear RGB clamped to [0, 1],
//   CIELab, Hunt adjustment (a, b times L / 100), HyAB distance, raised to
//   0.7 and remapped to [0, 1] (the first 40% of the largest distance, green
//   against blue, to [0, 0.95]);
// - features: edges (first derivative of a Gaussian of 0.082 degrees) and
//   points (second derivative) of the achromatic channel, the larger
//   difference, over sqrt(2), raised to 0.5;
// - FLIP = colour ^ (1 - features).
// The image border is extended by its edge pixels (clamp to edge).
//
// HDR-FLIP takes linear RGB of any range: the images are exposed (times
// 2^e) at `exposures` exposures evenly spaced from start to stop, tone
// mapped, clamped to [0, 1], and the FLIP of a pixel is its largest
// LDR-FLIP over the exposures.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "compare/images.h"
#include "compare/regions.h"
#include "src/image/frame.h"

namespace shadediff::compare {

enum class ToneMapper { Aces, Hable, Reinhard };
const char* toString(ToneMapper t);  // "aces", "hable", "reinhard"
// "aces", "hable", "reinhard" (any case); nullopt otherwise.
std::optional<ToneMapper> parseToneMapper(std::string_view s);

// Pixels per degree of visual angle for an observer at `distance` from a
// monitor `monitorWidth` wide showing `resolutionX` pixels across (metres,
// metres, pixels): distance * resolutionX / monitorWidth * pi / 180, in
// float as the reference tool computes it (the small-angle approximation).
float flipPixelsPerDegree(float distance, float resolutionX, float monitorWidth);
// The reference tool's default: 0.7 m from a 0.7 m wide monitor of 3840
// pixels, 67.02 pixels per degree.
float flipDefaultPpd();

struct FlipOptions {
    bool hdr = false;  // false: LDR-FLIP of the clamped images; true: HDR-FLIP
    float ppd = 0;     // pixels per degree; 0: flipDefaultPpd()
    ToneMapper toneMapper = ToneMapper::Aces;  // HDR only
    // HDR only: the exposure range in stops (EV, the images times 2^e), and
    // the number of exposures; unset: from the reference (flipExposureRange,
    // flipExposureCount).
    std::optional<float> startExposure, stopExposure;
    int exposures = 0;         // 0: flipExposureCount(start, stop); else at least 2
    bool exposureMap = false;  // HDR only: fill FlipResult::exposureMap
    int threads = 0;           // 0: all cores. Results do not depend on it.
    // Empty, or one byte per pixel (row-major), 0 = not counted: FLIP is
    // computed over the whole image (its filters look at neighbourhoods), and
    // the statistics count only the pixels inside.
    std::span<const std::uint8_t> mask;
};

// Statistics of a FLIP map as the reference tool prints them. The weighted
// percentile P of a set of values is the smallest value v, in ascending
// order, at which the running sum of the values exceeds P times their sum
// (each value weighted by itself: large errors count more); 0 when the sum
// is 0.
struct FlipStats {
    std::uint64_t pixels = 0;  // pixels counted
    double mean = 0, max = 0, min = 0;
    double weightedMedian = 0;                            // weighted percentile 0.5
    double weightedQuartile1 = 0, weightedQuartile3 = 0;  // 0.25 and 0.75
};

// The exposure range HDR-FLIP derives from the reference (the HDR-FLIP
// paper, as the reference tool computes it): with x the exposed value at
// which the tone mapper reaches 0.85, start = log2(x / Ymax) and stop =
// log2(x / Ymedian), Y the luminance (Rec. 709 weights) of the reference's
// pixels, the median the element at index n/2 in ascending order.
// Where the reference tool is undefined, ours is not: non-finite
// luminances are left out; when the median is not positive (a black
// background covering half of a render) the median of the positive
// luminances is used (`medianOfPositive` says so); when no luminance is
// positive, start = stop = 0.
struct FlipExposureRange {
    float start = 0, stop = 0;
    bool medianOfPositive = false;
};
FlipExposureRange flipExposureRange(const Frame& ref, ToneMapper toneMapper);
// max(2, ceil(stop - start)), the reference tool's default count.
int flipExposureCount(float start, float stop);

struct FlipResult {
    int width = 0, height = 0;
    std::vector<float> map;  // FLIP per pixel, row-major, in [0, 1]
    bool hdr = false;
    float ppd = 0;
    // HDR only: what was used.
    ToneMapper toneMapper = ToneMapper::Aces;
    float startExposure = 0, stopExposure = 0;
    int exposures = 0;
    bool medianOfPositive = false;  // flipExposureRange's fallback was taken
    // HDR with FlipOptions::exposureMap: per pixel i / (exposures - 1) for
    // the exposure i whose LDR-FLIP was the largest (the first on ties; 0
    // where every exposure gives 0).
    std::vector<float> exposureMap;
    FlipStats stats;  // over the pixels of FlipOptions::mask
};

// FLIP of `test` against `ref` (RGB; alpha is not looked at). Throws
// Error(SizeMismatch) "flip: image sizes differ: reference WxH, test WxH";
// Error(Usage) for ppd not positive and finite, exposures 1 or negative, a
// start exposure above the stop exposure, or a mask of another size.
FlipResult flipFrames(const Frame& ref, const Frame& test, const FlipOptions& options = {});

// The statistics of `map` over the pixels where `mask` is non-zero (all
// when empty).
FlipStats flipStats(std::span<const float> map, std::span<const std::uint8_t> mask = {});
// The weighted percentile `p` (in [0, 1], as FlipStats defines it) of `map`
// over the pixels of `mask`.
double flipWeightedPercentile(std::span<const float> map, double p,
                              std::span<const std::uint8_t> mask = {});

// A pass rule on FLIP (compare --fail-flip-mean, --fail-flip-percentile):
// fail when the mean exceeds failMean, or when the weighted percentile
// `percentile` (a percentage, 0 to 100) exceeds percentileThreshold. Unset
// (NaN) parts do not fail.
struct FlipRule {
    double failMean = std::numeric_limits<double>::quiet_NaN();
    double percentile = std::numeric_limits<double>::quiet_NaN();  // percent
    double percentileThreshold = std::numeric_limits<double>::quiet_NaN();
    bool any() const { return failMean == failMean || percentile == percentile; }
};
struct FlipVerdict {
    bool failed = false;
    double percentileValue = std::numeric_limits<double>::quiet_NaN();  // when the rule has one
};
FlipVerdict applyFlipRule(const FlipResult& result, const FlipRule& rule,
                          std::span<const std::uint8_t> mask = {});
// Parses "P:T" (--fail-flip-percentile): P in [0, 100], T in [0, 1]. Throws
// Error(Usage) "--fail-flip-percentile: ..." otherwise.
void parseFlipPercentileRule(const std::string& text, FlipRule& rule);

// The mean and the maximum of FLIP per region (compare/regions.h), and the
// pixels counted; a region without pixels has pixels 0 (and no figures).
struct FlipRegionStats {
    std::uint64_t pixels = 0;
    double mean = 0, max = 0;
};
std::array<FlipRegionStats, kRegionCount> flipByRegion(std::span<const float> map,
                                                       std::span<const Region> regions,
                                                       std::span<const std::uint8_t> mask = {});

// The map as the reference tool writes it: each value rounded to one of
// 256 steps, v -> round(255 v), coloured by magma (compare/colormaps.h).
RgbImage renderFlipMap(const FlipResult& result);

}  // namespace shadediff::compare
