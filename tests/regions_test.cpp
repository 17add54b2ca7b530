// The regions (compare/regions.h): scenes with known answers — an object
// that occludes itself, a grazing surface, a twin whose pixel centres fall on
// shared triangle edges, a set with no pixels — and the row-buffered
// classifier against its plain definition on random frames.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "compare/compare.h"
#include "compare/json.h"
#include "compare/regions.h"
#include "src/image/frame.h"
#include "src/util/error.h"
#include "tests/regions_plain.h"

namespace {

using namespace shadediff;
using compare::Region;
using compare::RegionRule;

// W x H frames, every pixel on object 0, primitive 0, depth 2, grey.
Frame covered(int w, int h) {
    Frame f(w, h);
    f.allocateAovs();
    for (std::size_t i = 0; i < f.pixelCount(); ++i) {
        f.objectId[i] = 0;
        f.primitiveId[i] = 0;
        f.depth[i] = 2.0f;
        f.rgba[i] = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    }
    return f;
}

std::size_t count(const std::vector<Region>& regions, Region r) {
    return std::size_t(std::count(regions.begin(), regions.end(), r));
}

// One object whose right part (columns 6..) lies at depth 3 behind its left
// part at depth 2 — a handle over a body — in both frames. A 50% jump: the
// two columns beside it are silhouette, whatever the ids say; with a rule
// that allows 60% the whole object is interior.
TEST(Regions, AnObjectOccludingItselfIsASilhouette) {
    Frame ref = covered(12, 5);
    for (int y = 0; y < 5; ++y)
        for (int x = 6; x < 12; ++x) ref.depth[ref.index(x, y)] = 3.0f;
    const Frame test = ref;
    const std::vector<Region> r = compare::classifyRegions(ref, test, {});
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 12; ++x)
            EXPECT_EQ(r[ref.index(x, y)], x == 5 || x == 6 ? Region::Silhouette : Region::Interior)
                << x << ", " << y;
    RegionRule loose;
    loose.silhouetteDepth = 0.6;
    EXPECT_EQ(count(compare::classifyRegions(ref, test, loose), Region::Interior), 60u);
    // Without depth in one frame the rule falls back to ids: all interior.
    Frame flat = test;
    flat.depth.clear();
    EXPECT_EQ(count(compare::classifyRegions(ref, flat, {}), Region::Interior), 60u);
    EXPECT_FALSE(compare::regionsUseDepth(ref, flat));
}

// A floor seen at a grazing angle: depth grows 1.5% a row, under the 2% rule,
// so it stays interior; at 2.5% a row it is silhouette everywhere (why the
// rule is a parameter). Depth in the test frame comes from the same surface.
TEST(Regions, AGrazingSurfaceUnderTheJumpStaysInterior) {
    Frame ref = covered(8, 10);
    Frame steep = ref;
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 8; ++x) {
            ref.depth[ref.index(x, y)] = 2.0f * std::pow(1.015f, float(y));
            steep.depth[ref.index(x, y)] = 2.0f * std::pow(1.025f, float(y));
        }
    EXPECT_EQ(count(compare::classifyRegions(ref, ref, {}), Region::Interior), 80u);
    EXPECT_EQ(count(compare::classifyRegions(steep, steep, {}), Region::Silhouette), 80u);
}

// Twins: the same mesh of two triangles split by the diagonal x == y, and
// the two renderers break the tie on the diagonal's pixel centres the other
// way. Only a twin rule names those pixels primitive-edge (decided at the
// pixel, not its neighbourhood), keeps them out of the interior the twin
// gate reads, and attributes their difference to geometry.
TEST(Regions, TwinTieBreaksOnSharedEdgesArePrimitiveEdges) {
    const int n = 10;
    Frame ref = covered(n, n), test = covered(n, n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const std::size_t i = ref.index(x, y);
            ref.primitiveId[i] = x >= y ? 0 : 1;
            test.primitiveId[i] = x > y ? 0 : 1;
            // Flat shading: one colour per triangle.
            ref.rgba[i] = ref.primitiveId[i] == 0 ? glm::vec4(0.8f) : glm::vec4(0.2f);
            test.rgba[i] = test.primitiveId[i] == 0 ? glm::vec4(0.8f) : glm::vec4(0.2f);
        }
    RegionRule twin;
    twin.twin = true;
    const std::vector<Region> r = compare::classifyRegions(ref, test, twin);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            EXPECT_EQ(r[ref.index(x, y)], x == y ? Region::PrimitiveEdge : Region::Interior);

    compare::CompareOptions o;
    o.channels = 3;
    o.regions = twin;
    const compare::CompareResult c = compare::compareFrames(ref, test, o);
    EXPECT_EQ(c.regions[int(Region::PrimitiveEdge)].pixels, std::uint64_t(n));
    EXPECT_EQ(c.regions[int(Region::PrimitiveEdge)].differing, std::uint64_t(n));
    EXPECT_EQ(c.regions[int(Region::Interior)].pixels, std::uint64_t(n * n - n));
    EXPECT_EQ(c.regions[int(Region::Interior)].maxError, 0.0);  // what the twin gate reads
    EXPECT_EQ(c.causes[int(compare::Cause::Geometry)], std::uint64_t(n));
    EXPECT_EQ(c.causes[int(compare::Cause::Interpolation)], 0u);

    // The same pair compared as two different meshes: the diagonal is interior shading.
    o.regions.twin = false;
    const compare::CompareResult d = compare::compareFrames(ref, test, o);
    EXPECT_EQ(d.regions[int(Region::Interior)].pixels, std::uint64_t(n * n));
    EXPECT_NEAR(d.regions[int(Region::Interior)].maxError, 0.6, 1e-6);
    EXPECT_EQ(d.causes[int(compare::Cause::Interpolation)], std::uint64_t(n));
}

