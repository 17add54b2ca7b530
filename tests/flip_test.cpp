// FLIP (compare/flip.h): known answers, and the figures NVIDIA's reference
// tool (NVlabs/flip's C++ `flip`, v1.6, built outside the project) gives on
// pairs shadediff renders itself, stored in tests/data/flip/.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "compare/flip.h"
#include "compare/images.h"
#include "compare/read.h"
#include "src/image/frame.h"
#include "src/util/error.h"
#include "tests/compare_schema.h"
#include "tests/shell.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

using compare::flipFrames;
using compare::FlipOptions;
using compare::FlipResult;

const std::string kData = std::string(SHADEDIFF_SOURCE_DIR) + "/tests/data/flip/";

Frame uniform(int w, int h, glm::vec3 c) {
    Frame f(w, h);
    std::fill(f.rgba.begin(), f.rgba.end(), glm::vec4(c, 1.0f));
    return f;
}

Frame noise(int w, int h, unsigned seed, float scale = 1.0f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, scale);
    Frame f(w, h);
    for (glm::vec4& p : f.rgba) p = glm::vec4(u(rng), u(rng), u(rng), 1.0f);
    return f;
}

// FLIP of two uniform images, from the paper's formulas in double: the
// filters and the feature detectors see no structure, so FLIP is the
// remapped HyAB distance of the two colours after the Hunt adjustment.
double uniformFlip(glm::dvec3 a, glm::dvec3 b) {
    auto lab = [](glm::dvec3 c) {
        const double m[3][3] = {{0.4123908, 0.3575843, 0.1804808},
                                {0.2126390, 0.7151687, 0.0721923},
                                {0.0193308, 0.1191948, 0.9505322}};
        const double white[3] = {0.950428545, 1.0, 1.088900371};
        double f[3];
        for (int i = 0; i < 3; ++i) {
            const double t = (m[i][0] * c.x + m[i][1] * c.y + m[i][2] * c.z) / white[i];
            const double d = 6.0 / 29.0;
            f[i] = t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
        }
        const double L = 116 * f[1] - 16;
        return glm::dvec3(L, 0.01 * L * 500 * (f[0] - f[1]), 0.01 * L * 200 * (f[1] - f[2]));
    };
    auto hyab = [](glm::dvec3 p, glm::dvec3 q) {
        return std::abs(p.x - q.x) + std::hypot(p.y - q.y, p.z - q.z);
    };
    const double cmax = std::pow(hyab(lab({0, 1, 0}), lab({0, 0, 1})), 0.7);
    const double pc = 0.4 * cmax;
    const double d = std::pow(hyab(lab(a), lab(b)), 0.7);
    return d < pc ? d * 0.95 / pc : 0.95 + (d - pc) / (cmax - pc) * 0.05;
}

TEST(Flip, DefaultPixelsPerDegreeIsTheReferenceTools) {
    // 0.7 m * 3840 px / 0.7 m * pi / 180.
    EXPECT_NEAR(compare::flipDefaultPpd(), 67.0206f, 1e-4);
    EXPECT_NEAR(compare::flipPixelsPerDegree(1.0f, 1920.0f, 0.5f), 67.0206f, 1e-4);
}

TEST(Flip, IdenticalImagesAreZeroEverywhere) {
    const Frame a = noise(37, 23, 1);
    for (bool hdr : {false, true}) {
        FlipOptions o;
        o.hdr = hdr;
        o.exposureMap = hdr;
        const FlipResult r = flipFrames(a, a, o);
        ASSERT_EQ(r.map.size(), a.pixelCount());
        for (float v : r.map) ASSERT_EQ(v, 0.0f);
        EXPECT_EQ(r.stats.mean, 0.0);
        EXPECT_EQ(r.stats.max, 0.0);
        EXPECT_EQ(r.stats.weightedMedian, 0.0);
        EXPECT_EQ(r.stats.pixels, a.pixelCount());
    }
}

