// shadediff::compare — per-pixel differences between a reference and a test
// frame, their statistics (idiff-compatible where idiff has the figure),
// masks that separate coverage from shading, and the attribution of each
// differing pixel to a cause. Plain data in, plain data out; no renderer type
// and no OIIO type crosses this header. docs/compare.md defines every figure.
//
// Conventions used by every field below:
// - "error" of a channel value is |test - ref|, computed as a float
//   subtraction (as OIIO's ImageBufAlgo::compare does), in linear units.
// - "pixel error" is the largest error over the compared channels of a pixel:
//   the quantity the warn/fail thresholds, the percentiles and the unsigned
//   heatmap use.
// - luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (Rec. 709 weights on linear
//   RGB); "luminance error" is Y(test) - Y(ref).
// - A pixel is "finite" when every compared channel is finite in both frames.
//   Only finite pixels enter sums, maxima and percentiles.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compare/regions.h"
#include "src/image/frame.h"

namespace shadediff::compare {

// The outcome of the pass rule; the values are the process exit codes.
enum class Verdict : int { Pass = 0, Warn = 1, Fail = 2 };
const char* toString(Verdict v);  // "pass", "warn", "fail"

// The cause a pixel's difference is attributed to (docs/compare.md).
enum class Cause : std::uint8_t {
    None = 0,       // the pixel does not differ (pixel error 0)
    Quantization,   // differs, but every compared channel encodes to within half an 8-bit
                    // step: |enc(test) - enc(ref)| < 0.5/255, enc = sRGB (alpha: linear),
                    // after clamping to [0, 1]
    Geometry,       // coverage, silhouette or primitive-edge region (compare/regions.h)
    Interpolation,  // interior region: shading (Gouraud, flat faceting, normal interpolation)
    Other,          // background pixels that differ, or frames without ids (no attribution)
    NonFinite,      // a compared channel is NaN or infinite in either frame
    Transparency,   // differs where both frames hit and the nearest surface in either is
                    // transparent (CompareOptions::transparentObjects), ids equal or not:
                    // the blending order of sorted rasterization against exact
                    // compositing, or shading of what is seen through the surface
};
inline constexpr int kCauseCount = 7;
const char* toString(Cause c);  // "none", "quantization", "geometry", "interpolation", ...,
                                // "transparency"

struct CompareOptions {
    // Pass rule (docs/compare.md): thresholds on the pixel error, linear units.
    double warnThreshold = 1e-6;  // like idiff -warn
    double failThreshold = 1e-6;  // like idiff -fail
    double warnPercent = 0.0;     // % of all pixels allowed over warnThreshold (idiff -warnpercent)
    double failPercent = 0.0;     // % of all pixels allowed over failThreshold (idiff -failpercent)
    double hardWarn = std::numeric_limits<double>::infinity();  // warn if max error exceeds it
    double hardFail = std::numeric_limits<double>::infinity();  // fail if max error exceeds it
    int channels = 4;  // compared channels: 3 = RGB, 4 = RGBA
    // A subset of the channels (bit c: channel c of R G B A), or 0 for the
    // first `channels`. The frames must already hold 0 in the channels left
    // out (selectChannels, compare/select.h) and `channels` must reach the
    // highest one selected; means and RMS then divide by the selected count.
    unsigned channelMask = 0;
    // Empty, or one byte per pixel (row-major): 0 = not compared. Pixels
    // outside the mask enter no figure, no count and no cause; `pixels`
    // counts those inside. The bytes must outlive the call.
    std::span<const std::uint8_t> mask;
    int threads = 0;  // worker threads; 0 = all cores. Results do not depend on it.
    // Optional labels, copied into the result (paths when comparing files).
    std::string referenceLabel, testLabel;
    // Optional, indexed by object id: a name and a material name per object.
    // With objectMaterials, per-material statistics are produced as well.
    std::vector<std::string> objectNames, objectMaterials;
    // Optional, indexed by object id: true where the object has a material
    // with d < 1. Differing pixels whose nearest surface is such an object are
    // attributed to Cause::Transparency.
    std::vector<bool> transparentObjects;
    // How the regions are drawn (compare/regions.h): the silhouette's depth
    // jump, and whether the frames are twins (renders of the same mesh).
    RegionRule regions;
};

// Nearest-rank percentiles: the smallest value v such that at least p% of
// the finite pixels have a value <= v. Exact (no binning). 0 without pixels.
struct Percentiles {
    double p50 = 0, p95 = 0, p99 = 0, p999 = 0;  // linear units
};

// The largest channel error and where it is (first in row-major, then
// channel, order on ties, like idiff).
struct MaxError {
    double value = 0;        // linear units; 0 when the frames are equal
    int x = 0, y = 0;        // pixel, row 0 at the top
    int channel = 0;         // 0..3 = R G B A
    glm::vec4 reference{0};  // the pixel's values in the reference
    glm::vec4 test{0};       // and in the test
};

struct ThresholdCount {
    double threshold = 0;     // linear units
    std::uint64_t count = 0;  // finite pixels whose pixel error > threshold
    double percent = 0;       // 100 * count / all pixels
};

struct NonFiniteCounts {
    std::uint64_t reference = 0;  // pixels with a NaN or infinite compared channel in the reference
    std::uint64_t test = 0;       // ... in the test
    std::uint64_t either = 0;     // in either: excluded from every statistic
    std::uint64_t mismatched = 0;  // where the two differ (finite vs not, NaN vs Inf, +Inf vs -Inf
                                   // in some channel): count as failing pixels in the pass rule
};

// Statistics over a set of pixels (a region, an object, a material).
struct SetStats {
    std::uint64_t pixels = 0;       // pixels in the set
    std::uint64_t finite = 0;       // of which finite (the rest are excluded)
    std::uint64_t differing = 0;    // finite pixels with pixel error > 0
    double meanError = 0;           // mean channel error over finite pixels x channels
    double rmsError = 0;            // root mean square channel error, same population
    double maxError = 0;            // largest channel error
    int maxX = 0, maxY = 0;         // where (first on ties); 0, 0 when maxError is 0
    double meanLuminanceError = 0;  // mean |Y(test) - Y(ref)|
    std::uint64_t overWarn = 0;     // finite pixels with pixel error > warnThreshold
    std::uint64_t overFail = 0;     // ... > failThreshold
};

struct ObjectStats {
    std::uint32_t objectId = kNoHit;  // the reference's object id; kNoHit: reference background
    std::string name;                 // CompareOptions::objectNames[id], else empty
    std::string material;             // CompareOptions::objectMaterials[id], else empty
    SetStats stats;
};

struct MaterialStats {
    std::string material;  // CompareOptions::objectMaterials entry
    SetStats stats;        // over the pixels of every object with that material
};

struct CompareResult {
    std::string referenceLabel, testLabel;  // from CompareOptions
    int width = 0, height = 0;              // pixels (the same in both frames)
    int channels = 4;                       // compared channels (3: RGB, 4: RGBA)
    unsigned channelMask = 0xF;             // the compared channels, bit c: R G B A
    std::uint64_t pixels = 0;               // width * height, less maskedOut
    std::uint64_t maskedOut = 0;            // pixels outside CompareOptions::mask
    NonFiniteCounts nonFinite;

