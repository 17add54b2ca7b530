#include "compare/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "compare/compare.h"
#include "src/error.h"

namespace shadediff::compare {
namespace {

// True when (x, y) and its 8 neighbours (inside the frame) hit the same
// object in both frames.
bool interior(const Frame& ref, const Frame& test, int x, int y) {
    const std::uint32_t o = ref.objectId[ref.index(x, y)];
    if (o == kNoHit) return false;
    const int x0 = std::max(0, x - 1), x1 = std::min(ref.width - 1, x + 1);
    const int y0 = std::max(0, y - 1), y1 = std::min(ref.height - 1, y + 1);
    for (int yy = y0; yy <= y1; ++yy)
        for (int xx = x0; xx <= x1; ++xx) {
            const std::size_t i = ref.index(xx, yy);
            if (ref.objectId[i] != o || test.objectId[i] != o) return false;
        }
    return true;
}

struct Accumulator {
    std::uint64_t pixels = 0, over = 0, nonFinite = 0;
    double sumSquared = 0, sumAbs = 0, max = 0;
    std::vector<float> errors;  // pixel errors of finite pixels, for the percentile

    void add(const PixelDifference& d, double threshold, int channels) {
        ++pixels;
        if (!d.finite) {
            ++nonFinite;
            ++over;
            return;
        }
        for (int c = 0; c < channels; ++c) sumAbs += d.absolute[c];
        sumSquared += double(d.squaredError) * channels;
        max = std::max(max, double(d.pixelError));
        if (d.pixelError > threshold) ++over;
        errors.push_back(d.pixelError);
    }

    ErrorFigures figures(int channels) {
        ErrorFigures f;
        f.pixels = pixels;
        f.nonFinite = nonFinite;
        const double n = double(errors.size()) * channels;
        if (n > 0) {
            f.rmse = std::sqrt(sumSquared / n);
            f.meanAbs = sumAbs / n;
            // Nearest rank: the ceil(0.99 n)-th smallest.
            const std::size_t rank = std::size_t(std::ceil(0.99 * double(errors.size())));
            auto nth = errors.begin() + std::ptrdiff_t(std::max<std::size_t>(rank, 1) - 1);
            std::nth_element(errors.begin(), nth, errors.end());
            f.p99 = *nth;
        }
        f.max = max;
        f.percentOver = pixels ? 100.0 * double(over) / double(pixels) : 0.0;
        return f;
    }
};

}  // namespace

SweepErrors sweepErrors(const Frame& ref, const Frame& test, double threshold, int channels) {
    if (ref.width != test.width || ref.height != test.height)
        throw Error(ExitCode::SizeMismatch,
                    "compare: image sizes differ: reference " + std::to_string(ref.width) + "x" +
                        std::to_string(ref.height) + ", test " + std::to_string(test.width) + "x" +
                        std::to_string(test.height));
    if (channels != 3 && channels != 4)
        throw Error(ExitCode::Usage, "compare: channels must be 3 or 4");
    const bool ids = ref.objectId.size() == ref.rgba.size() &&
                     test.objectId.size() == test.rgba.size() && !ref.rgba.empty();
    Accumulator all, inner;
    all.errors.reserve(ref.rgba.size());
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            const std::size_t i = ref.index(x, y);
            const PixelDifference d = pixelDifference(ref.rgba[i], test.rgba[i], channels);
            all.add(d, threshold, channels);
            if (ids && interior(ref, test, x, y)) inner.add(d, threshold, channels);
        }
    return {all.figures(channels), inner.figures(channels)};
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