TEST(Flip, UniformPairsAreTheirColourDifference) {
    const glm::vec3 pairs[][2] = {{{0, 0, 0}, {1, 1, 1}},
                                  {{0.2f, 0.4f, 0.6f}, {0.25f, 0.4f, 0.5f}},
                                  {{0, 1, 0}, {0, 0, 1}},
                                  {{0.5f, 0.5f, 0.5f}, {0.52f, 0.5f, 0.5f}}};
    for (const auto& p : pairs) {
        const FlipResult r = flipFrames(uniform(24, 20, p[0]), uniform(24, 20, p[1]));
        const double expected = uniformFlip(p[0], p[1]);
        EXPECT_NEAR(r.stats.mean, expected, 1e-4);
        EXPECT_NEAR(r.stats.min, expected, 1e-4);
        EXPECT_NEAR(r.stats.max, expected, 1e-4);
    }
    // Green against blue is the largest distance FLIP expects: 1.
    EXPECT_NEAR(flipFrames(uniform(8, 8, {0, 1, 0}), uniform(8, 8, {0, 0, 1})).stats.mean, 1.0,
                1e-5);
}

TEST(Flip, LdrClampsAndIgnoresAlpha) {
    Frame a = uniform(16, 16, {0.3f, 0.3f, 0.3f});
    Frame b = uniform(16, 16, {1.0f, 1.0f, 1.0f});
    Frame c = uniform(16, 16, {4.0f, 7.0f, 2.0f});  // over 1: clamped to white
    for (glm::vec4& p : c.rgba) p.a = 0.25f;
    const FlipResult rb = flipFrames(a, b), rc = flipFrames(a, c);
    EXPECT_EQ(rb.map, rc.map);
}

TEST(Flip, ResultsDoNotDependOnTheThreadCount) {
    const Frame a = noise(97, 71, 2, 2.0f), b = noise(97, 71, 3, 2.0f);
    for (bool hdr : {false, true}) {
        FlipOptions o;
        o.hdr = hdr;
        o.exposureMap = hdr;
        o.threads = 1;
        const FlipResult one = flipFrames(a, b, o);
        o.threads = 3;
        const FlipResult three = flipFrames(a, b, o);
        EXPECT_EQ(one.map, three.map);
        EXPECT_EQ(one.exposureMap, three.exposureMap);
        EXPECT_EQ(one.stats.mean, three.stats.mean);
    }
}

TEST(Flip, WeightedPercentilesAreTheReferenceToolsDefinition) {
    // Sorted: 0.1 0.2 0.3 0.4, sum 1. The first value where the running sum
    // exceeds p: 0.25 -> 0.2 (0.3 > 0.25), 0.5 -> 0.3 (0.6), 0.75 -> 0.4.
    const std::vector<float> map = {0.3f, 0.1f, 0.4f, 0.2f};
    const compare::FlipStats s = compare::flipStats(map);
    EXPECT_FLOAT_EQ(float(s.weightedQuartile1), 0.2f);
    EXPECT_FLOAT_EQ(float(s.weightedMedian), 0.3f);
    EXPECT_FLOAT_EQ(float(s.weightedQuartile3), 0.4f);
    EXPECT_FLOAT_EQ(float(s.mean), 0.25f);
    EXPECT_FLOAT_EQ(float(s.min), 0.1f);
    EXPECT_FLOAT_EQ(float(s.max), 0.4f);
    // A mask leaves pixels out.
    const std::vector<std::uint8_t> mask = {1, 0, 1, 0};
    const compare::FlipStats m = compare::flipStats(map, mask);
    EXPECT_EQ(m.pixels, 2u);
    EXPECT_FLOAT_EQ(float(m.mean), 0.35f);
    EXPECT_FLOAT_EQ(float(m.weightedMedian), 0.4f);  // 0.3 is not over 0.35
    // Many values in one bucket and in many: the same as a full sort.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> big(5000);
    for (float& v : big) v = u(rng) * u(rng);
    std::vector<float> sorted = big;
    std::sort(sorted.begin(), sorted.end());
    double total = 0;
    for (float v : sorted) total += v;
    for (double p : {0.1, 0.5, 0.9, 0.99}) {
        double running = 0;
        float expected = 0;
        for (float v : sorted)
            if ((running += v) > p * total) {
                expected = v;
                break;
            }
        EXPECT_EQ(compare::flipWeightedPercentile(big, p), expected) << p;
    }
}

