// Tests of compare/: statistics with hand-computed answers, non-finite
// pixels, the pass rule, masks and attribution on a synthetic pair with known
// classes, the pictures (size, colours at known errors, scale bar), JSON
// against its schema.
#include "compare/compare.h"

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
// valijson's string handling trips GCC 12's -Wrestrict false positive
// (GCC bug 105329); src/load/scene_loader.cpp shows the same.
#pragma GCC diagnostic ignored "-Wrestrict"

#include "compare/images.h"
#include "compare/json.h"
#include "src/util/error.h"
#include "tests/compare_schema.h"

namespace shadediff::compare {
namespace {

namespace fs = std::filesystem;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Frame uniform(int w, int h, glm::vec4 c) {
    Frame f(w, h);
    std::fill(f.rgba.begin(), f.rgba.end(), c);
    return f;
}

class CompareTempDir {
public:
    CompareTempDir() {
        static std::atomic<int> counter{0};
        path_ =
            fs::temp_directory_path() / ("shadediff-compare-test-" + std::to_string(::getpid()) +
                                         "-" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~CompareTempDir() { fs::remove_all(path_); }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    fs::path path_;
};

// ---- statistics ---------------------------------------------------------

// 2x2, reference grey 0.5: pixel (1,0) R +0.125, (0,1) G -0.25, (1,1) B +0.5
// and A -0.125. Dyadic values, so every figure is exact by hand:
// channel errors sum 1, squares sum 0.34375, over 16 values.
struct TwoByTwo {
    Frame ref = uniform(2, 2, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
    Frame test = ref;
    TwoByTwo() {
        test.at(1, 0).r = 0.625f;
        test.at(0, 1).g = 0.25f;
        test.at(1, 1).b = 1.0f;
        test.at(1, 1).a = 0.875f;
    }
};

TEST(CompareStats, HandComputedFiguresOnATwoByTwoPair) {
    TwoByTwo p;
    CompareOptions o;
    o.warnThreshold = 0.2;
    o.failThreshold = 0.3;
    o.failPercent = 30;  // 1 of 4 pixels over fail: 25% is allowed
    o.warnPercent = 40;  // 2 of 4 over warn: 50% is not
    const CompareResult r = compareFrames(p.ref, p.test, o);
    EXPECT_EQ(r.width, 2);
    EXPECT_EQ(r.pixels, 4u);
    EXPECT_EQ(r.channels, 4);
    EXPECT_DOUBLE_EQ(r.meanError, 1.0 / 16.0);
    EXPECT_DOUBLE_EQ(r.rmsError, std::sqrt(0.34375 / 16.0));
    EXPECT_DOUBLE_EQ(r.peak, 1.0);
    EXPECT_DOUBLE_EQ(r.psnr, 20.0 * std::log10(1.0 / std::sqrt(0.34375 / 16.0)));
    EXPECT_DOUBLE_EQ(r.max.value, 0.5);
    EXPECT_EQ(r.max.x, 1);
    EXPECT_EQ(r.max.y, 1);
    EXPECT_EQ(r.max.channel, 2);
    EXPECT_EQ(r.max.reference, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
    EXPECT_EQ(r.max.test, glm::vec4(0.5f, 0.5f, 1.0f, 0.875f));
    // Luminance errors: +0.2126/8, -0.7152/4, +0.0722/2.
    const double d1 = 0.2126 / 8, d2 = -0.7152 / 4, d3 = 0.0722 / 2;
    EXPECT_NEAR(r.meanLuminanceError, (d1 - d2 + d3) / 4, 1e-7);
    EXPECT_NEAR(r.meanSignedLuminanceError, (d1 + d2 + d3) / 4, 1e-7);
    EXPECT_NEAR(r.rmsLuminanceError, std::sqrt((d1 * d1 + d2 * d2 + d3 * d3) / 4), 1e-7);
    EXPECT_NEAR(r.maxLuminanceError, -d2, 1e-7);
    EXPECT_EQ(r.maxLuminanceX, 0);
    EXPECT_EQ(r.maxLuminanceY, 1);
    // Pixel errors 0, 0.125, 0.25, 0.5: nearest ranks 2, 4, 4, 4 of 4.
    EXPECT_EQ(r.pixelErrorPercentiles.p50, 0.125);
    EXPECT_EQ(r.pixelErrorPercentiles.p95, 0.5);
    EXPECT_EQ(r.pixelErrorPercentiles.p99, 0.5);
    EXPECT_EQ(r.pixelErrorPercentiles.p999, 0.5);
    EXPECT_NEAR(r.luminanceErrorPercentiles.p50, d1, 1e-7);
    EXPECT_NEAR(r.luminanceErrorPercentiles.p95, -d2, 1e-7);
    EXPECT_EQ(r.overWarn.count, 2u);
    EXPECT_DOUBLE_EQ(r.overWarn.percent, 50.0);
    EXPECT_EQ(r.overFail.count, 1u);
    EXPECT_DOUBLE_EQ(r.overFail.percent, 25.0);
    EXPECT_EQ(r.verdict, Verdict::Warn);
    // No ids: the three differing pixels are "other", the equal one "none".
    EXPECT_FALSE(r.hasIds);
    EXPECT_EQ(r.causes[int(Cause::None)], 1u);
    EXPECT_EQ(r.causes[int(Cause::Other)], 3u);
    EXPECT_TRUE(r.objects.empty());
}

TEST(CompareStats, RgbIgnoresAlpha) {
    TwoByTwo p;
    CompareOptions o;
    o.channels = 3;
    const CompareResult r = compareFrames(p.ref, p.test, o);
    EXPECT_DOUBLE_EQ(r.meanError, 0.875 / 12.0);  // the alpha 0.125 is not counted
    EXPECT_DOUBLE_EQ(r.rmsError, std::sqrt(0.328125 / 12.0));
}

TEST(CompareStats, PeakIsTheLargestValueAboveOne) {
    Frame ref = uniform(3, 1, glm::vec4(0.5f));
    Frame test = ref;
    test.at(2, 0) = glm::vec4(4.0f, 0.5f, -6.0f, 0.5f);  // |-6| is the peak
    const CompareResult r = compareFrames(ref, test, {});
    EXPECT_DOUBLE_EQ(r.peak, 6.0);
    EXPECT_DOUBLE_EQ(r.psnr, 20.0 * std::log10(6.0 / r.rmsError));
    EXPECT_DOUBLE_EQ(r.max.value, 6.5);
    EXPECT_EQ(r.max.channel, 2);
}

TEST(CompareStats, MaxTiesGoToTheFirstPixelAndChannel) {
    Frame ref = uniform(4, 3, glm::vec4(0.0f));
    Frame test = uniform(4, 3, glm::vec4(0.25f));
    const CompareResult r = compareFrames(ref, test, {});
    EXPECT_EQ(r.max.x, 0);
    EXPECT_EQ(r.max.y, 0);
    EXPECT_EQ(r.max.channel, 0);
}

TEST(CompareStats, EqualFramesPassWithInfinitePsnr) {
    Frame f = uniform(5, 4, glm::vec4(0.3f, 0.2f, 0.1f, 1.0f));
    const CompareResult r = compareFrames(f, f, {});
    EXPECT_EQ(r.meanError, 0.0);
    EXPECT_EQ(r.rmsError, 0.0);
    EXPECT_TRUE(std::isinf(r.psnr));
    EXPECT_EQ(r.max.value, 0.0);
    EXPECT_EQ(r.verdict, Verdict::Pass);
    EXPECT_EQ(r.causes[int(Cause::None)], 20u);
    EXPECT_EQ(r.pixelErrorPercentiles.p999, 0.0);
}

// Percentiles by sorting, to check the histogram selection against.
double nearestRank(std::vector<float> v, double p) {
    std::sort(v.begin(), v.end());
    const std::size_t rank =
        std::max<std::size_t>(1, std::size_t(std::ceil(p / 100.0 * double(v.size()) - 1e-9)));
    return v[rank - 1];
}

// Errors spread over eight decades, many zeros, some duplicates, on a w x h
// pair; the percentiles must equal those found by sorting.
void checkPercentiles(int w, int h) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Frame ref(w, h), test(w, h);
    std::vector<float> pixelErrors, lumErrors;
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        ref.rgba[i] = glm::vec4(u(rng), u(rng), u(rng), 1.0f);
        test.rgba[i] = ref.rgba[i];
        const float r = u(rng);
        if (r < 0.3f) {
            // equal
        } else if (r < 0.35f) {
            test.rgba[i].g += 0.125f;  // duplicates
        } else {
            const float e = std::pow(10.0f, -8.0f * u(rng));
            test.rgba[i][int(u(rng) * 2.99f)] += (u(rng) < 0.5f ? -e : e);
        }
        float pe = 0.0f;
        for (int c = 0; c < 4; ++c) pe = std::max(pe, std::abs(ref.rgba[i][c] - test.rgba[i][c]));
        pixelErrors.push_back(pe);
        lumErrors.push_back(std::abs(luminance(test.rgba[i]) - luminance(ref.rgba[i])));
    }
    const CompareResult r = compareFrames(ref, test, {});
    EXPECT_EQ(r.pixelErrorPercentiles.p50, nearestRank(pixelErrors, 50));
    EXPECT_EQ(r.pixelErrorPercentiles.p95, nearestRank(pixelErrors, 95));
    EXPECT_EQ(r.pixelErrorPercentiles.p99, nearestRank(pixelErrors, 99));
    EXPECT_EQ(r.pixelErrorPercentiles.p999, nearestRank(pixelErrors, 99.9));
    EXPECT_EQ(r.luminanceErrorPercentiles.p50, nearestRank(lumErrors, 50));
    EXPECT_EQ(r.luminanceErrorPercentiles.p95, nearestRank(lumErrors, 95));
    EXPECT_EQ(r.luminanceErrorPercentiles.p99, nearestRank(lumErrors, 99));
    EXPECT_EQ(r.luminanceErrorPercentiles.p999, nearestRank(lumErrors, 99.9));
}

TEST(CompareStats, PercentilesAreExactNearestRanksOnASmallFrame) {
    checkPercentiles(173, 59);  // selection on the values
}

TEST(CompareStats, PercentilesAreExactNearestRanksFromTheHistograms) {
    checkPercentiles(331, 257);  // more than 65536 pixels: the two-pass histograms
}

// ---- non-finite pixels ----------------------------------------------------

TEST(CompareNonFinite, CountedAndKeptOutOfEveryFigure) {
    Frame ref = uniform(4, 2, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
    Frame test = ref;
    test.at(1, 0).r = 0.75f;  // the one finite difference: 0.25
    ref.at(2, 0).g = kNaN;    // reference NaN, test finite: mismatched
    test.at(3, 0).b = kInf;   // test Inf, reference finite: mismatched
    ref.at(0, 1).r = kNaN;    // NaN in both: excluded, not mismatched
    test.at(0, 1).r = kNaN;
    ref.at(1, 1).a = kInf;  // +Inf vs -Inf: mismatched
    test.at(1, 1).a = -kInf;
    CompareOptions o;
    o.failThreshold = 0.5;
    o.warnThreshold = 0.5;
    const CompareResult r = compareFrames(ref, test, o);
    EXPECT_EQ(r.nonFinite.reference, 3u);
    EXPECT_EQ(r.nonFinite.test, 3u);
    EXPECT_EQ(r.nonFinite.either, 4u);
    EXPECT_EQ(r.nonFinite.mismatched, 3u);
    // Every figure over the 4 finite pixels only.
    EXPECT_DOUBLE_EQ(r.meanError, 0.25 / 16.0);
    EXPECT_DOUBLE_EQ(r.rmsError, std::sqrt(0.0625 / 16.0));
    EXPECT_TRUE(std::isfinite(r.psnr));
    EXPECT_DOUBLE_EQ(r.peak, 1.0);
    EXPECT_DOUBLE_EQ(r.max.value, 0.25);
    EXPECT_EQ(r.max.x, 1);
    EXPECT_TRUE(std::isfinite(r.meanLuminanceError));
    EXPECT_EQ(r.pixelErrorPercentiles.p999, 0.25);
    EXPECT_EQ(r.overFail.count, 0u);
    EXPECT_EQ(r.causes[int(Cause::NonFinite)], 4u);
    // Mismatched non-finite pixels fail the rule (3 > 0% of 8).
    EXPECT_EQ(r.verdict, Verdict::Fail);
    o.failPercent = 40;  // 3 of 8 = 37.5% allowed; but the warn rule still counts them
    EXPECT_EQ(compareFrames(ref, test, o).verdict, Verdict::Warn);
    o.warnPercent = 40;
    EXPECT_EQ(compareFrames(ref, test, o).verdict, Verdict::Pass);
}

// ---- the pass rule ----------------------------------------------------------

TEST(ComparePassRule, FollowsTheDocumentedFormula) {
    // 10 pixels; 3 differ by 0.1, 1 by 0.4.
    Frame ref = uniform(10, 1, glm::vec4(0.5f));
    Frame test = ref;
    for (int x : {2, 3, 4}) test.at(x, 0).g = 0.6f;
    test.at(7, 0).b = 0.9f;
    auto verdict = [&](double warn, double fail, double warnPct, double failPct,
                       double hardWarn = std::numeric_limits<double>::infinity(),
                       double hardFail = std::numeric_limits<double>::infinity()) {
        CompareOptions o;
        o.warnThreshold = warn;
        o.failThreshold = fail;
        o.warnPercent = warnPct;
        o.failPercent = failPct;
        o.hardWarn = hardWarn;
        o.hardFail = hardFail;
        return compareFrames(ref, test, o).verdict;
    };
    EXPECT_EQ(verdict(0.5, 0.5, 0, 0), Verdict::Pass);    // nothing over 0.5
    EXPECT_EQ(verdict(0.05, 0.5, 0, 0), Verdict::Warn);   // 4 over warn
    EXPECT_EQ(verdict(0.05, 0.5, 40, 0), Verdict::Pass);  // 4 = 40% allowed (not > 40%)
    EXPECT_EQ(verdict(0.05, 0.5, 39, 0), Verdict::Warn);
    EXPECT_EQ(verdict(0.05, 0.2, 0, 0), Verdict::Fail);         // 1 over fail
    EXPECT_EQ(verdict(0.05, 0.2, 100, 10), Verdict::Pass);      // 1 = 10% allowed
    EXPECT_EQ(verdict(0.05, 0.05, 100, 39), Verdict::Fail);     // 4 = 40% > 39%
    EXPECT_EQ(verdict(1, 1, 0, 0, 0.3), Verdict::Warn);         // max 0.4 > hard warn
    EXPECT_EQ(verdict(1, 1, 100, 100, 1, 0.3), Verdict::Fail);  // max 0.4 > hard fail
    EXPECT_EQ(verdict(1, 1, 0, 0, 0.5, 0.5), Verdict::Pass);
}

TEST(CompareErrors, SizeMismatchAndBadOptions) {
    try {
        compareFrames(Frame(256, 256), Frame(255, 256), {});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::SizeMismatch);
        EXPECT_STREQ(e.what(), "compare: image sizes differ: reference 256x256, test 255x256");
    }
    CompareOptions o;
    o.channels = 2;
    EXPECT_THROW(compareFrames(Frame(2, 2), Frame(2, 2), o), Error);
    o.channels = 4;
    o.failPercent = 101;
    EXPECT_THROW(compareFrames(Frame(2, 2), Frame(2, 2), o), Error);
    o.failPercent = 0;
    o.warnThreshold = -1;
    EXPECT_THROW(compareFrames(Frame(2, 2), Frame(2, 2), o), Error);
}

// ---- masks and attribution ----------------------------------------------

// 12x6. Reference: object 0 on columns 1..8 (primitive 0 up to column 4,
// primitive 1 after), background elsewhere. Test: the same object one column
// wider (1..9). The regions (compare/regions.h), by column:
//   0 1 2 3 4 5 6 7 8 9 10 11
//   S S I I I I I I S C S  B     (C coverage, S silhouette, I interior, B background)
// The primitive boundary between columns 4 and 5 lies inside the object:
// interior. Colours: background 0.1 in both, object 0.5; the test differs at
// the coverage column (0.5 over 0.1), once on a silhouette, four times in the
// interior (two shading errors, one on the primitive boundary, one below half
// an 8-bit step) and twice in the background (a small error, a NaN).
struct SyntheticPair {
    static constexpr int kW = 12, kH = 6;
    Frame ref, test;
    std::vector<Cause> expected;
    SyntheticPair() : ref(kW, kH), test(kW, kH), expected(kW * kH, Cause::None) {
        ref.allocateAovs();
        test.allocateAovs();
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
                const std::size_t i = ref.index(x, y);
                const bool refHit = x >= 1 && x <= 8, testHit = x >= 1 && x <= 9;
                ref.rgba[i] =
                    refHit ? glm::vec4(0.5f, 0.5f, 0.5f, 1) : glm::vec4(0.1f, 0.1f, 0.1f, 1);
                test.rgba[i] =
                    testHit ? glm::vec4(0.5f, 0.5f, 0.5f, 1) : glm::vec4(0.1f, 0.1f, 0.1f, 1);
                if (refHit) ref.objectId[i] = 0, ref.primitiveId[i] = x <= 4 ? 0 : 1;
                if (testHit) test.objectId[i] = 0, test.primitiveId[i] = x <= 4 ? 0 : 1;
                if (refHit) ref.depth[i] = 2.0f;
                if (testHit) test.depth[i] = 2.0f;
                if (x == 9) expected[i] = Cause::Geometry;
            }
        set(8, 2, glm::vec4(0.7f, 0.5f, 0.5f, 1), Cause::Geometry);         // silhouette
        set(5, 2, glm::vec4(0.7f, 0.5f, 0.5f, 1), Cause::Interpolation);    // primitive boundary
        set(2, 0, glm::vec4(0.75f, 0.5f, 0.5f, 1), Cause::Interpolation);   // interior
        set(7, 5, glm::vec4(0.5f, 0.5f, 0.375f, 1), Cause::Interpolation);  // interior
        set(6, 3, glm::vec4(0.5f, 0.5001f, 0.5f, 1), Cause::Quantization);  // interior, tiny
        set(11, 1, glm::vec4(0.15f, 0.1f, 0.1f, 1), Cause::Other);          // background
        set(11, 4, glm::vec4(kNaN, 0.1f, 0.1f, 1), Cause::NonFinite);       // background
    }
    void set(int x, int y, glm::vec4 c, Cause cause) {
        test.at(x, y) = c;
        expected[test.index(x, y)] = cause;
    }
};

TEST(CompareMasks, RegionsOfASyntheticPair) {
    SyntheticPair p;
    CompareOptions o;
    o.warnThreshold = 0.01;
    o.failThreshold = 0.1;
    const CompareResult r = compareFrames(p.ref, p.test, o);
    ASSERT_TRUE(r.hasIds);
    EXPECT_TRUE(r.regionsUseDepth);
    const SetStats& coverage = r.regions[int(Region::Coverage)];
    const SetStats& silhouette = r.regions[int(Region::Silhouette)];
    const SetStats& interior = r.regions[int(Region::Interior)];
    const SetStats& background = r.regions[int(Region::Background)];
    EXPECT_EQ(coverage.pixels, 6u);     // column 9
    EXPECT_EQ(silhouette.pixels, 24u);  // columns 0 1 8 10
    EXPECT_EQ(interior.pixels, 36u);    // columns 2..7, across the primitive boundary
    EXPECT_EQ(background.pixels, 6u);   // column 11
    EXPECT_EQ(r.regions[int(Region::PrimitiveEdge)].pixels, 0u);  // not a twin comparison
    EXPECT_EQ(coverage.differing, 6u);
    EXPECT_FLOAT_EQ(float(coverage.maxError), 0.5f - 0.1f);
    EXPECT_EQ(coverage.overFail, 6u);
    EXPECT_EQ(silhouette.differing, 1u);
    EXPECT_EQ(silhouette.maxX, 8);
    EXPECT_EQ(silhouette.maxY, 2);
    EXPECT_EQ(interior.differing, 4u);
    EXPECT_DOUBLE_EQ(interior.maxError, 0.25);
    EXPECT_EQ(interior.overWarn, 3u);  // the quantization pixel is under 0.01
    EXPECT_NEAR(
        interior.meanError,
        (double(0.7f - 0.5f) + 0.25 + 0.125 + double(std::abs(0.5001f - 0.5f))) / (36.0 * 4.0),
        1e-12);
    EXPECT_EQ(background.finite, 5u);  // the NaN pixel is counted, not measured
    EXPECT_EQ(background.differing, 1u);

    // Per object: the reference's object 0, then its background.
    ASSERT_EQ(r.objects.size(), 2u);
    EXPECT_EQ(r.objects[0].objectId, 0u);
    EXPECT_EQ(r.objects[0].stats.pixels, 48u);
    EXPECT_EQ(r.objects[0].stats.differing, 5u);
    EXPECT_EQ(r.objects[1].objectId, kNoHit);
    EXPECT_EQ(r.objects[1].name, "background");
    EXPECT_EQ(r.objects[1].stats.pixels, 24u);
    EXPECT_EQ(r.objects[1].stats.differing, 7u);  // coverage column + the small one
}

TEST(CompareMasks, EveryPixelGetsItsKnownCause) {
    SyntheticPair p;
    const CompareResult r = compareFrames(p.ref, p.test, {});
    EXPECT_EQ(r.causes[int(Cause::None)], 59u);
    EXPECT_EQ(r.causes[int(Cause::Geometry)], 7u);
    EXPECT_EQ(r.causes[int(Cause::Interpolation)], 3u);
    EXPECT_EQ(r.causes[int(Cause::Quantization)], 1u);
    EXPECT_EQ(r.causes[int(Cause::Other)], 1u);
    EXPECT_EQ(r.causes[int(Cause::NonFinite)], 1u);
    const std::vector<Cause> causes = attributePixels(p.ref, p.test, {});
    for (std::size_t i = 0; i < causes.size(); ++i)
        EXPECT_EQ(causes[i], p.expected[i])
            << "pixel " << i % SyntheticPair::kW << ", " << i / SyntheticPair::kW;
}

TEST(CompareMasks, ObjectNamesAndMaterials) {
    SyntheticPair p;
    CompareOptions o;
    o.objectNames = {"quad"};
    o.objectMaterials = {"grey"};
    const CompareResult r = compareFrames(p.ref, p.test, o);
    ASSERT_EQ(r.objects.size(), 2u);
    EXPECT_EQ(r.objects[0].name, "quad");
    EXPECT_EQ(r.objects[0].material, "grey");
    ASSERT_EQ(r.materials.size(), 1u);
    EXPECT_EQ(r.materials[0].material, "grey");
    EXPECT_EQ(r.materials[0].stats.pixels, r.objects[0].stats.pixels);
    EXPECT_EQ(r.materials[0].stats.meanError, r.objects[0].stats.meanError);
}

TEST(CompareQuantization, HalfAnEightBitStepAfterEncoding) {
    // One pixel, one channel apart; quantization iff the sRGB encodings are
    // within 0.5/255. Checked against srgbEncode directly, across the range
    // and on both sides of the boundary.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    int quantized = 0, notQuantized = 0;
    for (int k = 0; k < 20000; ++k) {
        const float a = std::pow(u(rng), 3.0f);
        const float d = std::pow(10.0f, -2.0f - 4.0f * u(rng));
        const float b = a + d;
        Frame ref = uniform(1, 1, glm::vec4(a, 0.2f, 0.2f, 1));
        Frame test = uniform(1, 1, glm::vec4(b, 0.2f, 0.2f, 1));
        const bool expected = std::abs(srgbEncode(std::min(b, 1.0f)) - srgbEncode(a)) < 0.5f / 255;
        const CompareResult r = compareFrames(ref, test, {});
        ASSERT_EQ(r.causes[int(Cause::Quantization)] == 1, expected) << "a " << a << " b " << b;
        (expected ? quantized : notQuantized)++;
    }
    EXPECT_GT(quantized, 1000);
    EXPECT_GT(notQuantized, 1000);
    // Above 1 both clip to white: invisible at 8 bits.
    EXPECT_EQ(compareFrames(uniform(1, 1, glm::vec4(2, 0, 0, 1)),
                            uniform(1, 1, glm::vec4(3, 0, 0, 1)), {})
                  .causes[int(Cause::Quantization)],
              1u);
}

TEST(CompareStats, ResultsDoNotDependOnTheThreadCount) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Frame ref(67, 131), test(67, 131);
    ref.allocateAovs();
    test.allocateAovs();
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        ref.rgba[i] = glm::vec4(u(rng), u(rng), u(rng), 1);
        test.rgba[i] = ref.rgba[i] + glm::vec4(u(rng) * 0.01f, 0, u(rng) * 0.001f, 0);
        ref.objectId[i] = std::uint32_t(u(rng) * 3);
        test.objectId[i] = u(rng) < 0.9f ? ref.objectId[i] : kNoHit;
        ref.primitiveId[i] = test.primitiveId[i] = std::uint32_t(i / 200);
    }
    CompareOptions o;
    o.threads = 1;
    const std::string one = toJsonText(compareFrames(ref, test, o));
    for (int threads : {2, 3, 8}) {
        o.threads = threads;
        EXPECT_EQ(toJsonText(compareFrames(ref, test, o)), one) << threads << " threads";
    }
}

// ---- pictures -----------------------------------------------------------

// 64x48: the pixel error grows along x, e(x) = x / 63 * 0.5, in G only.
struct Ramp {
    Frame ref = uniform(64, 48, glm::vec4(0.25f, 0.25f, 0.25f, 1));
    Frame test = ref;
    Ramp(float sign = 1.0f) {
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x) test.at(x, y).g += sign * 0.5f * float(x) / 63.0f;
    }
    float error(int x) const { return std::abs(test.at(x, 0).g - ref.at(x, 0).g); }
};

