// `shadediff compare` as a process: exit codes, error messages, outputs, and
// idiff (openimageio-tools) as a peer on the same files.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>

#include "src/image/frame.h"
#include "tests/shell.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;

constexpr const char* kIdiff = "/usr/bin/idiff";

using shadediff::testing_support::Process;
using shadediff::testing_support::shell;

Process compare(const std::string& args, bool errOnly = false) {
    return shell(std::string(SHADEDIFF_CLI) + " compare " + args, errOnly);
}

class CliTempDir {
public:
    CliTempDir() {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() / ("shadediff-compare-cli-" + std::to_string(::getpid()) +
                                             "-" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~CliTempDir() { fs::remove_all(path_); }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::size_t count() const {
        return std::size_t(std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
    }

private:
    fs::path path_;
};

Frame uniform(int w, int h, glm::vec4 c) {
    Frame f(w, h);
    std::fill(f.rgba.begin(), f.rgba.end(), c);
    return f;
}

// A reference and a test that differs at one pixel by `delta` in G.
void writePair(const CliTempDir& dir, float delta) {
    Frame ref = uniform(16, 8, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    Frame test = ref;
    test.at(3, 2).g += delta;
    writeFrame(ref, dir.file("ref.exr"));
    writeFrame(test, dir.file("test.exr"));
}

std::string lastLine(const std::string& s) {
    const std::size_t end = s.find_last_not_of('\n');
    const std::size_t start = s.rfind('\n', end);
    return s.substr(start == std::string::npos ? 0 : start + 1, end - start);
}

TEST(CliCompare, SizeMismatchIsExit3) {
    CliTempDir dir;
    writeFrame(Frame(8, 8), dir.file("a.exr"));
    writeFrame(Frame(7, 8), dir.file("b.exr"));
    const Process r = compare(dir.file("a.exr") + " " + dir.file("b.exr"), true);
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.out, "shadediff: compare: image sizes differ: reference 8x8, test 7x8\n");
}

TEST(CliCompare, UnreadableIsExit4) {
    CliTempDir dir;
    writeFrame(Frame(8, 8), dir.file("a.exr"));
    Process r = compare(dir.file("a.exr") + " " + dir.file("missing.exr"), true);
    EXPECT_EQ(r.code, 4);
    EXPECT_EQ(r.out,
              "shadediff: compare: cannot read " + dir.file("missing.exr") + ": no such file\n");
    std::ofstream(dir.file("garbage.exr")) << "not an image\n";
    r = compare(dir.file("garbage.exr") + " " + dir.file("a.exr"), true);
    EXPECT_EQ(r.code, 4);
    EXPECT_NE(r.out.find("shadediff: compare: cannot read " + dir.file("garbage.exr")),
              std::string::npos)
        << r.out;
}

TEST(CliCompare, ExitCodeFollowsThePassRule) {
    CliTempDir dir;
    writePair(dir, 0.1f);
    const std::string files = dir.file("ref.exr") + " " + dir.file("test.exr");
    Process r = compare(dir.file("ref.exr") + " " + dir.file("ref.exr"));
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(lastLine(r.out), "PASS");
    r = compare(files);  // idiff's defaults: anything over 1e-6 fails
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(lastLine(r.out), "FAIL");
    EXPECT_NE(r.out.find("max error   0.1 at (3, 2) G"), std::string::npos) << r.out;
    r = compare(files + " --warn 0.01 --fail 0.5");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(lastLine(r.out), "WARN");
    r = compare(files + " --warn 0.01 --fail 0.05 --fail-percent 1");  // 1 of 128 = 0.78%
    EXPECT_EQ(r.code, 1) << r.out;
    r = compare(files + " --warn 0.01 --fail 0.05 --fail-percent 1 --hard-fail 0.09");
    EXPECT_EQ(r.code, 2) << r.out;
    r = compare(files + " --warn 0.01 --warn-percent 1 --fail 0.5");
    EXPECT_EQ(r.code, 0) << r.out;
}

TEST(CliCompare, WritesEveryOutputAndNoTemporaries) {
    CliTempDir dir;
    writePair(dir, 0.1f);
    const Process r =
        compare(dir.file("ref.exr") + " " + dir.file("test.exr") + " --heatmap " +
                dir.file("h.png") + " --side-by-side " + dir.file("s.png") + " --attribution " +
                dir.file("a.png") + " --json " + dir.file("r.json") + " --colormap viridis");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(dir.count(), 6u);  // the two inputs and four outputs, nothing else
    for (const char* name : {"h.png", "s.png", "a.png"}) {
        OIIO::ImageBuf img(dir.file(name));
        ASSERT_TRUE(img.read()) << name << ": " << img.geterror();
        EXPECT_GE(img.spec().width, 16) << name;
    }
    OIIO::ImageBuf heat(dir.file("h.png"));
    ASSERT_TRUE(heat.read());
    EXPECT_EQ(heat.spec().width, 16);  // the input's size: the scale bar is --scale-bar's
    EXPECT_EQ(heat.spec().height, 8);
    std::ifstream in(dir.file("r.json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["schema"], "shadediff-compare/2");
    EXPECT_EQ(j["reference"]["label"], dir.file("ref.exr"));
    EXPECT_EQ(j["error"]["max"]["x"], 3);
    EXPECT_EQ(j["outputs"]["heatmap"]["path"], dir.file("h.png"));
    EXPECT_EQ(j["outputs"]["heatmap"]["colormap"], "viridis");
    EXPECT_EQ(j["outputs"]["attribution_map"]["path"], dir.file("a.png"));
    EXPECT_TRUE(j["regions"].is_null());  // writeFrame's EXRs here have no ids
}

TEST(CliCompare, MasksWhenBothFilesCarryIds) {
    CliTempDir dir;
    Frame ref = uniform(16, 8, glm::vec4(0.1f, 0.1f, 0.1f, 1.0f));
    ref.allocateAovs();
    for (int y = 0; y < 8; ++y)
        for (int x = 4; x < 12; ++x) {
            ref.at(x, y) = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
            ref.objectId[ref.index(x, y)] = 0;
            ref.primitiveId[ref.index(x, y)] = 0;
        }
    Frame test = ref;
    test.at(7, 4).r = 0.8f;  // interior
    writeFrame(ref, dir.file("ref.exr"));
    writeFrame(test, dir.file("test.exr"));
    const Process r =
        compare(dir.file("ref.exr") + " " + dir.file("test.exr") + " --json " + dir.file("r.json"));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("  interior"), std::string::npos) << r.out;
    std::ifstream in(dir.file("r.json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["regions"]["interior"]["pixels"], 6 * 8);
    EXPECT_EQ(j["regions"]["silhouette"]["pixels"], 4 * 8);  // columns 3 4 11 12
    EXPECT_EQ(j["regions"]["rule"]["silhouette_depth"], 0.02);
    EXPECT_EQ(j["regions"]["rule"]["twin"], false);
    EXPECT_EQ(j["schema"], "shadediff-compare/2");
    EXPECT_EQ(j["attribution"]["interpolation"], 1);
}

TEST(CliCompare, BadOutputPathFailsBeforeReadingTheInputs) {
    CliTempDir dir;
    // The inputs do not exist either: the output path is reported, so it was checked first.
    Process r = compare("a.exr b.exr --heatmap " + dir.file("none/h.png"), true);
    EXPECT_EQ(r.code, 4);
    EXPECT_NE(r.out.find("cannot write " + dir.file("none/h.png") + ": no such directory"),
              std::string::npos)
        << r.out;
    r = compare("a.exr b.exr --side-by-side " + dir.file("s.tga"), true);
    EXPECT_EQ(r.code, 64);  // an unknown output format is a usage error
    EXPECT_NE(r.out.find("unknown image format \".tga\""), std::string::npos) << r.out;
    r = compare("a.exr b.exr --json " + dir.file("none/r.json"), true);
    EXPECT_EQ(r.code, 4);
}

TEST(CliCompare, UsageErrorsAreExit64) {
    EXPECT_EQ(compare("a.exr").code, 64);
    EXPECT_EQ(compare("a.exr b.exr --colormap jet").code, 64);
    EXPECT_EQ(compare("a.exr b.exr --fail -1").code, 64);
    EXPECT_EQ(compare("a.exr b.exr --fail-percent 101").code, 64);
    EXPECT_EQ(compare("a.exr b.exr --heatmap-max 0").code, 64);
}

// ---- idiff as a peer --------------------------------------------------------

struct IdiffFigures {
    double mean = NAN, rms = NAN, psnr = NAN, max = NAN;
    int x = -1, y = -1;
    std::string channel;
    long long nwarn = -1, nfail = -1;
};

IdiffFigures runIdiff(const std::string& a, const std::string& b, double warn, double fail) {
    char args[128];
    std::snprintf(args, sizeof args, " -v -warn %.9g -fail %.9g ", warn, fail);
    const Process p = shell(std::string(kIdiff) + args + a + " " + b);
    IdiffFigures f;
    std::smatch m;
    auto number = [&](const char* pattern, double& v) {
        if (std::regex_search(p.out, m, std::regex(pattern))) v = std::stod(m[1]);
    };
    number(R"(Mean error = (\S+))", f.mean);
    number(R"(RMS error = (\S+))", f.rms);
    number(R"(Peak SNR = (\S+))", f.psnr);
    if (std::regex_search(p.out, m,
                          std::regex(R"(Max error  = (\S+) @ \((\d+), (\d+), (\w+)\))"))) {
        f.max = std::stod(m[1]);
        f.x = std::stoi(m[2]);
        f.y = std::stoi(m[3]);
        f.channel = m[4];
    }
    static const std::regex countLine(R"(\n  (\d+) pixels \()");
    std::sregex_iterator it(p.out.begin(), p.out.end(), countLine);
    if (it != std::sregex_iterator()) f.nwarn = std::stoll((*it)[1]), ++it;
    if (it != std::sregex_iterator()) f.nfail = std::stoll((*it)[1]);
    return f;
}

// idiff prints 6 significant digits: agreement to 1e-6 relative, or to half
// a unit of its last printed digit where that is coarser.
void expectMatchesPrinted(double ours, double printed, const char* what) {
    ASSERT_TRUE(std::isfinite(printed)) << what << " not parsed from idiff";
    const double halfUnit = 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(printed))) - 5);
    EXPECT_LE(std::abs(ours - printed), std::max(1e-6 * std::abs(printed), halfUnit * (1 + 1e-9)))
        << what << ": ours " << ours << ", idiff " << printed;
}

// OIIO's ImageBufAlgo::compare, which idiff calls, on the files read as idiff
// reads them (float): full precision, for the 1e-6 relative check.
OIIO::ImageBufAlgo::CompareResults oiioCompare(const std::string& a, const std::string& b,
                                               float warn, float fail) {
    OIIO::ImageBuf A(a), B(b);
    EXPECT_TRUE(A.read(0, 0, true, OIIO::TypeFloat)) << A.geterror();
    EXPECT_TRUE(B.read(0, 0, true, OIIO::TypeFloat)) << B.geterror();
    return OIIO::ImageBufAlgo::compare(A, B, fail, warn);
}

void expectRelative(double ours, double theirs, const char* what) {
    EXPECT_LE(std::abs(ours - theirs), 1e-6 * std::abs(theirs))
        << what << ": ours " << ours << ", OIIO " << theirs;
}

void checkAgainstIdiff(const std::string& a, const std::string& b, double warn, double fail,
                       int channels) {
    ASSERT_TRUE(fs::exists(kIdiff)) << kIdiff << " is missing: scripts/setup installs it";
    const std::string json = a + ".json";
    char args[128];
    std::snprintf(args, sizeof args, " --warn %.9g --fail %.9g --json ", warn, fail);
    const Process p = compare(a + " " + b + args + json);
    ASSERT_TRUE(p.code == 0 || p.code == 1 || p.code == 2) << p.out;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_EQ(j["channels"].size(), std::size_t(channels));
    const double mean = j["error"]["mean"], rms = j["error"]["rms"], psnr = j["error"]["psnr"];
    const double max = j["error"]["max"]["value"];

    const IdiffFigures idiff = runIdiff(a, b, warn, fail);
    expectMatchesPrinted(mean, idiff.mean, "mean");
    expectMatchesPrinted(rms, idiff.rms, "RMS");
    expectMatchesPrinted(psnr, idiff.psnr, "PSNR");
    expectMatchesPrinted(max, idiff.max, "max");
    EXPECT_EQ(j["error"]["max"]["x"], idiff.x);
    EXPECT_EQ(j["error"]["max"]["y"], idiff.y);
    EXPECT_EQ(j["error"]["max"]["channel"], idiff.channel);
    EXPECT_EQ(j["over_warn"]["count"], idiff.nwarn);
    EXPECT_EQ(j["over_fail"]["count"], idiff.nfail);

    // (Its `error` flag is set whenever a pixel fails, in OIIO 2.4: not checked.)
    const auto oiio = oiioCompare(a, b, float(warn), float(fail));
    expectRelative(mean, oiio.meanerror, "mean");
    expectRelative(rms, oiio.rms_error, "RMS");
    expectRelative(psnr, oiio.PSNR, "PSNR");
    expectRelative(max, oiio.maxerror, "max");
}

TEST(IdiffPeer, SameFiguresOnLowDynamicRangeRgba) {
    CliTempDir dir;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Frame ref(97, 61), test(97, 61);
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        ref.rgba[i] = glm::vec4(u(rng), u(rng), u(rng), u(rng));
        test.rgba[i] = ref.rgba[i];
        if (u(rng) < 0.7f) test.rgba[i][int(u(rng) * 3.99f)] += 0.1f * (u(rng) - 0.5f);
    }
    writeFrame(ref, dir.file("ref.exr"));
    writeFrame(test, dir.file("test.exr"));
    checkAgainstIdiff(dir.file("ref.exr"), dir.file("test.exr"), 0.01, 0.03, 4);
}

TEST(IdiffPeer, SameFiguresOnHighDynamicRange) {
    // Values up to 20: PSNR's peak is the largest value, not 1.
    CliTempDir dir;
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Frame ref(64, 64), test(64, 64);
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        ref.rgba[i] = glm::vec4(20 * u(rng) * u(rng), u(rng), 3 * u(rng), 1.0f);
        test.rgba[i] = ref.rgba[i] * (1.0f + 0.02f * (u(rng) - 0.5f));
    }
    writeFrame(ref, dir.file("ref.exr"));
    writeFrame(test, dir.file("test.exr"));
    checkAgainstIdiff(dir.file("ref.exr"), dir.file("test.exr"), 0.05, 0.2, 4);
}

TEST(IdiffPeer, SameFiguresOnRgbFilesWithoutAlpha) {
    // idiff averages over the channels the files hold: 3 here.
    CliTempDir dir;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const int w = 40, h = 30;
    std::vector<float> a(w * h * 3), b(w * h * 3);
    for (std::size_t i = 0; i < a.size(); ++i) {
        a[i] = u(rng);
        b[i] = a[i] + (u(rng) < 0.5f ? 0.0f : 0.05f * (u(rng) - 0.5f));
    }
    for (auto [name, data] : {std::pair{"ref.exr", &a}, std::pair{"test.exr", &b}}) {
        auto out = OIIO::ImageOutput::create(dir.file(name));
        ASSERT_TRUE(out);
        ASSERT_TRUE(out->open(dir.file(name), OIIO::ImageSpec(w, h, 3, OIIO::TypeFloat)));
        ASSERT_TRUE(out->write_image(OIIO::TypeFloat, data->data()));
        ASSERT_TRUE(out->close());
    }
    checkAgainstIdiff(dir.file("ref.exr"), dir.file("test.exr"), 0.001, 0.02, 3);
}

}  // namespace
}  // namespace shadediff
