// compare/coverage.h: an object one frame draws and the other misses, which
// the gates of run and suite fail on (issue 36: a reference that drew
// nothing where the rasterizer drew a model passed run's interior gate).
#include <gtest/gtest.h>

#include "compare/coverage.h"

namespace {

using shadediff::Frame;
using shadediff::kNoHit;
using shadediff::compare::CoverageGap;
using shadediff::compare::coverageGaps;
using shadediff::compare::describeGap;

// A 10x10 frame with object `id` on the first `pixels` pixels.
Frame frameWith(std::uint32_t id, int pixels) {
    Frame f(10, 10);
    f.allocateAovs();
    for (int i = 0; i < pixels; ++i) {
        f.objectId[std::size_t(i)] = id;
        f.primitiveId[std::size_t(i)] = 0;
    }
    return f;
}

TEST(CoverageGaps, AnObjectDrawnInOneFrameAndMissedInTheOtherIsAGap) {
    const Frame empty = frameWith(kNoHit, 0), drawn = frameWith(2, 3);
    const std::vector<CoverageGap> gaps = coverageGaps(empty, drawn, {"a", "b", "bunny"});
    ASSERT_EQ(gaps.size(), 1u);
    EXPECT_EQ(gaps[0].objectId, 2u);
    EXPECT_EQ(gaps[0].referencePixels, 0u);
    EXPECT_EQ(gaps[0].testPixels, 3u);
    EXPECT_EQ(describeGap(gaps[0], "reference.exr", "raster-phong.exr"),
              "object \"bunny\" covers 3 of 100 pixels (3%) in raster-phong.exr and none in "
              "reference.exr");
    // The reverse: the reference draws it, the test misses it.
    const std::vector<CoverageGap> reverse = coverageGaps(drawn, empty);
    ASSERT_EQ(reverse.size(), 1u);
    EXPECT_EQ(describeGap(reverse[0], "R", "T"),
              "object 2 covers 3 of 100 pixels (3%) in R and none in T");
}

TEST(CoverageGaps, UnderOnePercentOrDrawnByBothIsNoGap) {
    // 1% of 100 pixels is 1 pixel: at the bound it is a gap, under none is.
    EXPECT_EQ(coverageGaps(frameWith(kNoHit, 0), frameWith(0, 1)).size(), 1u);
    EXPECT_TRUE(coverageGaps(frameWith(kNoHit, 0), frameWith(0, 1), {}, 0.02).empty());
    // Drawn by both, however differently: the regions' coverage, not a gap.
    EXPECT_TRUE(coverageGaps(frameWith(0, 1), frameWith(0, 90)).empty());
    // Without ids nothing can be said.
    Frame plain(10, 10);
    EXPECT_TRUE(coverageGaps(plain, frameWith(0, 50)).empty());
}

}  // namespace
