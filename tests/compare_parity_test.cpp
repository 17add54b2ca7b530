// `shadediff compare` as idiff users expect it (issue 17): the float
// difference image, the heatmap at the input's size, idiff's flag spellings
// and meanings (checked against /usr/bin/idiff itself where it writes or
// counts something), channel choice, a user mask, several TEST images in one
// call, the perceptual metric and --quiet.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>

#include "src/image/frame.h"
#include "tests/shell.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using testing_support::Process;
using testing_support::shell;

constexpr const char* kIdiff = "/usr/bin/idiff";

Process compare(const std::string& args) {
    return shell(std::string(SHADEDIFF_CLI) + " compare " + args);
}

// A fresh folder under the system's temp folder, removed with its contents.
struct TempDir : testing::TempDir {
    TempDir() : testing::TempDir("parity") {}
};

nlohmann::json readJson(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

// Every channel of every pixel of an image file, as OIIO reads it (float).
struct Pixels {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> names;
    std::vector<float> values;
    float at(int x, int y, int c) const {
        return values[(std::size_t(y) * width + x) * channels + c];
    }
    // The value of the channel named `name` (-1: no such channel, a failure).
    float at(int x, int y, const std::string& name) const {
        for (int c = 0; c < channels; ++c)
            if (names[std::size_t(c)] == name) return at(x, y, c);
        ADD_FAILURE() << "no channel " << name;
        return -1.0f;
    }
};

Pixels readPixels(const std::string& path) {
    OIIO::ImageBuf img(path);
    Pixels p;
    if (!img.read(0, 0, true, OIIO::TypeFloat)) {
        ADD_FAILURE() << path << ": " << img.geterror();
        return p;
    }
    p.width = img.spec().width;
    p.height = img.spec().height;
    p.channels = img.spec().nchannels;
    p.names = img.spec().channelnames;
    p.values.resize(std::size_t(p.width) * p.height * p.channels);
    img.get_pixels(img.roi(), OIIO::TypeFloat, p.values.data());
    return p;
}

// 16x8, uniform; the test differs at (3, 2) by +0.1 in G and at (10, 5) by
// -0.25 in A.
void writePair(const TempDir& dir) {
    Frame ref(16, 8);
    std::fill(ref.rgba.begin(), ref.rgba.end(), glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    Frame test = ref;
    test.at(3, 2).g += 0.1f;
    test.at(10, 5).a -= 0.25f;
    writeFrame(ref, dir.file("ref.exr"));
    writeFrame(test, dir.file("test.exr"));
}

std::string pair(const TempDir& dir) { return dir.file("ref.exr") + " " + dir.file("test.exr"); }

TEST(ComparePeer, DiffIsTheFloatDifferenceAtTheInputSize) {
    TempDir dir;
    writePair(dir);
    const Process r = compare(pair(dir) + " --diff " + dir.file("d.exr"));
    EXPECT_EQ(r.code, 2) << r.out;
    const Pixels d = readPixels(dir.file("d.exr"));
    ASSERT_EQ(d.width, 16);
    ASSERT_EQ(d.height, 8);
    ASSERT_EQ(d.channels, 5);               // R G B A and Y (OpenEXR keeps its own channel order)
    const float dg = (0.5f + 0.1f) - 0.5f;  // as the float subtraction gives it
    EXPECT_EQ(d.at(3, 2, "G"), dg);
    EXPECT_NEAR(d.at(3, 2, "Y"), 0.7152f * dg, 1e-7f);  // luminance: G's weight
    EXPECT_EQ(d.at(10, 5, "A"), 0.25f);                 // absolute: the test is lower
    EXPECT_EQ(d.at(10, 5, "Y"), 0.0f);
    double sum = 0;
    for (float v : d.values) sum += v;
    EXPECT_NEAR(sum, dg + 0.7152f * dg + 0.25f, 1e-6);  // zero everywhere else
}

TEST(ComparePeer, DashOIsIdiffsDifferenceImage) {
    // idiff -o writes image1 - image2, -abs its absolute value, -scale times a
    // factor: the same files from both, value for value.
    ASSERT_TRUE(fs::exists(kIdiff)) << kIdiff << " is missing: scripts/setup installs it";
    TempDir dir;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Frame ref(23, 17), test(23, 17);
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        ref.rgba[i] = glm::vec4(u(rng), u(rng), u(rng), u(rng));
        test.rgba[i] = ref.rgba[i] + 0.2f * glm::vec4(u(rng) - 0.5f, u(rng) - 0.5f, 0, 0);
    }
    writeFrame(ref, dir.file("ref.exr"));
    writeFrame(test, dir.file("test.exr"));
    for (const std::string flags : {"", " -abs", " -abs -scale 4", " -scale 0.5"}) {
        shell(std::string(kIdiff) + " " + pair(dir) + " -o " + dir.file("idiff.exr") + flags);
        const Process r = compare(pair(dir) + " -o " + dir.file("ours.exr") + flags);
        EXPECT_EQ(r.code, 2) << flags << ": " << r.out;
        const Pixels theirs = readPixels(dir.file("idiff.exr"));
        const Pixels ours = readPixels(dir.file("ours.exr"));
        ASSERT_EQ(ours.width, theirs.width);
        ASSERT_EQ(ours.channels, theirs.channels) << flags;
        for (std::size_t i = 0; i < ours.values.size(); ++i)
            ASSERT_EQ(ours.values[i], theirs.values[i]) << flags << " at value " << i;
    }
}

TEST(ComparePeer, IdiffSpellingsHaveIdiffsMeanings) {
    TempDir dir;
    writePair(dir);  // pixel errors 0.1 and 0.25: 2 of 128 pixels = 1.56%
    const std::string p = pair(dir);
    EXPECT_EQ(compare(p + " -warn 0.01 -fail 0.5").code, 1);
    EXPECT_EQ(compare(p + " -warn 0.01 -fail 0.05").code, 2);
    EXPECT_EQ(compare(p + " -warn 0.01 -fail 0.05 -failpercent 2").code, 1);
    EXPECT_EQ(compare(p + " -warn 0.01 -fail 0.05 -failpercent 2 -hardfail 0.2").code, 2);
    EXPECT_EQ(compare(p + " -warn 0.01 -warnpercent 2 -fail 0.5").code, 0);
    EXPECT_EQ(compare(p + " -warn 0.01 -warnpercent 2 -hardwarn 0.2 -fail 0.5").code, 1);
    // The same exit codes as idiff's own where some pixel is over -fail.
    // (Where none is, idiff 2.4.7 passes: its -allowfailures check, default
    // 0, comes first, so its warnings are unreachable; docs/compare.md.)
    ASSERT_TRUE(fs::exists(kIdiff)) << kIdiff << " is missing: scripts/setup installs it";
    for (const char* flags :
         {" -warn 0.01 -fail 0.05", " -warn 0.01 -fail 0.05 -failpercent 2",
          " -warn 0.01 -fail 0.05 -failpercent 2 -hardfail 0.2", " -warn 0.3 -fail 0.3"}) {
        EXPECT_EQ(compare(p + flags).code, shell(std::string(kIdiff) + " " + p + flags).code)
            << flags;
    }
    // -od: no difference image when the files are equal.
    EXPECT_EQ(compare(dir.file("ref.exr") + " " + dir.file("ref.exr") + " -o " +
                      dir.file("same.exr") + " -od")
                  .code,
              0);
    EXPECT_FALSE(fs::exists(dir.file("same.exr")));
}

TEST(ComparePeer, HeatmapAtTheInputSizeAndTheScaleBarApart) {
    TempDir dir;
    writePair(dir);
    const Process r = compare(pair(dir) + " --heatmap " + dir.file("h.png") + " --scale-bar " +
                              dir.file("bar.png") + " --json " + dir.file("r.json"));
    EXPECT_EQ(r.code, 2) << r.out;
    const Pixels h = readPixels(dir.file("h.png"));
    EXPECT_EQ(h.width, 16);
    EXPECT_EQ(h.height, 8);
    // The largest error (0.25, at the top of the scale) is the map's brightest.
    const Pixels bar = readPixels(dir.file("bar.png"));
    EXPECT_GE(bar.width, 320);
    EXPECT_GT(bar.height, 0);
    EXPECT_GT(h.at(10, 5, 0) + h.at(10, 5, 1) + h.at(10, 5, 2),
              h.at(3, 2, 0) + h.at(3, 2, 1) + h.at(3, 2, 2));
    const nlohmann::json j = readJson(dir.file("r.json"));
    EXPECT_EQ(j["outputs"]["scale_bar"]["path"], dir.file("bar.png"));
    // --heatmap-bar: the bar under the map, as run's reports show it.
    EXPECT_EQ(compare(pair(dir) + " --heatmap " + dir.file("hb.png") + " --heatmap-bar").code, 2);
    const Pixels hb = readPixels(dir.file("hb.png"));
    EXPECT_EQ(hb.width, 320);
    EXPECT_GT(hb.height, 8);
}

TEST(ComparePeer, ChannelsSelectWhatIsCompared) {
    TempDir dir;
    writePair(dir);
    const std::string p = pair(dir) + " --json " + dir.file("r.json");
    // R, G, B: only the G difference; the alpha one is not looked at.
    EXPECT_EQ(compare(p + " --channels RGB --warn 0.2 --fail 0.2").code, 0);
    nlohmann::json j = readJson(dir.file("r.json"));
    EXPECT_EQ(j["channels"], nlohmann::json({"R", "G", "B"}));
    EXPECT_NEAR(double(j["error"]["max"]["value"]), 0.1, 1e-6);
    // A alone: the mean is over one channel.
    EXPECT_EQ(compare(p + " --channels A --warn 0.2 --fail 0.2").code, 2);
    j = readJson(dir.file("r.json"));
    EXPECT_EQ(j["channels"], nlohmann::json({"A"}));
    EXPECT_NEAR(double(j["error"]["mean"]), 0.25 / 128, 1e-9);
    EXPECT_EQ(j["error"]["max"]["channel"], "A");
    EXPECT_EQ(j["over_fail"]["count"], 1);
    // R,B: neither difference.
    EXPECT_EQ(compare(p + " --channels r,b").code, 0);
    EXPECT_EQ(compare(p + " --channels RGBX").code, 64);
}

TEST(ComparePeer, MaskExcludesThePixelsWhereItIsZero) {
    TempDir dir;
    writePair(dir);
    Frame mask(16, 8);
    std::fill(mask.rgba.begin(), mask.rgba.end(), glm::vec4(1.0f));
    mask.at(10, 5) = glm::vec4(0, 0, 0, 1);  // the alpha difference is not compared
    writeFrame(mask, dir.file("mask.png"));
    const Process r = compare(pair(dir) + " --mask " + dir.file("mask.png") + " --json " +
                              dir.file("r.json") + " -warn 0.01 -fail 0.2");
    EXPECT_EQ(r.code, 1) << r.out;  // 0.1 is left: over warn, under fail
    const nlohmann::json j = readJson(dir.file("r.json"));
    EXPECT_EQ(j["pixels"], 127);
    EXPECT_EQ(j["masked_out"], 1);
    EXPECT_NEAR(double(j["error"]["max"]["value"]), 0.1, 1e-6);
    std::uint64_t causes = 0;
    for (const auto& [name, n] : j["attribution"].items()) causes += n.get<std::uint64_t>();
    EXPECT_EQ(causes, 127u);
    EXPECT_EQ(compare(pair(dir) + " --mask " + dir.file("mask.png") + " --fail 0.3").code, 1);
}

TEST(ComparePeer, SeveralTestsAgainstOneReference) {
    TempDir dir;
    writePair(dir);
    const std::string ref = dir.file("ref.exr");
    const Process r = compare(ref + " " + ref + " " + dir.file("test.exr") + " --json " +
                              dir.file("r.json") + " --heatmap " + dir.file("h.png"));
    EXPECT_EQ(r.code, 2) << r.out;  // the worst verdict
    const nlohmann::json j = readJson(dir.file("r.json"));
    ASSERT_TRUE(j.is_array());
    ASSERT_EQ(j.size(), 2u);
    EXPECT_EQ(j[0]["test"]["label"], ref);
    EXPECT_EQ(j[0]["verdict"], "pass");
    EXPECT_EQ(j[1]["test"]["label"], dir.file("test.exr"));
    EXPECT_EQ(j[1]["verdict"], "fail");
    EXPECT_EQ(j[1]["outputs"]["heatmap"]["path"], dir.file("h-2.png"));
    EXPECT_TRUE(fs::exists(dir.file("h-1.png")));
    EXPECT_TRUE(fs::exists(dir.file("h-2.png")));
    EXPECT_FALSE(fs::exists(dir.file("h.png")));
}

TEST(ComparePeer, QuietPrintsNothing) {
    TempDir dir;
    writePair(dir);
    const Process r = compare(pair(dir) + " -q --json " + dir.file("r.json"));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_TRUE(fs::exists(dir.file("r.json")));
}

long long idiffPerceptualFailures(const std::string& a, const std::string& b) {
    const Process p = shell(std::string(kIdiff) + " -v -p " + a + " " + b);
    std::smatch m;
    if (!std::regex_search(p.out, m,
                           std::regex(R"((\d+) pixels \([^)]*\) failed the perceptual)"))) {
        ADD_FAILURE() << "idiff -p printed no perceptual count:\n" << p.out;
        return -1;
    }
    return std::stoll(m[1]);
}

TEST(ComparePeer, PerceptualAgreesWithIdiffP) {
    ASSERT_TRUE(fs::exists(kIdiff)) << kIdiff << " is missing: scripts/setup installs it";
    TempDir dir;
    // A smooth gradient; the test has a visible grey square. (The square
    // drawn as +0.3 over the gradient instead passes OIIO's metric, in idiff
    // as in shadediff: a count of 0 cannot show agreement.)
    const int w = 96, h = 64;
    Frame ref(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            ref.at(x, y) = glm::vec4(0.2f + 0.5f * x / w, 0.3f, 0.6f - 0.4f * y / h, 1.0f);
    Frame test = ref;
    for (int y = 20; y < 36; ++y)
        for (int x = 40; x < 60; ++x) test.at(x, y) = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    writeFrame(ref, dir.file("ref.exr"));
    writeFrame(test, dir.file("test.exr"));
    const long long theirs = idiffPerceptualFailures(dir.file("ref.exr"), dir.file("test.exr"));
    ASSERT_GT(theirs, 0);
    const Process r = compare(pair(dir) + " -p --json " + dir.file("r.json") +
                              " -warn 1 -fail 1");  // only the perceptual test can fail
    EXPECT_EQ(r.code, 2) << r.out;
    const nlohmann::json j = readJson(dir.file("r.json"));
    EXPECT_EQ(j["perceptual"]["failures"], theirs);
    EXPECT_EQ(j["verdict"], "fail");
    // Allowed by -failpercent, the rule idiff's source states. (idiff 2.4.7
    // itself exits 0 whatever the perceptual count: OIIO issue #4948.)
    const double percent = 100.0 * double(theirs) / (w * h);
    EXPECT_EQ(
        compare(pair(dir) + " -p -warn 1 -fail 1 -failpercent " + std::to_string(percent + 0.1))
            .code,
        0);
    EXPECT_EQ(
        compare(pair(dir) + " -p -warn 1 -fail 1 -failpercent " + std::to_string(percent - 0.1))
            .code,
        2);
}

}  // namespace
}  // namespace shadediff