bool near(RgbImage::Colour a, RgbImage::Colour b, int tolerance = 1) {
    for (int c = 0; c < 3; ++c)
        if (std::abs(int(a[c]) - int(b[c])) > tolerance) return false;
    return true;
}

std::string str(RgbImage::Colour c) {
    return std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]);
}

TEST(CompareImages, HeatmapColoursTheErrorAndDrawsALabelledScaleBar) {
    Ramp p;
    const CompareResult r = compareFrames(p.ref, p.test, {});
    HeatmapOptions h;
    EXPECT_DOUBLE_EQ(heatmapScale(r, h), 0.5);  // p99.9 is the max, 0.5, already "nice"
    const RgbImage img = renderHeatmap(p.ref, p.test, r, h);
    const HeatmapLayout l = heatmapLayout(64, 48);
    EXPECT_EQ(img.width, 320);  // at least 320 wide so the labels fit
    EXPECT_EQ(img.width, l.width);
    EXPECT_EQ(img.height, l.height);
    EXPECT_GT(img.height, 48 + l.barHeight);
    for (int x : {0, 13, 31, 50, 63})
        EXPECT_TRUE(near(img.at(x, 20), heatmapColour(h, p.error(x) / 0.5)))
            << x << ": " << str(img.at(x, 20)) << " vs " << str(heatmapColour(h, p.error(x) / 0.5));
    // Magma: black at no error, pale yellow at the top.
    EXPECT_TRUE(near(img.at(0, 0), {0, 0, 4}, 3)) << str(img.at(0, 0));
    EXPECT_TRUE(near(img.at(63, 0), {252, 253, 191}, 3)) << str(img.at(63, 0));
    // The bar: the map from 0 at its left to the scale at its right.
    const int y = l.barY + l.barHeight / 2;
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        const int x = l.barX + int(std::lround(t * (l.barWidth - 1)));
        EXPECT_TRUE(near(img.at(x, y), heatmapColour(h, t))) << t;
    }
    // Labels: light text pixels under the bar, at both ends.
    auto lightPixels = [&](int x0, int x1) {
        int n = 0;  // below the ticks
        for (int yy = l.barY + l.barHeight + l.fontSize / 4 + 2; yy < l.height; ++yy)
            for (int xx = x0; xx < x1; ++xx) n += img.at(xx, yy)[0] > 150;
        return n;
    };
    EXPECT_GT(lightPixels(l.barX, l.barX + 20), 5);
    EXPECT_GT(lightPixels(l.barX + l.barWidth - 20, l.barX + l.barWidth), 5);
}