TEST(Flip, ExposureRangeIsFromTheReferencesLuminance) {
    // Luminance 1 everywhere: start = stop = log2(x), x the exposed value
    // ACES maps to 0.85.
    const compare::FlipExposureRange r =
        compare::flipExposureRange(uniform(10, 10, {1, 1, 1}), compare::ToneMapper::Aces);
    EXPECT_FLOAT_EQ(r.start, r.stop);
    EXPECT_FALSE(r.medianOfPositive);
    // ACES: (0.9036 x^2 + 0.018 x) / (0.8748 x^2 + 0.354 x + 0.14) = 0.85.
    const double x = std::exp2(double(r.start));
    const double aces = (0.9036 * x * x + 0.018 * x) / (0.8748 * x * x + 0.354 * x + 0.14);
    EXPECT_NEAR(aces, 0.85, 1e-5);
    // Reinhard's range: x / (1 + x) = 0.85.
    const compare::FlipExposureRange rr =
        compare::flipExposureRange(uniform(10, 10, {1, 1, 1}), compare::ToneMapper::Reinhard);
    EXPECT_NEAR(std::exp2(double(rr.start)), 0.85 / 0.15, 1e-4);
    // Luminances 0 (most pixels), 0.5 and 2: the median of the lit pixels.
    Frame f = uniform(10, 10, {0, 0, 0});
    f.rgba[0] = glm::vec4(2, 2, 2, 1);
    f.rgba[1] = glm::vec4(0.5f, 0.5f, 0.5f, 1);
    f.rgba[2] = glm::vec4(0.5f, 0.5f, 0.5f, 1);
    const compare::FlipExposureRange z = compare::flipExposureRange(f, compare::ToneMapper::Aces);
    EXPECT_TRUE(z.medianOfPositive);
    EXPECT_NEAR(z.stop - z.start, 2.0, 1e-5);  // log2(2 / 0.5)
    EXPECT_EQ(compare::flipExposureCount(z.start, z.stop), 2);
    EXPECT_EQ(compare::flipExposureCount(-3.2f, 4.1f), 8);
}

TEST(Flip, HdrIsTheLargestLdrFlipOverTheExposures) {
    const Frame a = noise(40, 30, 4, 4.0f), b = noise(40, 30, 5, 4.0f);
    FlipOptions o;
    o.hdr = true;
    o.startExposure = -2.0f;
    o.stopExposure = 1.0f;
    o.exposures = 4;
    o.exposureMap = true;
    const FlipResult hdr = flipFrames(a, b, o);
    EXPECT_EQ(hdr.exposures, 4);
    std::vector<float> largest(a.pixelCount(), 0.0f);
    for (int i = 0; i < 4; ++i) {
        // Exposure i alone, as a one-exposure range reached by two equal ends.
        FlipOptions one = o;
        one.startExposure = one.stopExposure = -2.0f + float(i);
        one.exposures = 2;
        const FlipResult r = flipFrames(a, b, one);
        for (std::size_t p = 0; p < largest.size(); ++p)
            largest[p] = std::max(largest[p], r.map[p]);
    }
    EXPECT_EQ(hdr.map, largest);
    for (float e : hdr.exposureMap) {
        const float i = e * 3.0f;
        EXPECT_NEAR(i, std::round(i), 1e-5);
    }
}

