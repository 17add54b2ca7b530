#include "compare/figures.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "compare/compare.h"
#include "src/util/error.h"
#include "src/util/parallel.h"

namespace shadediff::compare {
namespace {

// One pixel's terms: the arithmetic of pixelDifference (compare.h) for the
// figures sweep reports, computed once for every set the pixel is in.
struct PixelTerms {
    bool finite = true;
    float squared = 0.0f, pixelError = 0.0f;
    double absolute = 0;

    template <int C>
    [[gnu::always_inline]] static PixelTerms of(const glm::vec4& ref, const glm::vec4& test) {
        PixelTerms t;
        for (int c = 0; c < C; ++c) {
            t.finite = t.finite && std::isfinite(ref[c]) && std::isfinite(test[c]);
            const float s = test[c] - ref[c];
            t.absolute += double(std::abs(s));
            t.pixelError = std::max(t.pixelError, std::abs(s));
            t.squared += s * s;
        }
        return t;
    }
};

// The sums of one pixel set over one row, kept in registers.
struct RowSums {
    std::uint64_t pixels = 0, over = 0, nonFinite = 0;
    double sumSquared = 0, sumAbs = 0, max = 0;
    float* errors;  // where the next finite pixel's error goes

    template <int C>
    [[gnu::always_inline]] void add(const PixelTerms& t, double threshold) {
        ++pixels;
        if (!t.finite) {
            ++nonFinite;
            ++over;
            return;
        }
        sumAbs += t.absolute;
        sumSquared += double(t.squared / float(C)) * C;
        max = std::max(max, double(t.pixelError));
        over += t.pixelError > threshold;
        *errors++ = t.pixelError;
    }
};

// The figures of one pixel set: row sums added up in row order.
struct Accumulator {
    std::uint64_t pixels = 0, over = 0, nonFinite = 0;
    double sumSquared = 0, sumAbs = 0, max = 0;
    std::vector<float>& errors;  // pixel errors of finite pixels, for the percentile
    std::vector<std::uint32_t>& histogram;
    std::size_t kept = 0;  // of `errors`, sized for every pixel

    Accumulator(std::vector<float>& errors, std::vector<std::uint32_t>& histogram,
                std::size_t pixels)
        : errors(errors), histogram(histogram) {
        if (errors.size() < pixels) errors.resize(pixels);
    }

    RowSums row() { return RowSums{.errors = errors.data() + kept}; }
    void add(const RowSums& r) {
        pixels += r.pixels;
        over += r.over;
        nonFinite += r.nonFinite;
        sumSquared += r.sumSquared;
        sumAbs += r.sumAbs;
        max = std::max(max, r.max);
        kept = std::size_t(r.errors - errors.data());
    }

    ErrorFigures figures(int channels) {
        ErrorFigures f;
        f.pixels = pixels;
        f.nonFinite = nonFinite;
        const double n = double(kept) * channels;
        // A set without finite pixels has no figures: NaN, never 0.
        constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
        f.rmse = f.meanAbs = f.p99 = kNone;
        if (n > 0) {
            f.rmse = std::sqrt(sumSquared / n);
            f.meanAbs = sumAbs / n;
            // Nearest rank: the ceil(0.99 n)-th smallest.
            const std::size_t rank = std::size_t(std::ceil(0.99 * double(kept)));
            f.p99 = select(std::max<std::size_t>(rank, 1));
        }
        f.max = n > 0 ? max : kNone;
        f.percentOver = pixels ? 100.0 * double(over) / double(pixels) : kNone;
        return f;
    }