TEST(CompareImages, ColormapsDiffer) {
    Ramp p;
    const CompareResult r = compareFrames(p.ref, p.test, {});
    HeatmapOptions magma, viridis, turbo;
    viridis.colormap = Colormap::Viridis;
    turbo.colormap = Colormap::Turbo;
    EXPECT_TRUE(near(heatmapColour(viridis, 0.0), {68, 1, 84}, 3))
        << str(heatmapColour(viridis, 0));
    EXPECT_TRUE(near(heatmapColour(viridis, 1.0), {253, 231, 37}, 3));
    EXPECT_TRUE(near(heatmapColour(turbo, 0.0), {48, 18, 59}, 3)) << str(heatmapColour(turbo, 0));
    EXPECT_NE(renderHeatmap(p.ref, p.test, r, magma).pixels,
              renderHeatmap(p.ref, p.test, r, viridis).pixels);
}

TEST(CompareImages, SignedHeatmapTellsDarkerFromBrighter) {
    Ramp brighter(1.0f), darker(-1.0f);
    HeatmapOptions h;
    h.signedMap = true;
    h.scale = 0.5;
    const RgbImage up = renderHeatmap(brighter.ref, brighter.test,
                                      compareFrames(brighter.ref, brighter.test, {}), h);
    const RgbImage down =
        renderHeatmap(darker.ref, darker.test, compareFrames(darker.ref, darker.test, {}), h);
    const RgbImage::Colour zero = up.at(0, 10);
    EXPECT_TRUE(near(zero, {221, 221, 221}, 2)) << str(zero);  // the neutral centre
    EXPECT_EQ(down.at(0, 10), zero);
    const RgbImage::Colour red = up.at(63, 10), blue = down.at(63, 10);
    EXPECT_GT(int(red[0]), int(red[2]) + 50) << str(red);
    EXPECT_GT(int(blue[2]), int(blue[0]) + 50) << str(blue);
    // G moves luminance by 0.7152 * error: t = 0.5 + 0.5 * dY / scale.
    const double dy = 0.7152 * brighter.error(40);
    EXPECT_TRUE(near(up.at(40, 10), heatmapColour(h, 0.5 + 0.5 * dy / 0.5)));
    EXPECT_TRUE(near(down.at(40, 10), heatmapColour(h, 0.5 - 0.5 * dy / 0.5)));
}