TEST(Flip, BadOptionsAreUsageErrors) {
    const Frame a = uniform(4, 4, {0, 0, 0});
    auto code = [&](const FlipOptions& o, const Frame& b) {
        try {
            flipFrames(a, b, o);
        } catch (const Error& e) {
            return int(e.code());
        }
        return 0;
    };
    FlipOptions o;
    EXPECT_EQ(code(o, uniform(5, 4, {0, 0, 0})), int(ExitCode::SizeMismatch));
    o.ppd = -1;
    EXPECT_EQ(code(o, a), int(ExitCode::Usage));
    o = {};
    o.hdr = true;
    o.startExposure = 2.0f;
    o.stopExposure = 1.0f;
    EXPECT_EQ(code(o, a), int(ExitCode::Usage));
    o.stopExposure = 3.0f;
    o.exposures = 1;
    EXPECT_EQ(code(o, a), int(ExitCode::Usage));
    compare::FlipRule rule;
    for (const char* bad : {"50", "x:0.1", "50:y", "150:0.1", "50:2", "-1:0.5", ":"}) {
        try {
            compare::parseFlipPercentileRule(bad, rule);
            ADD_FAILURE() << bad;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::Usage) << bad;
        }
    }
    compare::parseFlipPercentileRule("99.5:0.25", rule);
    EXPECT_EQ(rule.percentile, 99.5);
    EXPECT_EQ(rule.percentileThreshold, 0.25);
}

TEST(Flip, MapColoursAreMagmaIn256Steps) {
    FlipResult r;
    r.width = 3;
    r.height = 1;
    r.map = {0.0f, 0.5f, 1.0f};
    const compare::RgbImage image = compare::renderFlipMap(r);
    EXPECT_EQ(image.at(0, 0), (compare::RgbImage::Colour{0, 0, 4}));
    EXPECT_EQ(image.at(1, 0), (compare::RgbImage::Colour{183, 55, 121}));  // step 128
    EXPECT_EQ(image.at(2, 0), (compare::RgbImage::Colour{252, 253, 191}));
}

TEST(Flip, RegionsGetTheirMeanAndMax) {
    const std::vector<float> map = {0.1f, 0.2f, 0.6f, 0.0f};
    const std::vector<compare::Region> regions = {
        compare::Region::Interior, compare::Region::Interior, compare::Region::Silhouette,
        compare::Region::Interior};
    const auto r = compare::flipByRegion(map, regions);
    const auto& interior = r[std::size_t(compare::Region::Interior)];
    EXPECT_EQ(interior.pixels, 3u);
    EXPECT_NEAR(interior.mean, 0.1, 1e-7);
    EXPECT_FLOAT_EQ(float(interior.max), 0.2f);
    EXPECT_EQ(r[std::size_t(compare::Region::Silhouette)].pixels, 1u);
    EXPECT_EQ(r[std::size_t(compare::Region::Background)].pixels, 0u);
}

// What NVIDIA's reference tool printed for a pair in tests/data/flip/.
struct ReferenceFigures {
    double mean, weightedMedian, quartile1, quartile3, max;
};

void expectReference(const FlipResult& r, const ReferenceFigures& f) {
    // The tool prints 6 decimals; mean to 1e-4, max to 1e-3 (issue 31), the
    // percentiles to the tool's float sums.
    EXPECT_NEAR(r.stats.mean, f.mean, 1e-4);
    EXPECT_NEAR(r.stats.max, f.max, 1e-3);
    EXPECT_NEAR(r.stats.weightedMedian, f.weightedMedian, 1e-3);
    EXPECT_NEAR(r.stats.weightedQuartile1, f.quartile1, 1e-3);
    EXPECT_NEAR(r.stats.weightedQuartile3, f.quartile3, 1e-3);
    EXPECT_EQ(r.stats.min, 0.0);
}

FlipResult flipFiles(const std::string& a, const std::string& b, FlipOptions o = {}) {
    const compare::ImageFile ref = compare::readImageFile(kData + a);
    const compare::ImageFile test = compare::readImageFile(kData + b);
    o.hdr = ref.floatColour || test.floatColour;
    return flipFrames(ref.frame, test.frame, o);
}