    // Per channel, like idiff (OIIO ImageBufAlgo::compare), over finite pixels:
    double meanError = 0;  // sum of channel errors / (finite pixels * channels)
    double rmsError = 0;   // sqrt(sum of squared channel errors / (finite pixels * channels))
    double peak = 1;       // max(1, largest |value| of either frame): PSNR's peak, as idiff
    double psnr = 0;       // 20 log10(peak / rmsError) dB; +inf when rmsError is 0
    MaxError max;

    // Luminance, over finite pixels.
    double meanLuminanceError = 0;        // mean |Y(test) - Y(ref)|
    double meanSignedLuminanceError = 0;  // mean Y(test) - Y(ref): > 0 the test is brighter
    double rmsLuminanceError = 0;         // sqrt(mean (Y(test) - Y(ref))^2)
    double maxLuminanceError = 0;         // max |Y(test) - Y(ref)|
    int maxLuminanceX = 0, maxLuminanceY = 0;

    Percentiles pixelErrorPercentiles;      // of the pixel error (max channel error)
    Percentiles luminanceErrorPercentiles;  // of |Y(test) - Y(ref)|

    ThresholdCount overWarn, overFail;
    // The rule's inputs, echoed (CompareOptions).
    double warnPercent = 0, failPercent = 0, hardWarn = 0, hardFail = 0;
    Verdict verdict = Verdict::Pass;

    // Attribution: pixels per Cause, indexed by int(Cause); sums to `pixels`.
    std::array<std::uint64_t, kCauseCount> causes{};

    // Masks and per-object statistics: only when both frames carry ids.
    bool hasIds = false;
    RegionRule regionRule;         // from CompareOptions
    bool regionsUseDepth = false;  // both frames carried depth, so silhouettes include depth jumps
    std::array<SetStats, kRegionCount> regions{};  // indexed by int(Region)
    std::vector<ObjectStats> objects;              // ascending object id, background last
    std::vector<MaterialStats> materials;          // by name; empty without objectMaterials
};

// Compares `test` against `ref`. Throws Error(SizeMismatch) "compare: image
// sizes differ: reference WxH, test WxH", and Error(Usage) for channels other
// than 3 or 4 or a negative threshold or percentage.
CompareResult compareFrames(const Frame& ref, const Frame& test, const CompareOptions& options);

// The pass rule on given counts (docs/compare.md), N = result.pixels,
// M = result.nonFinite.mismatched:
//   fail  if overFail + M > failPercent/100 * N  or  max error > hardFail
//   warn  if overWarn + M > warnPercent/100 * N  or  max error > hardWarn
//   pass  otherwise
Verdict applyPassRule(const CompareResult& result, const CompareOptions& options);

// Per-pixel quantities for one pixel (the planes the heatmaps show).
struct PixelDifference {
    glm::vec4 absolute{0};    // |test - ref| per channel
    glm::vec4 signedDiff{0};  // test - ref per channel
    float pixelError = 0;     // max of `absolute` over the compared channels
    float luminance = 0;      // Y(test) - Y(ref)
    float squaredError = 0;   // mean over the compared channels of (test - ref)^2
    bool finite = true;       // every compared channel finite in both
};
PixelDifference pixelDifference(const glm::vec4& ref, const glm::vec4& test, int channels);

// The cause of every pixel, row-major (what compareFrames counts), for the
// attribution map. Same size rules and errors as compareFrames.
std::vector<Cause> attributePixels(const Frame& ref, const Frame& test,
                                   const CompareOptions& options);

// The compared channels of `options` as a bit set (bit c: R G B A).
unsigned comparedChannelMask(const CompareOptions& options);

// Rec. 709 luminance of linear RGB.
inline float luminance(const glm::vec4& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

}  // namespace shadediff::compare
