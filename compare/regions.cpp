#include "compare/regions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "src/util/error.h"
#include "src/util/parallel.h"

namespace shadediff::compare {

const char* toString(Region r) {
    switch (r) {
        case Region::Coverage:
            return "coverage";
        case Region::Silhouette:
            return "silhouette";
        case Region::Interior:
            return "interior";
        case Region::Background:
            return "background";
        case Region::PrimitiveEdge:
            return "primitive_edge";
    }
    return "?";
}

const char* regionWords(Region r) {
    return r == Region::PrimitiveEdge ? "primitive-edge" : toString(r);
}

void checkRule(const RegionRule& rule) {
    if (!(rule.silhouetteDepth >= 0.0 && rule.silhouetteDepth < 1.0))
        throw Error(ExitCode::Usage,
                    "compare: the silhouette depth jump must be in [0, 1) (a fraction of the "
                    "larger depth), got " +
                        std::to_string(rule.silhouetteDepth));
}

std::string describeRule(const RegionRule& rule, bool depth) {
    std::string s = "surface: object boundaries";
    if (depth) {
        char buf[64];
        std::snprintf(buf, sizeof buf, " and depth jumps over %g%% of the larger depth",
                      rule.silhouetteDepth * 100.0);
        s += buf;
    } else {
        s += " only (no depth in both frames)";
    }
    s += " between 4-neighbours, in a 3x3 neighbourhood";
    if (rule.twin)
        s += "; twin: centres on different primitives, or under a transparent surface, are "
             "primitive-edge";
    return s;
}

bool regionsUseDepth(const Frame& ref, const Frame& test) {
    return ref.depth.size() == ref.pixelCount() && test.depth.size() == test.pixelCount() &&
           ref.pixelCount() > 0;
}

namespace {

// The links of one row of one frame, OR-ed into `out`:
// horizontal: out[x] |= break(x-1, x) | break(x, x+1);
// vertical (rows y and y+1): out[x] |= break((x, y), (x, y + 1)).
struct BreakTest {
    const std::uint32_t* id;
    const float* depth;  // nullptr: ids only
    float jump;

    bool operator()(std::size_t i, std::size_t j) const {
        if (id[i] != id[j]) return true;
        if (!depth || id[i] == kNoHit) return false;
        const float a = depth[i], b = depth[j];
        return std::abs(a - b) > jump * std::max(a, b);
    }
};

void horizontalBreaks(const BreakTest& t, std::size_t row, int w, std::uint8_t* out) {
    for (int x = 0; x + 1 < w; ++x) {
        const std::uint8_t b = t(row + x, row + x + 1);
        out[x] |= b;
        out[x + 1] |= b;
    }
}

void verticalBreaks(const BreakTest& t, std::size_t row, int w, std::uint8_t* out) {
    for (int x = 0; x < w; ++x) out[x] |= std::uint8_t(t(row + x, row + w + x));
}

}  // namespace

void classifyRows(const Frame& ref, const Frame& test, const RegionRule& rule, int y0, int y1,
                  Region* out, std::vector<std::uint8_t>& scratch,
                  const std::vector<bool>& transparent) {
    const int w = ref.width, h = ref.height;
    if (y0 >= y1 || w <= 0) return;
    const bool depth = regionsUseDepth(ref, test);
    const float jump = float(rule.silhouetteDepth);
    const BreakTest tests[2] = {
        {ref.objectId.data(), depth ? ref.depth.data() : nullptr, jump},
        {test.objectId.data(), depth ? test.depth.data() : nullptr, jump},
    };
    // Rows a = max(0, y0 - 1) .. b = min(h - 1, y1): per row the horizontal
    // breaks touching each pixel, and per pair (y, y + 1) the vertical ones.
    const int a = std::max(0, y0 - 1), b = std::min(h - 1, y1);
    const int rows = b - a + 1;
    scratch.assign(std::size_t(2 * rows) * w, 0);
    std::uint8_t* hor = scratch.data();
    std::uint8_t* ver = hor + std::size_t(rows) * w;
    for (int y = a; y <= b; ++y) {
        const std::size_t row = std::size_t(y) * w;
        for (const BreakTest& t : tests) {
            horizontalBreaks(t, row, w, hor + std::size_t(y - a) * w);
            if (y + 1 < h && y < y1) verticalBreaks(t, row, w, ver + std::size_t(y - a) * w);
        }
    }
    const bool prims = rule.twin && ref.primitiveId.size() == ref.pixelCount() &&
                       test.primitiveId.size() == test.pixelCount();
    for (int y = y0; y < y1; ++y) {
        const std::size_t row = std::size_t(y) * w;
        const std::uint8_t* hUp = hor + std::size_t(std::max(a, y - 1) - a) * w;
        const std::uint8_t* hMid = hor + std::size_t(y - a) * w;
        const std::uint8_t* hDown = hor + std::size_t(std::min(b, y + 1) - a) * w;
        // Vertical links (y-1, y) and (y, y+1); the first exists for y > 0,
        // the second for y < h - 1 (its slot is zero otherwise).
        const std::uint8_t* vUp = y > 0 ? ver + std::size_t(y - 1 - a) * w : nullptr;
        const std::uint8_t* vDown = ver + std::size_t(y - a) * w;
        Region* o = out + std::size_t(y - y0) * w;
        for (int x = 0; x < w; ++x) {
            const std::size_t i = row + x;
            const std::uint32_t r = ref.objectId[i];
            // The two frames see one surface at the pixel: the same object,
            // and (both hit) depths within the jump: the break test across frames.
            if (r != test.objectId[i] || (depth && r != kNoHit &&
                                          std::abs(ref.depth[i] - test.depth[i]) >
                                              jump * std::max(ref.depth[i], test.depth[i]))) {
                o[x] = Region::Coverage;
                continue;
            }
            const int xl = std::max(0, x - 1), xr = std::min(w - 1, x + 1);
            bool broken = hUp[x] | hMid[x] | hDown[x];
            for (int xx = xl; xx <= xr && !broken; ++xx) broken = vDown[xx] | (vUp ? vUp[xx] : 0);
            if (broken)
                o[x] = Region::Silhouette;
            else if (r == kNoHit)
                o[x] = Region::Background;
            else if (prims && (ref.primitiveId[i] != test.primitiveId[i] ||
                               (r < transparent.size() && transparent[r])))
                o[x] = Region::PrimitiveEdge;
            else
                o[x] = Region::Interior;
        }
    }
}

std::vector<Region> classifyRegions(const Frame& ref, const Frame& test, const RegionRule& rule,
                                    int threads, const std::vector<bool>& transparent) {
    if (!ref.hasIds() || !test.hasIds() || ref.width != test.width || ref.height != test.height)
        return {};
    std::vector<Region> out(ref.pixelCount());
    const int chunks = parallel::chunkCount(ref.height);
    const int workers = parallel::workerCount(threads, chunks);
    std::vector<std::vector<std::uint8_t>> scratch(workers);
    parallel::forEachChunk(chunks, workers, [&](int chunk, int worker) {
        const int y0 = chunk * parallel::kChunkRows;
        const int y1 = std::min(ref.height, y0 + parallel::kChunkRows);
        classifyRows(ref, test, rule, y0, y1, out.data() + std::size_t(y0) * ref.width,
                     scratch[worker], transparent);
    });
    return out;
}

}  // namespace shadediff::compare