// Our map against the reference tool's PNG: within 3/255 per channel.
void expectMap(const FlipResult& r, const std::string& referenceMap) {
    const compare::RgbImage ours = compare::renderFlipMap(r);
    const Frame theirs = readFrame(kData + referenceMap);
    ASSERT_EQ(theirs.width, ours.width);
    ASSERT_EQ(theirs.height, ours.height);
    int worst = 0;
    for (int y = 0; y < ours.height; ++y)
        for (int x = 0; x < ours.width; ++x)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(int(ours.at(x, y)[std::size_t(c)]) -
                                                 int(srgbByte(theirs.at(x, y)[c]))));
    EXPECT_LE(worst, 3);
}

// The pair, made with the project's ray tracer (scenes/sphere-point.json):
//   shadediff render sphere-point --size 256x192 --shading exact -o sphere-exact.png
//   shadediff render sphere-point --size 256x192 --shading gouraud -o sphere-gouraud.png
// The figures and the map, from NVlabs/flip's C++ tool (v1.6, commit 1eb247c,
// g++ -O3 -fopenmp src/cpp/tool/FLIP-tool.cpp):
//   flip -r sphere-exact.png -t sphere-gouraud.png -b reference-map-sphere-ldr
TEST(Flip, LdrAgreesWithTheReferenceTool) {
    const FlipResult r = flipFiles("sphere-exact.png", "sphere-gouraud.png");
    EXPECT_FALSE(r.hdr);
    EXPECT_EQ(std::lround(r.ppd), 67);
    expectReference(r, {0.026070, 0.070493, 0.031535, 0.186956, 0.690807});
    expectMap(r, "reference-map-sphere-ldr.png");
    // flip -r sphere-exact.png -t sphere-gouraud.png -ppd 30 --no-error-map
    FlipOptions o;
    o.ppd = 30;
    expectReference(flipFiles("sphere-exact.png", "sphere-gouraud.png", o),
                    {0.024266, 0.070318, 0.032554, 0.206839, 0.778805});
}

// The pair (scenes/cornell-box.json: its walls cover the frame, so the
// median luminance is not 0 and the reference tool's exposure range is
// defined), R G B as half:
//   shadediff render cornell-box --size 160x120 --shading exact -o e.exr
//   shadediff render cornell-box --size 160x120 --shading gouraud -o g.exr
//   oiiotool e.exr --ch R,G,B -d half --compression zip -o cornell-exact.exr
//   oiiotool g.exr --ch R,G,B -d half --compression zip -o cornell-gouraud.exr
// Then, with the reference tool as above:
//   flip -r cornell-exact.exr -t cornell-gouraud.exr -b reference-map-cornell-hdr
//   (ACES, start -4.9601, stop 4.5942, 10 exposures)
TEST(Flip, HdrAgreesWithTheReferenceTool) {
    const FlipResult r = flipFiles("cornell-exact.exr", "cornell-gouraud.exr");
    EXPECT_TRUE(r.hdr);
    EXPECT_EQ(r.toneMapper, compare::ToneMapper::Aces);
    EXPECT_NEAR(r.startExposure, -4.9601, 1e-4);
    EXPECT_NEAR(r.stopExposure, 4.5942, 1e-4);
    EXPECT_EQ(r.exposures, 10);
    EXPECT_FALSE(r.medianOfPositive);
    expectReference(r, {0.286727, 0.534803, 0.344092, 0.680138, 0.981209});
    expectMap(r, "reference-map-cornell-hdr.png");
}

// The published pair of gfx-rs/nv-flip-rs (tests/data/flip/README.md): its
// README gives mean 0.133285 at 67 ppd from an older reference CLI; NVlabs'
// current tool prints 0.133276. The map is the one published beside it.
TEST(Flip, PublishedTreePairAgreesWithTheReferenceTool) {
    const FlipResult r = flipFiles("tree-ref.png", "tree-test.png");
    EXPECT_FALSE(r.hdr);
    EXPECT_NEAR(r.stats.mean, 0.133276, 1e-4);
    EXPECT_NEAR(r.stats.mean, 0.133285, 1e-4);
    expectMap(r, "tree-map-nv-flip-rs.png");
}