TEST(CompareImages, NonFinitePixelsHaveTheirOwnColour) {
    Frame ref = uniform(8, 8, glm::vec4(0.5f)), test = ref;
    test.at(3, 4).r = kNaN;
    const RgbImage img = renderHeatmap(ref, test, compareFrames(ref, test, {}), {});
    EXPECT_EQ(img.at(3, 4), kNonFiniteColour);
    EXPECT_NE(img.at(2, 4), kNonFiniteColour);
}

TEST(CompareImages, SideBySideShowsReferenceTestAndHeatmap) {
    Ramp p;
    p.ref.at(5, 5) = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
    const CompareResult r = compareFrames(p.ref, p.test, {});
    const RgbImage img = renderSideBySide(p.ref, p.test, r, {});
    // Three 64-wide panels with 8-pixel margins, captions above, a bar below
    // as wide as a heatmap's (308 pixels, so its labels fit) under the third.
    EXPECT_EQ(img.width, 3 * 8 + 2 * 64 + 308 + 8);
    EXPECT_GT(img.height, 48 + 3 * 12);
    // Find the panels' top: the first row where the reference's red pixel shows.
    int top = -1;
    for (int y = 0; y < img.height && top < 0; ++y)
        if (img.at(8 + 5, y) == RgbImage::Colour{255, 0, 0}) top = y - 5;
    ASSERT_GE(top, 0);
    const auto enc = [](float v) { return std::uint8_t(std::lround(255.0f * srgbEncode(v))); };
    EXPECT_EQ(img.at(8 + 20, top + 30), (RgbImage::Colour{enc(0.25f), enc(0.25f), enc(0.25f)}));
    const glm::vec4 t = p.test.at(40, 30);
    EXPECT_EQ(img.at(16 + 64 + 40, top + 30),
              (RgbImage::Colour{enc(t.r), enc(std::min(t.g, 1.0f)), enc(t.b)}));
    EXPECT_TRUE(near(img.at(24 + 128 + 40, top + 30), heatmapColour({}, p.error(40) / 0.5)));
}

