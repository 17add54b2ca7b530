#include "report/compare_text.h"
#include "report/appendf.h"

#include <cstdio>

#include "compare/perceptual.h"

namespace shadediff::report {
namespace {

using pipeline::FlipOutcome;

const char* kChannels[4] = {"R", "G", "B", "A"};

void printValues(std::string& out, const glm::vec4& v, int channels) {
    for (int c = 0; c < channels; ++c) appendf(out, "%s%.6g", c ? ", " : "", v[c]);
}

void printSet(std::string& out, const char* name, const compare::SetStats& s) {
    appendf(out, "  %-14s %9llu px", name, static_cast<unsigned long long>(s.pixels));
    if (s.finite == 0)
        appendf(out, "  %s\n", s.pixels ? "no finite pixels" : "no pixels");
    else
        appendf(out, "  mean %.6g  RMS %.6g  max %.6g  over fail %llu\n", s.meanError, s.rmsError,
                s.maxError, static_cast<unsigned long long>(s.overFail));
}

void appendResult(std::string& out, const compare::CompareResult& r) {
    appendf(out, "compare %s %s: %dx%d, channels", r.referenceLabel.c_str(), r.testLabel.c_str(),
            r.width, r.height);
    for (int c = 0; c < 4; ++c)
        if (r.channelMask & (1u << c)) appendf(out, " %s", kChannels[c]);
    if (r.maskedOut > 0)
        appendf(out, ", %llu pixels outside the mask",
                static_cast<unsigned long long>(r.maskedOut));
    appendf(out, "\n");
    appendf(out, "  mean error  %.6g\n", r.meanError);
    appendf(out, "  RMS error   %.6g\n", r.rmsError);
    if (std::isfinite(r.psnr))
        appendf(out, "  PSNR        %.6g dB (peak %.6g)\n", r.psnr, r.peak);
    else
        appendf(out, "  PSNR        inf\n");
    appendf(out, "  max error   %.6g", r.max.value);
    if (r.max.value > 0) {
        appendf(out, " at (%d, %d) %s: ", r.max.x, r.max.y, kChannels[r.max.channel]);
        printValues(out, r.max.reference, r.channels);
        appendf(out, " vs ");
        printValues(out, r.max.test, r.channels);
    }
    appendf(out, "\n");
    appendf(out, "  luminance   mean |dY| %.6g, mean dY %+.6g, max |dY| %.6g at (%d, %d)\n",
            r.meanLuminanceError, r.meanSignedLuminanceError, r.maxLuminanceError, r.maxLuminanceX,
            r.maxLuminanceY);
    const compare::Percentiles& p = r.pixelErrorPercentiles;
    appendf(out, "  pixel error p50 %.6g  p95 %.6g  p99 %.6g  p99.9 %.6g\n", p.p50, p.p95, p.p99,
            p.p999);
    appendf(out, "  %llu pixels (%.3g%%) over warn %g\n",
            static_cast<unsigned long long>(r.overWarn.count), r.overWarn.percent,
            r.overWarn.threshold);
    appendf(out, "  %llu pixels (%.3g%%) over fail %g\n",
            static_cast<unsigned long long>(r.overFail.count), r.overFail.percent,
            r.overFail.threshold);
    if (r.nonFinite.either > 0)
        appendf(out,
                "  non-finite  %llu pixels excluded (reference %llu, test %llu, mismatched %llu)\n",
                static_cast<unsigned long long>(r.nonFinite.either),
                static_cast<unsigned long long>(r.nonFinite.reference),
                static_cast<unsigned long long>(r.nonFinite.test),
                static_cast<unsigned long long>(r.nonFinite.mismatched));
    if (r.hasIds) {
        appendf(out, "  regions by %s\n",
                compare::describeRule(r.regionRule, r.regionsUseDepth).c_str());
        for (int k = 0; k < compare::kRegionCount; ++k)
            if (compare::Region(k) != compare::Region::PrimitiveEdge || r.regionRule.twin)
                printSet(out, compare::regionWords(compare::Region(k)), r.regions[k]);
    }
    appendf(out, "  causes     ");
    for (int k = 0; k < compare::kCauseCount; ++k)
        appendf(out, " %s %llu%s", compare::toString(compare::Cause(k)),
                static_cast<unsigned long long>(r.causes[k]),
                k + 1 < compare::kCauseCount ? "," : "\n");
}

void appendFlip(std::string& out, const FlipOutcome& o) {
    const compare::FlipResult& f = o.result;
    const compare::FlipStats& s = f.stats;
    appendf(out, "  FLIP        %s, %.4g pixels per degree", f.hdr ? "HDR" : "LDR", f.ppd);
    if (f.hdr)
        appendf(out, ", %s, exposures %.4f to %.4f in %d%s", compare::toString(f.toneMapper),
                f.startExposure, f.stopExposure, f.exposures,
                f.medianOfPositive ? " (stop from the median of the lit pixels)" : "");
    appendf(out, "\n");
    if (s.pixels == 0) {
        appendf(out, "              no pixels\n");
        return;
    }
    appendf(out, "              mean %.6f  weighted median %.6f  weighted quartiles %.6f, %.6f\n",
            s.mean, s.weightedMedian, s.weightedQuartile1, s.weightedQuartile3);
    appendf(out, "              min %.6f  max %.6f\n", s.min, s.max);
    if (o.verdict.percentileValue == o.verdict.percentileValue)
        appendf(out, "              weighted percentile value %.6f\n", o.verdict.percentileValue);
    if (o.hasRegions) {
        appendf(out, "  FLIP by region\n");
        for (int k = 0; k < compare::kRegionCount; ++k) {
            const compare::FlipRegionStats& r = o.regions[std::size_t(k)];
            appendf(out, "  %-14s %9llu px", compare::regionWords(compare::Region(k)),
                    static_cast<unsigned long long>(r.pixels));
            if (r.pixels)
                appendf(out, "  mean %.6f  max %.6f\n", r.mean, r.max);
            else
                appendf(out, "  no pixels\n");
        }
    }
    if (o.verdict.failed) appendf(out, "  FLIP fails its rule\n");
}

}  // namespace

std::string comparisonText(const compare::CompareResult& result) {
    std::string out;
    appendResult(out, result);
    return out;
}

std::string flipText(const FlipOutcome& flip) {
    std::string out;
    appendFlip(out, flip);
    return out;
}

pipeline::CompareObserver compareTextObserver(std::function<void(const std::string&)> print,
                                              bool toStdout) {
    pipeline::CompareObserver observer;
    observer.compared = [print](const compare::CompareResult& r, const pipeline::FlipOutcome* flip,
                                const compare::PerceptualResult* perceptual) {
        std::string text = comparisonText(r);
        if (flip) text += flipText(*flip);
        if (perceptual)
            appendf(text, "  %llu pixels (%.3g%%) failed the perceptual test\n",
                    static_cast<unsigned long long>(perceptual->failures), perceptual->percent);
        print(text);
    };
    observer.wrote = [print](const pipeline::ComparisonWrite& w) {
        print("wrote " + w.path + w.note + "\n");
    };
    observer.judged = [print](compare::Verdict v) {
        print(v == compare::Verdict::Pass   ? "PASS\n"
              : v == compare::Verdict::Warn ? "WARN\n"
                                            : "FAIL\n");
    };
    observer.wroteJson = [print, toStdout](const std::string& path) {
        if (toStdout) print("wrote " + path + "\n");
    };
    return observer;
}

}  // namespace shadediff::report