TEST(Flip, HdrToneMappersAgreeWithTheReferenceTool) {
    // flip -r cornell-exact.exr -t cornell-gouraud.exr -tm hable -cstart -2 -cstop 3 -n 4
    FlipOptions hable;
    hable.toneMapper = compare::ToneMapper::Hable;
    hable.startExposure = -2.0f;
    hable.stopExposure = 3.0f;
    hable.exposures = 4;
    expectReference(flipFiles("cornell-exact.exr", "cornell-gouraud.exr", hable),
                    {0.233975, 0.440605, 0.279028, 0.579412, 0.971560});
    // flip -r cornell-exact.exr -t cornell-gouraud.exr -tm reinhard
    // (start -3.5409, stop 6.0134, 10 exposures)
    FlipOptions reinhard;
    reinhard.toneMapper = compare::ToneMapper::Reinhard;
    const FlipResult r = flipFiles("cornell-exact.exr", "cornell-gouraud.exr", reinhard);
    EXPECT_NEAR(r.startExposure, -3.5409, 1e-4);
    EXPECT_NEAR(r.stopExposure, 6.0134, 1e-4);
    EXPECT_EQ(r.exposures, 10);
    expectReference(r, {0.240956, 0.458619, 0.280158, 0.619375, 0.967804});
}

// ---- shadediff compare --flip, as a process -----------------------------

using testing_support::shell;

testing_support::Process cli(const std::string& args) {
    return shell(std::string(SHADEDIFF_CLI) + " " + args);
}

nlohmann::json validatedJson(const std::string& path) {
    std::ifstream in(path);
    const nlohmann::json doc = nlohmann::json::parse(in);
    EXPECT_EQ(testing_support::compareSchemaErrors(doc), "");
    return doc;
}

