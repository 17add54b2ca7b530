// What the regions (compare/regions.h) cost inside compareFrames: a 4096x4096
// pair with object and primitive ids and depth — spheres on a 64-pixel grid,
// one object each, primitives 4x4 pixels (the triangle-adjacency edge band
// would cover most of them), the test's silhouettes one pixel wider and its
// shading slightly off — compared with its ids (regions, per-object sets,
// attribution by region) and again with the ids dropped (the same figures
// without regions), alternating, in the same run.
//
// Usage: regions_bench [ROUNDS]   (default 7; the median of each is reported)
// Prints a table and, as its last line, one JSON object.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "compare/compare.h"
#include "src/util/clock.h"

namespace {

using shadediff::Clock;
using shadediff::secondsSince;

using shadediff::Frame;
constexpr int kSize = 4096;

void makePair(Frame& a, Frame& b) {
    a = Frame(kSize, kSize);
    b = Frame(kSize, kSize);
    a.allocateAovs();
    b.allocateAovs();
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const std::size_t i = a.index(x, y);
            const float dx = float(x % 64) - 31.5f, dy = float(y % 64) - 31.5f;
            const float r2 = dx * dx + dy * dy;
            for (int f = 0; f < 2; ++f) {
                Frame& fr = f ? b : a;
                const float radius = f ? 29.0f : 28.0f;
                if (r2 >= radius * radius) {
                    fr.rgba[i] = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
                    continue;
                }
                fr.objectId[i] = std::uint32_t((y / 64) * 64 + x / 64);
                fr.primitiveId[i] = std::uint32_t((x % 64) / 4 + 16 * ((y % 64) / 4));
                fr.depth[i] = 10.0f - 0.05f * std::sqrt(radius * radius - r2);
                const float s = 0.5f + 0.4f * std::sqrt(1.0f - r2 / (radius * radius));
                fr.rgba[i] =
                    glm::vec4(s + (f ? 0.003f * std::sin(0.1f * float(x)) : 0.0f), s, s, 1.0f);
            }
        }
}

double seconds(const Frame& a, const Frame& b, const shadediff::compare::CompareOptions& o,
               std::uint64_t& interior) {
    const auto start = std::chrono::steady_clock::now();
    const shadediff::compare::CompareResult r = shadediff::compare::compareFrames(a, b, o);
    interior = r.regions[int(shadediff::compare::Region::Interior)].pixels;
    return secondsSince(start);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
    Frame a, b;
    makePair(a, b);
    Frame a0 = a, b0 = b;  // the same pixels without ids: no regions drawn
    for (Frame* f : {&a0, &b0}) {
        f->objectId.clear();
        f->primitiveId.clear();
        f->depth.clear();
    }
    shadediff::compare::CompareOptions o;
    o.channels = 3;
    o.warnThreshold = o.failThreshold = 0.01;
    std::vector<double> with, without;
    std::uint64_t interior = 0, none = 0;
    for (int k = 0; k < rounds; ++k) {
        with.push_back(seconds(a, b, o, interior));
        without.push_back(seconds(a0, b0, o, none));
    }
    const double w = median(with), n = median(without);
    std::printf("compareFrames, 4096x4096, %d rounds, all cores (median s)\n", rounds);
    std::printf("  with ids (regions by surface)  %.4f   interior %llu px\n", w,
                static_cast<unsigned long long>(interior));
    std::printf("  without ids (no regions)       %.4f\n", n);
    std::printf("  regions cost                   %.2fx\n", w / n);
    std::printf(
        "{\"bench\": \"regions\", \"with_ids_s\": %.5f, \"without_ids_s\": %.5f, "
        "\"ratio\": %.4f, \"interior_pixels\": %llu}\n",
        w, n, w / n, static_cast<unsigned long long>(interior));
    return 0;
}
