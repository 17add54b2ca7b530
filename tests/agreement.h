// Raster against ray tracer (or any two frames with ids), pixel by pixel,
// away from edges: what tests/raster_test.cpp and tests/extremes_test.cpp
// bound.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "src/image/frame.h"

namespace shadediff::testing_support {

struct Agreement {
    std::size_t compared = 0;          // interior pixels (see agree)
    std::size_t coverageMismatch = 0;  // non-edge pixels whose object ids differ
    // |a - b| / max(1, |b|) over RGB of compared pixels: absolute for
    // displayable values, relative above 1, since float noise grows with
    // magnitude (the Cornell ceiling next to its lamp reaches ~80).
    double maxDiff = 0, p999 = 0;
    double maxDepthRel = 0;  // |a.depth / depthScale - b.depth| / b.depth
    double maxNormal = 0;    // |normal difference|
};

// Compares `a` against `b` on pixels whose 3x3 neighbourhood holds, in both
// frames, only the pixel's own id: (object, primitive) ids, or with
// `objectLevel` object ids only (for meshes of slivers, where every pixel sees
// another primitive but the shading is continuous across them). `a`'s depth
// is divided by `depthScale` before comparing.
inline Agreement agree(const Frame& a, const Frame& b, bool objectLevel = false,
                       double depthScale = 1) {
    Agreement r;
    std::vector<double> diffs;
    auto key = [objectLevel](const Frame& f, std::size_t i) {
        return (std::uint64_t(f.objectId[i]) << 32) | (objectLevel ? 0u : f.primitiveId[i]);
    };
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            const std::size_t i = a.index(x, y);
            bool edge = false;
            for (int dy = -1; dy <= 1 && !edge; ++dy)
                for (int dx = -1; dx <= 1 && !edge; ++dx) {
                    int nx = std::clamp(x + dx, 0, a.width - 1),
                        ny = std::clamp(y + dy, 0, a.height - 1);
                    const std::size_t j = a.index(nx, ny);
                    edge = key(a, j) != key(a, i) || key(b, j) != key(b, i);
                }
            if (edge) continue;
            if (a.objectId[i] != b.objectId[i]) ++r.coverageMismatch;
            if (key(a, i) != key(b, i) || a.objectId[i] == kNoHit) continue;
            ++r.compared;
            double d = 0;
            for (int c = 0; c < 3; ++c)
                d = std::max(d, double(std::abs(a.rgba[i][c] - b.rgba[i][c])) /
                                    std::max(1.0, double(std::abs(b.rgba[i][c]))));
            diffs.push_back(d);
            r.maxDepthRel =
                std::max(r.maxDepthRel, std::abs(double(a.depth[i]) / depthScale - b.depth[i]) /
                                            double(b.depth[i]));
            r.maxNormal = std::max(r.maxNormal, double(glm::length(a.normal[i] - b.normal[i])));
        }
    }
    if (!diffs.empty()) {
        std::sort(diffs.begin(), diffs.end());
        r.maxDiff = diffs.back();
        r.p999 = diffs[std::min(diffs.size() - 1, std::size_t(0.999 * double(diffs.size())))];
    }
    return r;
}

}  // namespace shadediff::testing_support
