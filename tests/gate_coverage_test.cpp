// The gates of run and suite fail when the reference (or the twin, or a
// golden) misses an object the test draws, or the reverse (issue 36: a
// triangle at 1e13 that the ray tracer missed and the rasterizer drew
// passed run's interior gate). The corpus cases: tests/corpus.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "src/image/frame.h"

namespace {

namespace fs = std::filesystem;

const std::string kCorpus = std::string(SHADEDIFF_SOURCE_DIR) + "/tests/corpus";

struct Outcome {
    int code = -1;
    std::string output;  // stdout and stderr
};

Outcome shadediff(const std::string& args) {
    FILE* p =
        popen(("timeout 60 " + std::string(SHADEDIFF_CLI) + " " + args + " 2>&1").c_str(), "r");
    Outcome o;
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) o.output.append(buf.data(), n);
    const int status = pclose(p);
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return o;
}

class TempFolder {
public:
    explicit TempFolder(const std::string& name)
        : path_(fs::temp_directory_path() / (name + "_" + std::to_string(getpid()))) {
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempFolder() { fs::remove_all(path_); }
    std::string operator/(const std::string& name) const { return (path_ / name).string(); }

private:
    fs::path path_;
};

// Pixels per object id of an EXR the run wrote.
std::map<std::uint32_t, std::uint64_t> objectPixels(const std::string& exr) {
    const shadediff::Frame f = shadediff::readFrame(exr);
    std::map<std::uint32_t, std::uint64_t> n;
    for (std::uint32_t id : f.objectId)
        if (id != shadediff::kNoHit) ++n[id];
    return n;
}

// A suite case whose golden draws nothing (background only, with ids) while
// the render draws a sphere on a floor: both objects are named, the case
// fails (exit 2), though its interior (both background) would have passed.
TEST(CoverageGate, ACaseWhoseGoldenDrawsNothingFails) {
    TempFolder out("shadediff_gate_suite");
    fs::copy_file(kCorpus + "/suite-golden-draws-nothing.json", out / "suite.json");
    const Outcome golden =
        shadediff("render " + kCorpus + "/scene-looks-away.json --renderer raster -o " +
                  out / "golden-draws-nothing.exr");
    ASSERT_EQ(golden.code, 0) << golden.output;
    ASSERT_TRUE(objectPixels(out / "golden-draws-nothing.exr").empty());
    const Outcome suite = shadediff("suite " + out / "suite.json" + " -o " + out / "run");
    EXPECT_EQ(suite.code, 2) << suite.output;
    std::ifstream in(out / "run/suite.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    const nlohmann::json& c = j.at("cases").at(0);
    EXPECT_EQ(c.at("status"), "fail") << c.dump();
    const std::string message = c.at("message");
    EXPECT_NE(message.find("object \"ball\" covers "), std::string::npos) << message;
    EXPECT_NE(message.find(" of 768 pixels ("), std::string::npos) << message;
    EXPECT_NE(message.find("in the test and none in the reference"), std::string::npos) << message;
    EXPECT_NE(message.find("object \"floor\" covers"), std::string::npos) << message;
}

// run on a triangle at 1e13: wherever the raster image draws the object and
// the reference or the twin does not (or the reverse), the gate fails and
// says so; where all draw it, nothing is said. Checked against the images
// the run wrote, so the test holds however the ray tracer's precision fares.
TEST(CoverageGate, RunFailsWhereTheReferenceOrTheTwinMissesTheModel) {
    TempFolder out("shadediff_gate_run");
    const Outcome run =
        shadediff("run " + kCorpus + "/ply-coordinates-1e13.ply --size 96x72 --modes phong -o " +
                  out / "run");
    std::ifstream in(out / "run/run.json");
    ASSERT_TRUE(in) << run.output;
    const nlohmann::json gate = nlohmann::json::parse(in).at("modes").at(0).at("gate");
    const auto raster = objectPixels(out / "run/raster-phong.exr");
    ASSERT_FALSE(raster.empty()) << "the rasterizer draws the triangle";
    bool anyGap = false;
    for (const char* other : {"reference", "twin-phong"}) {
        const bool missed = objectPixels(out / ("run/" + std::string(other) + ".exr")).empty();
        anyGap |= missed;
        bool named = false;
        for (const std::string s : gate.at("coverage_gaps"))
            named |= s.find("in raster-phong.exr and none in " + std::string(other) + ".exr") !=
                     std::string::npos;
        EXPECT_EQ(named, missed) << other << ": " << gate.dump();
        if (missed)
            EXPECT_NE(
                run.output.find("shadediff: run: phong: object \"ply-coordinates-1e13\" covers"),
                std::string::npos)
                << run.output;
    }
    if (anyGap) EXPECT_EQ(run.code, 2) << run.output;
}

// And the ray tracer does draw it: Embree meets the scene in a space scaled
// by a power of two (raytrace/raytracer.cpp, embreeScale), where its float
// test does not overflow, so the reference covers the pixels the raster
// image covers (the same pixel centres) and the run passes.
TEST(CoverageGate, TheReferenceDrawsATriangleAt1e13AsTheRasterizerDoes) {
    TempFolder out("shadediff_gate_1e13");
    const Outcome run =
        shadediff("run " + kCorpus + "/ply-coordinates-1e13.ply --size 96x72 --modes phong -o " +
                  out / "run");
    EXPECT_EQ(run.code, 0) << run.output;
    const auto raster = objectPixels(out / "run/raster-phong.exr");
    const auto reference = objectPixels(out / "run/reference.exr");
    ASSERT_EQ(raster.size(), 1u);
    ASSERT_EQ(reference.size(), 1u) << "the reference misses the triangle";
    const double a = double(raster.begin()->second), b = double(reference.begin()->second);
    EXPECT_LE(std::abs(a - b), 0.01 * a) << a << " raster pixels, " << b << " reference pixels";
}

}  // namespace
