// shadediff::compare — coverage gaps: an object that one frame draws and the
// other misses entirely. The regions (compare/regions.h) set the pixels
// where the two frames see different things apart as coverage, out of the
// interior that the gates of run and suite read; so a reference that draws
// nothing (a ray tracer that misses a model the rasterizer draws, or the
// reverse) leaves an interior of background pixels that agree, and would
// pass. The gates read this as well: such an object fails the gate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/image/frame.h"

namespace shadediff::compare {

// An object counts as drawn by one frame and missed by the other when it
// covers at least this fraction of the pixels in the one and none in the
// other (1%: small enough for a model seen from afar, large enough that a
// sliver lost to a tie-break at a silhouette is not an object missed).
inline constexpr double kCoverageGapFraction = 0.01;

struct CoverageGap {
    std::uint32_t objectId = kNoHit;                    // index into the scene's objects
    std::string name;                                   // objectNames[objectId], else empty
    std::uint64_t referencePixels = 0, testPixels = 0;  // pixels whose object id is it
    std::uint64_t pixels = 0;                           // pixels of the frame
};

// Every object (ascending id) that covers at least `minFraction` of the
// pixels in one of the frames and no pixel in the other. Empty when either
// frame has no object ids (nothing can be said then), or the sizes differ.
std::vector<CoverageGap> coverageGaps(const Frame& ref, const Frame& test,
                                      const std::vector<std::string>& objectNames = {},
                                      double minFraction = kCoverageGapFraction);

// "object "bunny" covers 196 of 9216 pixels (2.1%) in TEST and none in REF",
// with the frames' labels; an unnamed object is "object 3".
std::string describeGap(const CoverageGap& gap, const std::string& referenceLabel,
                        const std::string& testLabel);

}  // namespace shadediff::compare