TEST(FlipCli, LdrFiguresMapAndJson) {
    testing::TempDir dir("flip");
    const std::string json = dir.file("f.json"), map = dir.file("f.png");
    const auto p = cli("compare " + kData + "sphere-exact.png " + kData +
                       "sphere-gouraud.png --flip --json " + json + " --flip-map " + map);
    EXPECT_EQ(p.code, 2) << p.out;  // the per-channel rule's default thresholds fail
    EXPECT_NE(p.out.find("FLIP        LDR, 67.02 pixels per degree"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("mean 0.026070"), std::string::npos) << p.out;
    const nlohmann::json j = validatedJson(json);
    const nlohmann::json& f = j["flip"];
    EXPECT_EQ(f["mode"], "ldr");
    EXPECT_NEAR(f["mean"].get<double>(), 0.026070, 1e-4);
    EXPECT_NEAR(f["max"].get<double>(), 0.690807, 1e-3);
    EXPECT_NEAR(f["weighted_median"].get<double>(), 0.070493, 1e-3);
    EXPECT_NEAR(f["weighted_quartiles"][0].get<double>(), 0.031535, 1e-3);
    EXPECT_NEAR(f["weighted_quartiles"][1].get<double>(), 0.186956, 1e-3);
    EXPECT_NEAR(f["ppd"].get<double>(), 67.0206, 1e-3);
    EXPECT_FALSE(f.contains("start_exposure"));
    EXPECT_TRUE(f["regions"].is_null());  // PNGs carry no ids
    EXPECT_EQ(f["map"]["path"], map);
    EXPECT_FALSE(f["failed"].get<bool>());
    // The map is the reference tool's to 3/255.
    const Frame ours = readFrame(map), theirs = readFrame(kData + "reference-map-sphere-ldr.png");
    ASSERT_EQ(ours.pixelCount(), theirs.pixelCount());
    int worst = 0;
    for (std::size_t i = 0; i < ours.pixelCount(); ++i)
        for (int c = 0; c < 3; ++c)
            worst = std::max(
                worst, std::abs(int(srgbByte(ours.rgba[i][c])) - int(srgbByte(theirs.rgba[i][c]))));
    EXPECT_LE(worst, 3);
}

TEST(FlipCli, PassRuleExitCodes) {
    // --fail 1: the per-channel rule passes, so the exit code is FLIP's.
    const std::string pair = "compare " + kData + "sphere-exact.png " + kData +
                             "sphere-gouraud.png -q --fail 1 --warn 1 ";
    EXPECT_EQ(cli(pair + "--fail-flip-mean 0.5").code, 0);
    EXPECT_EQ(cli(pair + "--fail-flip-mean 0.01").code, 2);          // mean 0.026
    EXPECT_EQ(cli(pair + "--fail-flip-percentile 50:0.1").code, 0);  // weighted median 0.070
    EXPECT_EQ(cli(pair + "--fail-flip-percentile 50:0.05").code, 2);
    EXPECT_EQ(cli(pair + "--fail-flip-mean 2").code, 64);
    EXPECT_EQ(cli(pair + "--fail-flip-mean -1").code, 64);
    const auto bad = cli(pair + "--fail-flip-percentile 150:0.1");
    EXPECT_EQ(bad.code, 64);
    EXPECT_NE(bad.out.find("--fail-flip-percentile: '150:0.1': the percentile must be in [0, 100]"),
              std::string::npos)
        << bad.out;
    EXPECT_EQ(cli(pair + "--fail-flip-percentile 50").code, 64);
    EXPECT_EQ(cli(pair + "--flip --ppd 0").code, 64);
    EXPECT_EQ(cli(pair + "--flip --flip-exposures 1").code, 64);
    EXPECT_EQ(cli(pair + "--flip --flip-tonemapper filmic").code, 64);
}

// shadediff's own EXRs (every AOV channel), rendered here: HDR-FLIP, with
// regions from the ids. The reference tool on the same two files:
//   shadediff render sphere-point --size 256x192 --shading exact -o a.exr
//   shadediff render sphere-point --size 256x192 --shading gouraud -o b.exr
//   flip -r a.exr -t b.exr -tm hable
//   (start 1.5274, stop 4.9071, 4 exposures; mean 0.027284, max 0.467053)
TEST(FlipCli, HdrWithRegions) {
    testing::TempDir dir("flip");
    const std::string a = dir.file("a.exr"), b = dir.file("b.exr"), json = dir.file("f.json");
    ASSERT_EQ(cli("render sphere-point --size 256x192 --shading exact -o " + a).code, 0);
    ASSERT_EQ(cli("render sphere-point --size 256x192 --shading gouraud -o " + b).code, 0);
    const auto p = cli("compare " + a + " " + b + " --flip --flip-tonemapper Hable --json " + json);
    EXPECT_EQ(p.code, 2) << p.out;
    const nlohmann::json j = validatedJson(json);
    const nlohmann::json& f = j["flip"];
    EXPECT_EQ(f["mode"], "hdr");
    EXPECT_EQ(f["tone_mapper"], "hable");
    EXPECT_FALSE(f["median_of_positive"].get<bool>());  // the background is 0.02, not black
    EXPECT_NEAR(f["start_exposure"].get<double>(), 1.5274, 1e-4);
    EXPECT_NEAR(f["stop_exposure"].get<double>(), 4.9071, 1e-4);
    EXPECT_EQ(f["exposures"].get<int>(), 4);
    EXPECT_NEAR(f["mean"].get<double>(), 0.027284, 1e-4);
    EXPECT_NEAR(f["max"].get<double>(), 0.467053, 1e-3);
    ASSERT_TRUE(f["regions"].is_object());
    std::uint64_t pixels = 0;
    for (const auto& [name, region] : f["regions"].items())
        pixels += region["pixels"].get<std::uint64_t>();
    EXPECT_EQ(pixels, 256u * 192u);
    EXPECT_GT(f["regions"]["interior"]["mean"].get<double>(), 0.0);
    // The filters spread the sphere's error a little into the background.
    EXPECT_LT(f["regions"]["background"]["mean"].get<double>(),
              f["regions"]["interior"]["mean"].get<double>());
}

}  // namespace
}  // namespace shadediff
