// compareFrames: one pass over the pixels for every sum, maximum, count,
// mask and cause, and (only when a percentile is not 0) a second pass that
// makes the histogram percentiles exact.
//
// Percentiles without sorting: a non-negative float's bit pattern orders like
// its value, so pass 1 counts the pixel errors in 32768 bins by the top 16
// bits (sign, exponent, 7 mantissa bits: each bin spans a relative width of
// 2^-7); pass 2 counts, for the few bins that hold a wanted rank, the low 16
// bits. The two together pin the exact float at each rank. Exact zeros are
// counted apart, so identical regions never need pass 2.
#include "compare/compare.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>

#include "src/util/error.h"
#include "src/util/parallel.h"

namespace shadediff::compare {

const char* toString(Verdict v) {
    switch (v) {
        case Verdict::Pass:
            return "pass";
        case Verdict::Warn:
            return "warn";
        case Verdict::Fail:
            return "fail";
    }
    return "?";
}

const char* toString(Cause c) {
    switch (c) {
        case Cause::None:
            return "none";
        case Cause::Quantization:
            return "quantization";
        case Cause::Geometry:
            return "geometry";
        case Cause::Interpolation:
            return "interpolation";
        case Cause::Other:
            return "other";
        case Cause::NonFinite:
            return "non_finite";
        case Cause::Transparency:
            return "transparency";
    }
    return "?";
}

namespace {

using parallel::forEachChunk;
using parallel::kChunkRows;

// How a value is non-finite: 0 finite, 1 NaN, 2 +Inf, 3 -Inf.
int finiteClass(float v) {
    if (std::isfinite(v)) return 0;
    if (std::isnan(v)) return 1;
    return v > 0 ? 2 : 3;
}

bool allFinite(const glm::vec4& v, int channels) {
    for (int c = 0; c < channels; ++c)
        if (!std::isfinite(v[c])) return false;
    return true;
}

float clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }

// Half an 8-bit step, in encoded units.
constexpr float kHalfStep = 0.5f / 255.0f;

// The slope of the sRGB encoding, d enc / dx at x in [0, 1]: 12.92 on the
// linear segment, (1.055 / 2.4) x^(1/2.4 - 1) above it. It never increases
// (12.70 just above the joint), which the bounds below rely on.
double srgbSlope(double x) {
    return x <= 0.0031308 ? 12.92 : 1.055 / 2.4 * std::pow(x, 1.0 / 2.4 - 1.0);
}

// Bounds of the slope on bins of floats in [0, 1], a bin being the floats
// that share their top 12 bits (sign, exponent, 3 mantissa bits): the slope
// varies by at most 7% across one.
struct SlopeBins {
    static constexpr int kShift = 20;
    static constexpr int kCount = (0x3F800000 >> kShift) + 1;  // up to and including 1.0
    std::array<float, kCount> max{}, min{};                    // over the bin
    SlopeBins() {
        for (int i = 0; i < kCount; ++i) {
            const float lo = std::bit_cast<float>(std::uint32_t(i) << kShift);
            const float hi = std::min(1.0f, std::bit_cast<float>(std::uint32_t(i + 1) << kShift));
            max[i] = float(srgbSlope(lo));
            min[i] = float(srgbSlope(hi));
        }
    }
    static int bin(float v) { return int(std::bit_cast<std::uint32_t>(v) >> kShift); }
};

// Every compared channel within half an 8-bit step after encoding both
// values (sRGB for colour, linear for alpha), clamped to [0, 1]:
// |srgbEncode(a) - srgbEncode(b)| < 0.5/255.
//
// Without pow where it can: by the mean value theorem the encoded difference
// is slope(xi) * |a - b| for some xi between a and b, so it lies between
// |a - b| times the slope's minimum at the larger value and its maximum at
// the smaller. Only when those bounds straddle half a step (within a 0.1%
// margin, far wider than float rounding) are the two values encoded.
bool withinHalfStep(const glm::vec4& a, const glm::vec4& b, int channels) {
    static const SlopeBins slopes;
    constexpr float kMargin = 1e-3f;
    int uncertain[3];
    int nUncertain = 0;
    for (int c = 0; c < channels; ++c) {
        const float ca = clamp01(a[c]), cb = clamp01(b[c]);
        const float lo = std::min(ca, cb), hi = std::max(ca, cb);
        const float d = hi - lo;
        if (d == 0.0f) continue;
        if (c == 3) {
            if (!(d < kHalfStep)) return false;
            continue;
        }
        if (d * slopes.min[SlopeBins::bin(hi)] >= kHalfStep * (1.0f + kMargin)) return false;
        if (d * slopes.max[SlopeBins::bin(lo)] < kHalfStep * (1.0f - kMargin)) continue;
        uncertain[nUncertain++] = c;
    }
    for (int k = 0; k < nUncertain; ++k) {
        const int c = uncertain[k];
        if (!(std::abs(srgbEncode(clamp01(a[c])) - srgbEncode(clamp01(b[c]))) < kHalfStep))
            return false;
    }
    return true;
}

// True when both frames hit something at pixel i and either's nearest surface
// is a transparent object. Different ids count too: the rasterizer's ids are
// those of the last transparent surface it blended, the ray tracer's the
// nearest, so a wrong blending order also shows as an id mismatch.
bool transparentAt(const std::vector<bool>& transparent, const Frame& ref, const Frame& test,
                   std::size_t i) {
    if (transparent.empty()) return false;
    const std::uint32_t a = ref.objectId[i], b = test.objectId[i];
    if (a == kNoHit || b == kNoHit) return false;  // a silhouette: geometry
    auto is = [&](std::uint32_t id) { return id < transparent.size() && transparent[id]; };
    return is(a) || is(b);
}

Cause causeOf(bool finite, float pixelError, const glm::vec4& a, const glm::vec4& b, int channels,
              bool hasIds, Region region, bool transparent) {
    if (!finite) return Cause::NonFinite;
    if (pixelError == 0.0f) return Cause::None;
    if (withinHalfStep(a, b, channels)) return Cause::Quantization;
    if (!hasIds) return Cause::Other;
    if (transparent) return Cause::Transparency;
    switch (region) {
        case Region::Coverage:
        case Region::Silhouette:
        case Region::PrimitiveEdge:
            return Cause::Geometry;
        case Region::Interior:
            return Cause::Interpolation;
        case Region::Background:
            return Cause::Other;
    }
    return Cause::Other;
}

// Sums and extremes of a set of pixels, mergeable in any order (ties of the
// maximum go to the first pixel in row-major order).
struct SetAccumulator {
    std::uint64_t pixels = 0, finite = 0, differing = 0, overWarn = 0, overFail = 0;
    double sumError = 0, sumSquared = 0, sumLuminance = 0;
    double maxError = 0;
    int maxX = 0, maxY = 0;