TEST(CompareImages, SideBySideScalesLargePanelsDown) {
    Ramp p;
    const CompareResult r = compareFrames(p.ref, p.test, {});
    SideBySideOptions layout;
    layout.maxPanelWidth = 32;
    const RgbImage img = renderSideBySide(p.ref, p.test, r, {}, layout);
    EXPECT_EQ(img.width, 3 * 8 + 2 * 32 + 308 + 8);  // the bar under the third panel: 308
}

TEST(CompareImages, AttributionMapColoursEachPixelByItsCauseWithALegend) {
    SyntheticPair p;
    const CompareResult r = compareFrames(p.ref, p.test, {});
    const RgbImage img = renderAttributionMap(p.ref, p.test, r, {});
    EXPECT_EQ(img.width, 420);
    EXPECT_GT(img.height, SyntheticPair::kH + kCauseCount * 12);
    for (int y = 0; y < SyntheticPair::kH; ++y)
        for (int x = 0; x < SyntheticPair::kW; ++x)
            EXPECT_EQ(img.at(x, y), causeColour(p.expected[std::size_t(y) * SyntheticPair::kW + x]))
                << x << ", " << y;
    // The legend: a swatch of every cause's colour below the image.
    for (int k = 0; k < kCauseCount; ++k) {
        bool found = false;
        for (int y = SyntheticPair::kH; y < img.height && !found; ++y)
            for (int x = 0; x < 40 && !found; ++x) found = img.at(x, y) == causeColour(Cause(k));
        EXPECT_TRUE(found) << toString(Cause(k));
    }
}