// A 2x2 object in a 5x5 frame: every object pixel is within one pixel of
// the silhouette, so the interior is empty. Its figures are null in the
// JSON, never 0, and the pixel count says why.
TEST(Regions, AnEmptyRegionHasNoFiguresNotZero) {
    Frame ref(5, 5);
    ref.allocateAovs();
    for (int y = 1; y < 3; ++y)
        for (int x = 1; x < 3; ++x) {
            const std::size_t i = ref.index(x, y);
            ref.objectId[i] = ref.primitiveId[i] = 0;
            ref.depth[i] = 1.0f;
            ref.rgba[i] = glm::vec4(0.5f);
        }
    Frame test = ref;
    test.at(2, 2) = glm::vec4(0.9f);  // a shading difference, but on the silhouette
    compare::CompareOptions o;
    o.channels = 3;
    const compare::CompareResult c = compare::compareFrames(ref, test, o);
    EXPECT_EQ(c.regions[int(Region::Interior)].pixels, 0u);
    EXPECT_EQ(c.regions[int(Region::Silhouette)].pixels + c.regions[int(Region::Background)].pixels,
              25u);
    const nlohmann::ordered_json j = compare::toJson(c, {});
    EXPECT_EQ(j["regions"]["interior"]["pixels"], 0);
    EXPECT_TRUE(j["regions"]["interior"]["rms"].is_null());
    EXPECT_TRUE(j["regions"]["interior"]["mean"].is_null());
    EXPECT_TRUE(j["regions"]["interior"]["max"].is_null());
    EXPECT_FALSE(j["regions"]["silhouette"]["rms"].is_null());
    EXPECT_EQ(j["regions"]["rule"]["uses_depth"], true);
}

TEST(Regions, ABadRuleIsAUsageError) {
    const Frame f = covered(2, 2);
    compare::CompareOptions o;
    for (double bad : {-0.01, 1.0, double(NAN)}) {
        o.regions.silhouetteDepth = bad;
        try {
            compare::compareFrames(f, f, o);
            ADD_FAILURE() << bad;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::Usage);
            EXPECT_NE(std::string(e.what()).find("silhouette depth"), std::string::npos);
        }
    }
}

// The classifier (row buffers, chunks of 16 rows, threads) against the
// plain definition, on random frames of several sizes: blobs of objects,
// coverage differences, depth with jumps, random primitive ids; twin or not.
TEST(Regions, MatchTheirPlainDefinitionOnRandomFrames) {
    std::mt19937 rng(29);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (const auto& [w, h] : {std::pair{1, 1}, {1, 40}, {37, 1}, {33, 17}, {64, 50}, {97, 61}})
        for (bool twin : {false, true}) {
            Frame ref(w, h), test(w, h);
            ref.allocateAovs();
            test.allocateAovs();
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const std::size_t i = ref.index(x, y);
                    const int blob = (x / 6 + y / 5) % 4;  // 3: background
                    ref.objectId[i] = blob == 3 ? kNoHit : std::uint32_t(blob);
                    test.objectId[i] = unit(rng) < 0.02f ? kNoHit : ref.objectId[i];
                    for (Frame* f : {&ref, &test}) {
                        if (f->objectId[i] == kNoHit) continue;
                        f->primitiveId[i] = std::uint32_t(x / 3 + (unit(rng) < 0.05f));
                        f->depth[i] = (1.0f + 0.01f * float(y) + 0.3f * float((x / 11) % 2)) *
                                      (unit(rng) < 0.03f ? 1.03f : 1.0f);
                    }
                }
            RegionRule rule;
            rule.twin = twin;
            const std::vector<bool> transparent = {false, true};  // object 1 is transparent
            for (int threads : {1, 2}) {
                const std::vector<Region> fast =
                    compare::classifyRegions(ref, test, rule, threads, transparent);
                ASSERT_EQ(fast.size(), ref.pixelCount());
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                        ASSERT_EQ(fast[ref.index(x, y)],
                                  testing_support::plainRegion(ref, test, rule, x, y, transparent))
                            << w << "x" << h << " twin " << twin << " at " << x << ", " << y;
            }
            // compareFrames counts the same regions.
            compare::CompareOptions o;
            o.regions = rule;
            o.transparentObjects = transparent;
            const compare::CompareResult c = compare::compareFrames(ref, test, o);
            const std::vector<Region> all =
                compare::classifyRegions(ref, test, rule, 0, transparent);
            for (int k = 0; k < compare::kRegionCount; ++k)
                EXPECT_EQ(c.regions[k].pixels, count(all, Region(k))) << k;
        }
}

}  // namespace
