// The regions of compare/regions.h written plainly, pixel by pixel, from the
// words of their definition: what the row-buffered classifier (and every
// consumer of it) must reproduce. Tests only.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "compare/regions.h"
#include "src/image/frame.h"

namespace shadediff::testing_support {

// Two 4-neighbours i, j of one frame lie on one surface: same object, and
// (both hit, depth in both frames) depths within `jump` of the larger.
inline bool oneSurface(const Frame& f, std::size_t i, std::size_t j, bool depth, double jump) {
    if (f.objectId[i] != f.objectId[j]) return false;
    if (f.objectId[i] == kNoHit || !depth) return true;
    const float a = f.depth[i], b = f.depth[j];
    return !(std::abs(a - b) > float(jump) * std::max(a, b));
}

inline compare::Region plainRegion(const Frame& ref, const Frame& test,
                                   const compare::RegionRule& rule, int x, int y,
                                   const std::vector<bool>& transparent = {}) {
    using compare::Region;
    const std::size_t i = ref.index(x, y);
    const bool depth = !ref.depth.empty() && !test.depth.empty();
    if (ref.objectId[i] != test.objectId[i]) return Region::Coverage;
    if (ref.objectId[i] != kNoHit && depth &&
        std::abs(ref.depth[i] - test.depth[i]) >
            float(rule.silhouetteDepth) * std::max(ref.depth[i], test.depth[i]))
        return Region::Coverage;
    // Every link between 4-neighbours inside the 3x3 window (and the frame).
    for (int yy = std::max(0, y - 1); yy <= std::min(ref.height - 1, y + 1); ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(ref.width - 1, x + 1); ++xx) {
            const std::size_t a = ref.index(xx, yy);
            if (xx + 1 <= std::min(ref.width - 1, x + 1)) {
                const std::size_t b = ref.index(xx + 1, yy);
                for (const Frame* f : {&ref, &test})
                    if (!oneSurface(*f, a, b, depth, rule.silhouetteDepth))
                        return Region::Silhouette;
            }
            if (yy + 1 <= std::min(ref.height - 1, y + 1)) {
                const std::size_t b = ref.index(xx, yy + 1);
                for (const Frame* f : {&ref, &test})
                    if (!oneSurface(*f, a, b, depth, rule.silhouetteDepth))
                        return Region::Silhouette;
            }
        }
    if (ref.objectId[i] == kNoHit) return Region::Background;
    const std::uint32_t id = ref.objectId[i];
    const bool seeThrough = id < transparent.size() && transparent[id];
    if (rule.twin && (ref.primitiveId[i] != test.primitiveId[i] || seeThrough))
        return Region::PrimitiveEdge;
    return Region::Interior;
}

}  // namespace shadediff::testing_support
