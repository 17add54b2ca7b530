#include "compare/coverage.h"

#include <cstdio>
#include <map>

namespace shadediff::compare {

std::vector<CoverageGap> coverageGaps(const Frame& ref, const Frame& test,
                                      const std::vector<std::string>& objectNames,
                                      double minFraction) {
    std::vector<CoverageGap> gaps;
    if (!ref.hasIds() || !test.hasIds() || ref.width != test.width || ref.height != test.height)
        return gaps;
    // Pixels per object id in each frame (ids are sparse in a golden read
    // from a file: a map, not a vector sized by the largest id).
    std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>> counts;
    const std::size_t n = ref.pixelCount();
    for (std::size_t i = 0; i < n; ++i) {
        if (ref.objectId[i] != kNoHit) ++counts[ref.objectId[i]].first;
        if (test.objectId[i] != kNoHit) ++counts[test.objectId[i]].second;
    }
    const double least = minFraction * double(n);
    for (const auto& [id, c] : counts) {
        const auto [inRef, inTest] = c;
        const bool missed = (inRef == 0 && double(inTest) >= least && inTest > 0) ||
                            (inTest == 0 && double(inRef) >= least && inRef > 0);
        if (!missed) continue;
        CoverageGap g;
        g.objectId = id;
        if (id < objectNames.size()) g.name = objectNames[id];
        g.referencePixels = inRef;
        g.testPixels = inTest;
        g.pixels = n;
        gaps.push_back(std::move(g));
    }
    return gaps;
}

std::string describeGap(const CoverageGap& gap, const std::string& referenceLabel,
                        const std::string& testLabel) {
    const bool inTest = gap.testPixels > 0;
    const std::uint64_t drawn = inTest ? gap.testPixels : gap.referencePixels;
    char share[32];
    std::snprintf(share, sizeof share, "%.3g%%", 100.0 * double(drawn) / double(gap.pixels));
    const std::string object =
        gap.name.empty() ? "object " + std::to_string(gap.objectId) : "object \"" + gap.name + "\"";
    return object + " covers " + std::to_string(drawn) + " of " + std::to_string(gap.pixels) +
           " pixels (" + share + ") in " + (inTest ? testLabel : referenceLabel) + " and none in " +
           (inTest ? referenceLabel : testLabel);
}

}  // namespace shadediff::compare