TEST(CompareImages, WriteImageIsAtomicAndChecksItsPath) {
    CompareTempDir dir;
    Ramp p;
    const RgbImage img = renderHeatmap(p.ref, p.test, compareFrames(p.ref, p.test, {}), {});
    writeImage(img, dir.file("h.png"));
    OIIO::ImageBuf back(dir.file("h.png"));
    ASSERT_TRUE(back.read(0, 0, true, OIIO::TypeUInt8)) << back.geterror();
    EXPECT_EQ(back.spec().width, img.width);
    EXPECT_EQ(back.spec().height, img.height);
    EXPECT_EQ(back.spec().nchannels, 3);
    std::vector<std::uint8_t> pixels(img.pixels.size());
    back.get_pixels(back.roi(), OIIO::TypeUInt8, pixels.data());
    EXPECT_EQ(pixels, img.pixels);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"h.png"});  // no temporary left
    EXPECT_THROW(writeImage(img, dir.file("h.tga")), Error);
    EXPECT_THROW(writeImage(img, dir.file("no-such-dir/h.png")), Error);
    EXPECT_THROW(checkImagePath(dir.file("no-such-dir/h.png")), Error);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"h.png"});
}

// ---- JSON -----------------------------------------------------------------

nlohmann::json validated(const std::string& text) {
    const nlohmann::json doc = nlohmann::json::parse(text);
    EXPECT_EQ(testing_support::compareSchemaErrors(doc), "");
    return doc;
}