    void merge(const SetAccumulator& o) {
        pixels += o.pixels;
        finite += o.finite;
        differing += o.differing;
        overWarn += o.overWarn;
        overFail += o.overFail;
        sumError += o.sumError;
        sumSquared += o.sumSquared;
        sumLuminance += o.sumLuminance;
        if (o.maxError > maxError || (o.maxError == maxError && o.maxError > 0 &&
                                      std::pair(o.maxY, o.maxX) < std::pair(maxY, maxX))) {
            maxError = o.maxError;
            maxX = o.maxX;
            maxY = o.maxY;
        }
    }

    SetStats finish(int channels) const {
        SetStats s;
        s.pixels = pixels;
        s.finite = finite;
        s.differing = differing;
        const double values = double(finite) * channels;
        s.meanError = values > 0 ? sumError / values : 0.0;
        s.rmsError = values > 0 ? std::sqrt(sumSquared / values) : 0.0;
        s.maxError = maxError;
        s.maxX = maxX;
        s.maxY = maxY;
        s.meanLuminanceError = finite > 0 ? sumLuminance / double(finite) : 0.0;
        s.overWarn = overWarn;
        s.overFail = overFail;
        return s;
    }
};

// What one pixel contributes to a SetAccumulator.
struct PixelSample {
    bool finite;
    float pixelError;
    double sumError, sumSquared;  // over the compared channels
    double luminanceError;        // |Y(test) - Y(ref)|
    bool overWarn, overFail;
    int x, y;
};

void add(SetAccumulator& acc, const PixelSample& s) {
    ++acc.pixels;
    if (!s.finite) return;
    ++acc.finite;
    acc.differing += s.pixelError > 0.0f;
    acc.overWarn += s.overWarn;
    acc.overFail += s.overFail;
    acc.sumError += s.sumError;
    acc.sumSquared += s.sumSquared;
    acc.sumLuminance += s.luminanceError;
    if (s.pixelError > acc.maxError) {  // strict: the first pixel wins ties
        acc.maxError = s.pixelError;
        acc.maxX = s.x;
        acc.maxY = s.y;
    }
}

constexpr int kCoarseBins = 1 << 15;  // top 16 bits of a non-negative float

std::uint32_t floatBits(float v) { return std::bit_cast<std::uint32_t>(v); }

// Everything one chunk of rows contributes.
struct ChunkResult {
    SetAccumulator all;
    NonFiniteCounts nonFinite;
    MaxError max;  // value 0: none yet
    double peak = 1.0;
    double sumLuminanceSigned = 0, sumLuminanceSquared = 0;
    double maxLuminance = 0;
    int maxLuminanceX = 0, maxLuminanceY = 0;
    std::uint64_t zeroPixelError = 0, zeroLuminance = 0;
    std::array<std::uint64_t, kCauseCount> causes{};
    std::array<SetAccumulator, kRegionCount> regions{};
    std::vector<std::pair<std::uint32_t, SetAccumulator>> objects;  // in order of appearance
};

// Histograms of one worker, and the memory its chunks' regions are drawn in.
struct WorkerHistograms {
    std::vector<std::uint32_t> pixelError, luminance;
    std::vector<Region> regions;
    std::vector<std::uint8_t> regionScratch;
    WorkerHistograms() : pixelError(kCoarseBins, 0), luminance(kCoarseBins, 0) {}
};

void checkInputs(const Frame& ref, const Frame& test, const CompareOptions& options) {
    if (ref.width != test.width || ref.height != test.height)
        throw Error(ExitCode::SizeMismatch,
                    "compare: image sizes differ: reference " + std::to_string(ref.width) + "x" +
                        std::to_string(ref.height) + ", test " + std::to_string(test.width) + "x" +
                        std::to_string(test.height));
    for (const Frame* f : {&ref, &test}) {
        const std::size_t n = f->pixelCount();
        auto planeOk = [n](std::size_t size) { return size == 0 || size == n; };
        if (f->width < 0 || f->height < 0 || f->rgba.size() != n || !planeOk(f->objectId.size()) ||
            !planeOk(f->primitiveId.size()) || !planeOk(f->depth.size()))
            throw Error(ExitCode::BadInput,
                        std::string("compare: invalid ") + (f == &ref ? "reference" : "test") +
                            " frame: a pixel plane does not have width*height entries");
    }
    if (options.channels != 3 && options.channels != 4)
        throw Error(ExitCode::Usage, "compare: channels must be 3 (RGB) or 4 (RGBA), got " +
                                         std::to_string(options.channels));
    if (options.channelMask > 0xF || (options.channelMask >> options.channels) != 0)
        throw Error(ExitCode::Usage, "compare: the channel selection " +
                                         std::to_string(options.channelMask) +
                                         " does not fit in the compared channels");
    if (!options.mask.empty() && options.mask.size() != ref.pixelCount())
        throw Error(ExitCode::SizeMismatch,
                    "compare: the mask has " + std::to_string(options.mask.size()) +
                        " pixels, the images " + std::to_string(ref.pixelCount()));
    auto nonNegative = [](double v, const char* what) {
        if (!(v >= 0.0))
            throw Error(ExitCode::Usage, std::string("compare: ") + what + " must be >= 0, got " +
                                             std::to_string(v));
    };
    checkRule(options.regions);
    nonNegative(options.warnThreshold, "warn threshold");
    nonNegative(options.failThreshold, "fail threshold");
    nonNegative(options.hardWarn, "hard warn threshold");
    nonNegative(options.hardFail, "hard fail threshold");
    for (double p : {options.warnPercent, options.failPercent})
        if (!(p >= 0.0 && p <= 100.0))
            throw Error(ExitCode::Usage,
                        "compare: percentages must be in [0, 100], got " + std::to_string(p));
}

// The 1-based ranks of the percentiles among n sorted values (nearest rank).
std::array<std::uint64_t, 4> percentileRanks(std::uint64_t n) {
    constexpr double kP[4] = {50.0, 95.0, 99.0, 99.9};
    std::array<std::uint64_t, 4> r{};
    for (int k = 0; k < 4; ++k) {
        // ceil(p/100 * n) computed in integers where it matters: p * n / 100
        // with p * 10 integral.
        const std::uint64_t p10 = std::uint64_t(std::llround(kP[k] * 10.0));
        r[k] = std::max<std::uint64_t>(1, (p10 * n + 999) / 1000);
    }
    return r;
}

// Frames with at most this many finite pixels get their percentiles by
// selection instead of histograms.
constexpr std::uint64_t kSortLimit = 1 << 16;

Percentiles selectPercentiles(std::vector<float>& values) {
    Percentiles p;
    if (values.empty()) return p;
    const std::array<std::uint64_t, 4> ranks = percentileRanks(values.size());
    double* fields[4] = {&p.p50, &p.p95, &p.p99, &p.p999};
    for (int k = 0; k < 4; ++k) {
        auto nth = values.begin() + std::ptrdiff_t(ranks[k] - 1);
        std::nth_element(values.begin(), nth, values.end());
        *fields[k] = *nth;
    }
    return p;
}

// Percentile selection from the coarse histogram; `fine` resolves bins.
struct PercentileTarget {
    std::uint64_t rank = 0;       // 1-based among all finite pixels
    bool zero = false;            // the value is an exact zero
    std::uint32_t bin = 0;        // coarse bin holding the rank
    std::uint64_t rankInBin = 0;  // 1-based within the bin (zeros excluded from bin 0)
};

std::array<PercentileTarget, 4> locate(const std::vector<std::uint64_t>& hist, std::uint64_t zeros,
                                       std::uint64_t n) {
    std::array<PercentileTarget, 4> t{};
    if (n == 0) return t;
    const std::array<std::uint64_t, 4> ranks = percentileRanks(n);
    for (int k = 0; k < 4; ++k) {
        t[k].rank = ranks[k];
        if (ranks[k] <= zeros) {
            t[k].zero = true;
            continue;
        }
        std::uint64_t below = zeros;
        for (std::uint32_t b = 0; b < hist.size(); ++b) {
            if (below + hist[b] >= ranks[k]) {
                t[k].bin = b;
                t[k].rankInBin = ranks[k] - below;
                break;
            }
            below += hist[b];
        }
    }
    return t;
}

struct ScanInputs {
    const Frame& ref;
    const Frame& test;
    float warnThreshold, failThreshold;  // compared as float, as idiff does
    const std::vector<bool>& transparentObjects;
    const std::uint8_t* mask;  // nullptr: every pixel
    const RegionRule& regions;
};

// Pass 1 over rows [y0, y1): C compared channels, with or without ids. The
// sums run in locals and are stored once, so the loop keeps them in registers.
template <int C, bool kIds>
void scanRows(const ScanInputs& in, int y0, int y1, ChunkResult& r, WorkerHistograms& h) {
    const Frame& ref = in.ref;
    const Frame& test = in.test;
    const int width = ref.width;
    const float warnT = in.warnThreshold, failT = in.failThreshold;
    std::uint32_t* pixelHist = h.pixelError.data();
    std::uint32_t* lumHist = h.luminance.data();

    SetAccumulator all;
    double peak = 1.0, sumSigned = 0.0, sumSquaredLum = 0.0;
    float maxValue = 0.0f, maxLum = 0.0f;
    std::size_t maxIndex = 0, maxLumIndex = 0;
    int maxChannel = 0;
    std::uint64_t zeroPixel = 0, zeroLum = 0;
    std::array<std::uint64_t, kCauseCount> causes{};

    std::unordered_map<std::uint32_t, std::size_t> objectIndex;
    std::uint32_t lastObject = kNoHit;
    std::size_t lastSlot = std::size_t(-1);

    const Region* regionRows = nullptr;
    if constexpr (kIds) {
        h.regions.resize(std::size_t(y1 - y0) * width);
        classifyRows(ref, test, in.regions, y0, y1, h.regions.data(), h.regionScratch,
                     in.transparentObjects);
        regionRows = h.regions.data();
    }
    const std::uint8_t* mask = in.mask;
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * width + x;
            if (mask && !mask[i]) continue;
            const glm::vec4 a = ref.rgba[i];
            const glm::vec4 b = test.rgba[i];
            PixelSample s{};
            bool fa = true, fb = true;
            for (int c = 0; c < C; ++c) {
                fa = fa && std::isfinite(a[c]);
                fb = fb && std::isfinite(b[c]);
            }
            s.finite = fa && fb;
            if (!s.finite) {
                r.nonFinite.reference += !fa;
                r.nonFinite.test += !fb;
                ++r.nonFinite.either;
                bool mismatch = false;
                for (int c = 0; c < C; ++c) mismatch |= finiteClass(a[c]) != finiteClass(b[c]);
                r.nonFinite.mismatched += mismatch;
            } else {
                float pixelError = 0.0f, absMax = 0.0f;
                for (int c = 0; c < C; ++c) {
                    // As OIIO: the difference in float, then summed in double.
                    const float f = std::abs(a[c] - b[c]);
                    s.sumError += f;
                    s.sumSquared += double(f) * double(f);
                    absMax = std::max(absMax, std::max(std::abs(a[c]), std::abs(b[c])));
                    if (f > maxValue) {  // strict: the first one wins ties, as idiff
                        maxValue = f;
                        maxIndex = i;
                        maxChannel = c;
                    }
                    pixelError = std::max(pixelError, f);
                }
                peak = std::max(peak, double(absMax));
                s.pixelError = pixelError;
                s.overWarn = pixelError > warnT;
                s.overFail = pixelError > failT;
                const float dy = luminance(b) - luminance(a);
                const float ady = std::abs(dy);
                s.luminanceError = ady;
                sumSigned += dy;
                sumSquaredLum += double(dy) * double(dy);
                if (ady > maxLum) {
                    maxLum = ady;
                    maxLumIndex = i;
                }
                if (pixelError == 0.0f)
                    ++zeroPixel;
                else
                    ++pixelHist[floatBits(pixelError) >> 16];
                if (ady == 0.0f)
                    ++zeroLum;
                else
                    ++lumHist[floatBits(ady) >> 16];
            }
            s.x = x;
            s.y = y;
            add(all, s);
            Region region = Region::Background;
            if constexpr (kIds) {
                region = regionRows[std::size_t(y - y0) * width + x];
                add(r.regions[int(region)], s);
                const std::uint32_t id = ref.objectId[i];
                if (id != lastObject || lastSlot == std::size_t(-1)) {
                    auto [it, fresh] = objectIndex.try_emplace(id, r.objects.size());
                    if (fresh) r.objects.emplace_back(id, SetAccumulator{});
                    lastObject = id;
                    lastSlot = it->second;
                }
                add(r.objects[lastSlot].second, s);
            }
            ++causes[int(causeOf(s.finite, s.pixelError, a, b, C, kIds, region,
                                 kIds && transparentAt(in.transparentObjects, ref, test, i)))];
        }
    }
    r.all = all;
    r.peak = peak;
    r.sumLuminanceSigned = sumSigned;
    r.sumLuminanceSquared = sumSquaredLum;
    r.zeroPixelError = zeroPixel;
    r.zeroLuminance = zeroLum;
    r.causes = causes;
    if (maxValue > 0.0f) {
        r.max.value = maxValue;
        r.max.x = int(maxIndex % width);
        r.max.y = int(maxIndex / width);
        r.max.channel = maxChannel;
        r.max.reference = ref.rgba[maxIndex];
        r.max.test = test.rgba[maxIndex];
    }
    if (maxLum > 0.0f) {
        r.maxLuminance = maxLum;
        r.maxLuminanceX = int(maxLumIndex % width);
        r.maxLuminanceY = int(maxLumIndex / width);
    }
}