    // The rank-th smallest (1-based) of non-negative finite floats: a
    // histogram of their top 16 bits (the order of such floats is the order
    // of their bits) finds the bin, and only that bin's values are selected
    // among. The same value std::nth_element gives, in two passes instead of
    // a partition of the whole vector.
    float select(std::size_t rank) {
        histogram.assign(std::size_t(1) << 15, 0);  // the sign bit is clear
        const auto first = errors.begin(), last = first + std::ptrdiff_t(kept);
        for (auto v = first; v != last; ++v) ++histogram[std::bit_cast<std::uint32_t>(*v) >> 16];
        std::size_t below = 0, bin = 0;
        while (below + histogram[bin] < rank) below += histogram[bin++];
        auto end = std::remove_if(
            first, last, [bin](float v) { return (std::bit_cast<std::uint32_t>(v) >> 16) != bin; });
        auto nth = first + std::ptrdiff_t(rank - below - 1);
        std::nth_element(first, nth, end);
        return *nth;
    }
};

template <int C>
SweepErrors sweepErrors(const Frame& ref, const Frame& test, double threshold,
                        const RegionRule& rule, SweepScratch& scratch) {
    const bool ids = ref.hasIds() && test.hasIds() && !ref.rgba.empty();
    const int w = ref.width, h = ref.height;
    Accumulator all(scratch.all, scratch.histogram, ref.rgba.size());
    Accumulator inner(scratch.interior, scratch.histogram, ids ? ref.rgba.size() : 0);

    // The interior is compare's (compare/regions.h), drawn a chunk of rows
    // at a time into memory the scratch keeps.
    const int band = parallel::kChunkRows;
    if (ids) scratch.regions.resize(std::size_t(band) * w);
    for (int y = 0; y < h; ++y) {
        const glm::vec4* r = ref.rgba.data() + ref.index(0, y);
        const glm::vec4* s = test.rgba.data() + test.index(0, y);
        RowSums a = all.row(), b = inner.row();
        if (!ids) {
            for (int x = 0; x < w; ++x) a.add<C>(PixelTerms::of<C>(r[x], s[x]), threshold);
            all.add(a);
            continue;
        }
        if (y % band == 0)
            classifyRows(ref, test, rule, y, std::min(h, y + band), scratch.regions.data(),
                         scratch.regionRows);
        const Region* region = scratch.regions.data() + std::size_t(y % band) * w;
        for (int x = 0; x < w; ++x) {
            const PixelTerms t = PixelTerms::of<C>(r[x], s[x]);
            a.add<C>(t, threshold);
            if (region[x] == Region::Interior) b.add<C>(t, threshold);
        }
        all.add(a);
        inner.add(b);
    }
    return {all.figures(C), inner.figures(C)};
}

}  // namespace

SweepErrors sweepErrors(const Frame& ref, const Frame& test, double threshold, int channels,
                        SweepScratch* scratch, const RegionRule& rule) {
    if (ref.width != test.width || ref.height != test.height)
        throw Error(ExitCode::SizeMismatch,
                    "compare: image sizes differ: reference " + std::to_string(ref.width) + "x" +
                        std::to_string(ref.height) + ", test " + std::to_string(test.width) + "x" +
                        std::to_string(test.height));
    if (channels != 3 && channels != 4)
        throw Error(ExitCode::Usage, "compare: channels must be 3 or 4");
    checkRule(rule);
    SweepScratch local;
    SweepScratch& s = scratch ? *scratch : local;
    return channels == 3 ? sweepErrors<3>(ref, test, threshold, rule, s)
                         : sweepErrors<4>(ref, test, threshold, rule, s);
}

LogLogFit fitLogLog(const std::vector<glm::dvec2>& points) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (const glm::dvec2& p : points)
        if (p.x > 0 && p.y > 0 && std::isfinite(p.x) && std::isfinite(p.y)) {
            const double x = std::log10(p.x), y = std::log10(p.y);
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            ++n;
        }
    LogLogFit f;
    f.points = n;
    const double d = n * sxx - sx * sx;
    if (n < 2 || !(std::abs(d) > 1e-12)) {
        f.slope = f.intercept = std::numeric_limits<double>::quiet_NaN();
        return f;
    }
    f.slope = (n * sxy - sx * sy) / d;
    f.intercept = (sy - f.slope * sx) / n;
    return f;
}

}  // namespace shadediff::compare