TEST(CompareJson, HoldsEveryFigureInTheSchema) {
    SyntheticPair p;
    CompareOptions o;
    o.referenceLabel = "ref.exr";
    o.testLabel = "test.exr";
    o.objectMaterials = {"grey"};
    const CompareResult r = compareFrames(p.ref, p.test, o);
    OutputFiles out;
    out.heatmap = "h.png";
    out.colormap = "magma";
    out.heatmapScale = 0.5;
    const nlohmann::json j = validated(toJsonText(r, out));
    EXPECT_EQ(j["schema"], "shadediff-compare/2");
    EXPECT_EQ(j["reference"]["label"], "ref.exr");
    EXPECT_EQ(j["verdict"], "fail");
    EXPECT_EQ(j["exit_code"], 2);
    EXPECT_EQ(j["error"]["mean"].get<double>(), r.meanError);
    EXPECT_EQ(j["error"]["rms"].get<double>(), r.rmsError);
    EXPECT_EQ(j["error"]["psnr"].get<double>(), r.psnr);
    EXPECT_EQ(j["error"]["max"]["value"].get<double>(), r.max.value);
    EXPECT_EQ(j["error"]["max"]["channel"], "R");
    EXPECT_EQ(j["percentiles"]["pixel_error"]["p99.9"].get<double>(), r.pixelErrorPercentiles.p999);
    EXPECT_EQ(j["non_finite"]["either"], 1);
    EXPECT_EQ(j["attribution"]["geometry"], 7);
    EXPECT_EQ(j["attribution"]["quantization"], 1);
    EXPECT_EQ(j["regions"]["coverage"]["pixels"], 6);
    EXPECT_EQ(j["regions"]["interior"]["max"]["value"].get<double>(), 0.25);
    EXPECT_EQ(j["objects"][0]["object_id"], 0);
    EXPECT_TRUE(j["objects"][1]["object_id"].is_null());
    EXPECT_EQ(j["materials"][0]["material"], "grey");
    EXPECT_EQ(j["rule"]["hard_fail"], nullptr);
    EXPECT_EQ(j["outputs"]["heatmap"]["scale"], 0.5);
    EXPECT_EQ(j["outputs"]["side_by_side"], nullptr);
}

TEST(CompareJson, EqualFramesWithoutIdsValidateToo) {
    Frame f = uniform(3, 3, glm::vec4(0.5f));
    CompareOptions o;
    o.channels = 3;
    const nlohmann::json j = validated(toJsonText(compareFrames(f, f, o)));
    EXPECT_EQ(j["verdict"], "pass");
    EXPECT_TRUE(j["error"]["psnr"].is_null());  // infinite
    EXPECT_TRUE(j["regions"].is_null());
    EXPECT_EQ(j["channels"], nlohmann::json::array({"R", "G", "B"}));
}

TEST(CompareJson, WriteJsonIsAtomic) {
    CompareTempDir dir;
    Frame f = uniform(2, 2, glm::vec4(0.5f));
    writeJson(compareFrames(f, f, {}), {}, dir.file("r.json"));
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"r.json"});
    EXPECT_THROW(writeJson(compareFrames(f, f, {}), {}, dir.file("missing/r.json")), Error);
}

}  // namespace
}  // namespace shadediff::compare