// The coarse bins pass 2 resolves: metric 0 pixel error, 1 |luminance error|.
struct RefineTargets {
    std::array<std::vector<int>, 2> slot;                 // per coarse bin: its slot, or -1
    std::array<std::uint32_t, 2> lo{~0u, ~0u}, hi{0, 0};  // range of wanted bins
};

// Pass 2 over pixels [begin, end): the low 16 bits of the values that fall in
// a wanted coarse bin, counted per slot.
template <int C>
void refineRows(const Frame& ref, const Frame& test, const std::uint8_t* mask, std::size_t begin,
                std::size_t end, const RefineTargets& t, std::vector<std::uint32_t>* fine) {
    const std::uint32_t lo0 = t.lo[0], span0 = t.hi[0] - t.lo[0];
    const std::uint32_t lo1 = t.lo[1], span1 = t.hi[1] - t.lo[1];
    for (std::size_t i = begin; i < end; ++i) {
        if (mask && !mask[i]) continue;
        const glm::vec4 a = ref.rgba[i];
        const glm::vec4 b = test.rgba[i];
        bool finite = true;
        float pixelError = 0.0f;
        for (int c = 0; c < C; ++c) {
            finite = finite && std::isfinite(a[c]) && std::isfinite(b[c]);
            pixelError = std::max(pixelError, std::abs(a[c] - b[c]));
        }
        if (!finite) continue;
        // Zeros are counted apart: their bits (0) never fall in a wanted bin.
        const std::uint32_t pe = floatBits(pixelError);
        if ((pe >> 16) - lo0 <= span0 && pixelError != 0.0f)
            if (int s = t.slot[0][pe >> 16]; s >= 0) ++fine[s][pe & 0xFFFFu];
        const float ady = std::abs(luminance(b) - luminance(a));
        const std::uint32_t ly = floatBits(ady);
        if ((ly >> 16) - lo1 <= span1 && ady != 0.0f)
            if (int s = t.slot[1][ly >> 16]; s >= 0) ++fine[s][ly & 0xFFFFu];
    }
}

}  // namespace

PixelDifference pixelDifference(const glm::vec4& ref, const glm::vec4& test, int channels) {
    PixelDifference d;
    d.finite = allFinite(ref, channels) && allFinite(test, channels);
    float squared = 0.0f;
    for (int c = 0; c < channels; ++c) {
        const float s = test[c] - ref[c];
        d.signedDiff[c] = s;
        d.absolute[c] = std::abs(s);
        d.pixelError = std::max(d.pixelError, d.absolute[c]);
        squared += s * s;
    }
    d.squaredError = squared / float(channels);
    d.luminance = luminance(test) - luminance(ref);
    return d;
}

unsigned comparedChannelMask(const CompareOptions& options) {
    return options.channelMask ? options.channelMask : (1u << options.channels) - 1u;
}

Verdict applyPassRule(const CompareResult& r, const CompareOptions& o) {
    const double n = double(r.pixels);
    const double m = double(r.nonFinite.mismatched);
    if (double(r.overFail.count) + m > o.failPercent / 100.0 * n || r.max.value > o.hardFail)
        return Verdict::Fail;
    if (double(r.overWarn.count) + m > o.warnPercent / 100.0 * n || r.max.value > o.hardWarn)
        return Verdict::Warn;
    return Verdict::Pass;
}

std::vector<Cause> attributePixels(const Frame& ref, const Frame& test,
                                   const CompareOptions& options) {
    checkInputs(ref, test, options);
    const int channels = options.channels;
    const bool hasIds = ref.hasIds() && test.hasIds();
    std::vector<Cause> causes(ref.pixelCount(), Cause::None);
    const std::vector<Region> regions =
        hasIds ? classifyRegions(ref, test, options.regions, options.threads,
                                 options.transparentObjects)
               : std::vector<Region>();
    const int chunks = parallel::chunkCount(ref.height);
    forEachChunk(chunks, parallel::workerCount(options.threads, chunks), [&](int chunk, int) {
        const int y1 = std::min(ref.height, (chunk + 1) * kChunkRows);
        for (int y = chunk * kChunkRows; y < y1; ++y)
            for (int x = 0; x < ref.width; ++x) {
                const std::size_t i = ref.index(x, y);
                if (!options.mask.empty() && !options.mask[i]) continue;  // Cause::None
                const PixelDifference d = pixelDifference(ref.rgba[i], test.rgba[i], channels);
                const Region region = hasIds ? regions[i] : Region::Background;
                causes[i] = causeOf(
                    d.finite, d.pixelError, ref.rgba[i], test.rgba[i], channels, hasIds, region,
                    hasIds && transparentAt(options.transparentObjects, ref, test, i));
            }
    });
    return causes;
}

CompareResult compareFrames(const Frame& ref, const Frame& test, const CompareOptions& options) {
    checkInputs(ref, test, options);
    const int channels = options.channels;
    const bool hasIds = ref.hasIds() && test.hasIds();
    const int width = ref.width, height = ref.height;
    const int chunks = parallel::chunkCount(height);
    const int workers = parallel::workerCount(options.threads, chunks);

    std::vector<ChunkResult> results(chunks);
    std::vector<WorkerHistograms> histograms(workers);

    // Pass 1: everything but the exact percentiles.
    const std::uint8_t* mask = options.mask.empty() ? nullptr : options.mask.data();
    const ScanInputs in{ref,
                        test,
                        float(options.warnThreshold),
                        float(options.failThreshold),
                        options.transparentObjects,
                        mask,
                        options.regions};
    forEachChunk(chunks, workers, [&](int chunk, int worker) {
        const int y0 = chunk * kChunkRows, y1 = std::min(height, y0 + kChunkRows);
        ChunkResult& r = results[chunk];
        WorkerHistograms& h = histograms[worker];
        if (channels == 4)
            hasIds ? scanRows<4, true>(in, y0, y1, r, h) : scanRows<4, false>(in, y0, y1, r, h);
        else
            hasIds ? scanRows<3, true>(in, y0, y1, r, h) : scanRows<3, false>(in, y0, y1, r, h);
    });

    // Merge in chunk order.
    CompareResult out;
    out.referenceLabel = options.referenceLabel;
    out.testLabel = options.testLabel;
    out.width = width;
    out.height = height;
    out.channels = channels;
    out.channelMask = comparedChannelMask(options);
    const int counted = std::popcount(out.channelMask);  // the means' channel count
    out.hasIds = hasIds;
    out.regionRule = options.regions;
    out.regionsUseDepth = hasIds && regionsUseDepth(ref, test);
    SetAccumulator all;
    std::array<SetAccumulator, kRegionCount> regions{};
    std::map<std::uint32_t, SetAccumulator> objects;
    double sumLuminanceSigned = 0, sumLuminanceSquared = 0;
    std::uint64_t zeroPixelError = 0, zeroLuminance = 0;
    for (const ChunkResult& r : results) {
        all.merge(r.all);
        for (int k = 0; k < kRegionCount; ++k) regions[k].merge(r.regions[k]);
        for (const auto& [id, acc] : r.objects) objects[id].merge(acc);
        out.nonFinite.reference += r.nonFinite.reference;
        out.nonFinite.test += r.nonFinite.test;
        out.nonFinite.either += r.nonFinite.either;
        out.nonFinite.mismatched += r.nonFinite.mismatched;
        if (r.max.value > out.max.value) out.max = r.max;  // chunks in order: first wins ties
        out.peak = std::max(out.peak, r.peak);
        sumLuminanceSigned += r.sumLuminanceSigned;
        sumLuminanceSquared += r.sumLuminanceSquared;
        if (r.maxLuminance > out.maxLuminanceError) {
            out.maxLuminanceError = r.maxLuminance;
            out.maxLuminanceX = r.maxLuminanceX;
            out.maxLuminanceY = r.maxLuminanceY;
        }
        zeroPixelError += r.zeroPixelError;
        zeroLuminance += r.zeroLuminance;
        for (int k = 0; k < kCauseCount; ++k) out.causes[k] += r.causes[k];
    }

    out.pixels = all.pixels;
    out.maskedOut = std::uint64_t(width) * std::uint64_t(height) - all.pixels;
    const SetStats allStats = all.finish(counted);
    out.meanError = allStats.meanError;
    out.rmsError = allStats.rmsError;
    out.psnr = out.rmsError > 0 ? 20.0 * std::log10(out.peak / out.rmsError)
                                : std::numeric_limits<double>::infinity();
    const std::uint64_t finite = all.finite;
    out.meanLuminanceError = allStats.meanLuminanceError;
    out.meanSignedLuminanceError = finite > 0 ? sumLuminanceSigned / double(finite) : 0.0;
    out.rmsLuminanceError = finite > 0 ? std::sqrt(sumLuminanceSquared / double(finite)) : 0.0;
    const double n = double(out.pixels);
    out.overWarn = {options.warnThreshold, all.overWarn, n > 0 ? 100.0 * all.overWarn / n : 0.0};
    out.overFail = {options.failThreshold, all.overFail, n > 0 ? 100.0 * all.overFail / n : 0.0};
    out.warnPercent = options.warnPercent;
    out.failPercent = options.failPercent;
    out.hardWarn = options.hardWarn;
    out.hardFail = options.hardFail;
    out.verdict = applyPassRule(out, options);

    if (hasIds) {
        for (int k = 0; k < kRegionCount; ++k) out.regions[k] = regions[k].finish(counted);
        std::map<std::string, SetAccumulator> materials;
        auto label = [](const std::vector<std::string>& v, std::uint32_t id) {
            return id < v.size() ? v[id] : std::string();
        };
        for (const auto& [id, acc] : objects) {
            if (id == kNoHit) continue;
            ObjectStats o{id, label(options.objectNames, id), label(options.objectMaterials, id),
                          acc.finish(counted)};
            if (!options.objectMaterials.empty()) materials[o.material].merge(acc);
            out.objects.push_back(std::move(o));
        }
        if (auto it = objects.find(kNoHit); it != objects.end())
            out.objects.push_back({kNoHit, "background", "", it->second.finish(counted)});
        for (const auto& [name, acc] : materials)
            out.materials.push_back({name, acc.finish(counted)});
    }

    // Percentiles. Up to kSortLimit finite pixels: by selection on the values
    // themselves (cheaper than pass 2's histograms for small frames). Above:
    // coarse bins from pass 1, exact values from pass 2. Both are exact.
    if (finite <= kSortLimit) {
        std::vector<float> pixelErrors, luminanceErrors;
        pixelErrors.reserve(finite);
        luminanceErrors.reserve(finite);
        for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
            if (mask && !mask[i]) continue;
            const PixelDifference d = pixelDifference(ref.rgba[i], test.rgba[i], channels);
            if (!d.finite) continue;
            pixelErrors.push_back(d.pixelError);
            luminanceErrors.push_back(std::abs(d.luminance));
        }
        out.pixelErrorPercentiles = selectPercentiles(pixelErrors);
        out.luminanceErrorPercentiles = selectPercentiles(luminanceErrors);
        return out;
    }
    std::vector<std::uint64_t> pixelHist(kCoarseBins, 0), luminanceHist(kCoarseBins, 0);
    for (const WorkerHistograms& h : histograms)
        for (int b = 0; b < kCoarseBins; ++b) {
            pixelHist[b] += h.pixelError[b];
            luminanceHist[b] += h.luminance[b];
        }
    histograms.clear();
    const std::array<PercentileTarget, 4> pixelTargets = locate(pixelHist, zeroPixelError, finite);
    const std::array<PercentileTarget, 4> lumTargets = locate(luminanceHist, zeroLuminance, finite);

    // The distinct coarse bins to resolve: (metric, bin) -> slot.
    std::vector<std::pair<int, std::uint32_t>> slots;
    auto slotOf = [&slots](int metric, std::uint32_t bin) {
        for (std::size_t s = 0; s < slots.size(); ++s)
            if (slots[s] == std::pair(metric, bin)) return int(s);
        slots.emplace_back(metric, bin);
        return int(slots.size() - 1);
    };
    std::array<int, 4> pixelSlot{-1, -1, -1, -1}, lumSlot{-1, -1, -1, -1};
    for (int k = 0; k < 4; ++k) {
        if (finite > 0 && !pixelTargets[k].zero) pixelSlot[k] = slotOf(0, pixelTargets[k].bin);
        if (finite > 0 && !lumTargets[k].zero) lumSlot[k] = slotOf(1, lumTargets[k].bin);
    }
    std::vector<std::vector<std::uint32_t>> fine;  // [worker * slots + slot][low 16 bits]
    if (!slots.empty()) {
        fine.assign(std::size_t(workers) * slots.size(), std::vector<std::uint32_t>(1 << 16, 0));
        // Per metric, the slot of each coarse bin (-1: not wanted) and the
        // range of wanted bins, which rejects most pixels in one comparison.
        RefineTargets targets;
        for (auto& w : targets.slot) w.assign(kCoarseBins, -1);
        for (std::size_t s = 0; s < slots.size(); ++s) {
            const auto [metric, bin] = slots[s];
            targets.slot[metric][bin] = int(s);
            targets.lo[metric] = std::min(targets.lo[metric], bin);
            targets.hi[metric] = std::max(targets.hi[metric], bin);
        }
        forEachChunk(chunks, workers, [&](int chunk, int worker) {
            std::vector<std::uint32_t>* mine = &fine[std::size_t(worker) * slots.size()];
            const std::size_t begin = std::size_t(chunk) * kChunkRows * width;
            const std::size_t end = std::size_t(std::min(height, (chunk + 1) * kChunkRows)) * width;
            if (channels == 4)
                refineRows<4>(ref, test, mask, begin, end, targets, mine);
            else
                refineRows<3>(ref, test, mask, begin, end, targets, mine);
        });
    }
    auto resolve = [&](const PercentileTarget& t, int slot) -> double {
        if (slot < 0) return 0.0;  // no pixels, or an exact zero
        std::uint64_t below = 0;
        for (std::uint32_t low = 0; low < (1u << 16); ++low) {
            std::uint64_t count = 0;
            for (int w = 0; w < workers; ++w)
                count += fine[std::size_t(w) * slots.size() + slot][low];
            if (below + count >= t.rankInBin)
                return double(std::bit_cast<float>((t.bin << 16) | low));
            below += count;
        }
        return 0.0;  // unreachable: the bin holds rankInBin values
    };
    auto fill = [&](Percentiles& p, const std::array<PercentileTarget, 4>& t,
                    const std::array<int, 4>& slot) {
        double* fields[4] = {&p.p50, &p.p95, &p.p99, &p.p999};
        for (int k = 0; k < 4; ++k) *fields[k] = resolve(t[k], slot[k]);
    };
    fill(out.pixelErrorPercentiles, pixelTargets, pixelSlot);
    fill(out.luminanceErrorPercentiles, lumTargets, lumSlot);
    return out;
}

}  // namespace shadediff::compare
