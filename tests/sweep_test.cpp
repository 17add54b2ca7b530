// The sweep (pipeline::sweep, in process) end to end, its two errors, its
// outputs (report::writeSweepReport) and its plots; the command line itself
// in a few subprocess tests. Timings are read and printed, never asserted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "compare/figures.h"
#include "pipeline/sweep.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "report/plot.h"
#include "report/sweep_report.h"
#include "src/image/frame.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "tests/regions_plain.h"
#include "tests/shell.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing_support::Process;
using testing_support::shell;

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

// CSV rows as column name -> value.
std::vector<std::map<std::string, std::string>> readCsv(const fs::path& p,
                                                        std::vector<std::string>& header) {
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    header.clear();
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header.push_back(c);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        std::stringstream r(line);
        std::map<std::string, std::string> row;
        std::size_t i = 0;
        for (std::string c; std::getline(r, c, ','); ++i) row[header.at(i)] = c;
        EXPECT_EQ(i, header.size()) << line;
        rows.push_back(row);
    }
    return rows;
}

// One sweep of the sphere scene for the whole suite: gouraud and phong over
// four tessellations, small images, one timed frame each.
class Sweep : public testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("shadediff_sweep_" + std::to_string(getpid()));
        fs::remove_all(dir_);
        pipeline::SweepOptions o;
        o.dir = dir_.string();
        o.width = o.height = 128;
        o.repeat = 1;
        o.referenceSpp = 4;
        o.axes.shading = {Shading::Gouraud, Shading::Phong};
        o.axes.tessellation = {1, 2, 4, 8};
        o.targetError = 0.02;
        try {
            result_ = pipeline::sweep(loadScene("builtin:sphere-point.json"), o);
            report::writeSweepReport(result_, o.dir, "sweep test");
        } catch (const Error& e) {
            error_ = e.what();
        }
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    void SetUp() override {
        if (error_.find("cannot create") != std::string::npos)
            GTEST_SKIP() << "no GL context: " << error_;
        ASSERT_EQ(error_, "");
    }
    static fs::path dir_;
    static pipeline::SweepResult result_;
    static std::string error_;
};
fs::path Sweep::dir_;
pipeline::SweepResult Sweep::result_;
std::string Sweep::error_;

TEST_F(Sweep, WritesTheDocumentedFiles) {
    for (const char* f : {"sweep.csv", "sweep.json", "sweep.svg", "sweep.png",
                          "sweep-convergence.svg", "sweep-convergence.png"})
        EXPECT_TRUE(fs::exists(dir_ / f)) << f;
    std::vector<std::string> header;
    const auto rows = readCsv(dir_ / "sweep.csv", header);
    // The columns docs/sweep.md documents, in its order.
    const std::vector<std::string> documented = {"renderer",
                                                 "shading",
                                                 "reflection",
                                                 "tessellation",
                                                 "msaa",
                                                 "spp",
                                                 "width",
                                                 "height",
                                                 "triangles",
                                                 "setup_ms",
                                                 "frame_ms_median",
                                                 "frame_ms_min",
                                                 "frame_ms_max",
                                                 "peak_rss_mib",
                                                 "rss_growth_mib",
                                                 "rmse",
                                                 "mean_abs",
                                                 "p99",
                                                 "max",
                                                 "percent_over",
                                                 "interior_pixels",
                                                 "interior_rmse",
                                                 "interior_mean_abs",
                                                 "interior_p99",
                                                 "interior_max",
                                                 "interior_percent_over",
                                                 "shading_rmse",
                                                 "shading_max",
                                                 "pareto"};
    EXPECT_EQ(header, documented);
    ASSERT_EQ(rows.size(), 8u);
    for (const auto& r : rows) {
        EXPECT_EQ(r.at("renderer"), "raster");
        EXPECT_EQ(r.at("width"), "128");
        EXPECT_GT(std::stod(r.at("triangles")), 0);
        EXPECT_GT(std::stod(r.at("interior_pixels")), 1000);
        EXPECT_LE(std::stod(r.at("frame_ms_min")), std::stod(r.at("frame_ms_median")));
        EXPECT_LE(std::stod(r.at("frame_ms_median")), std::stod(r.at("frame_ms_max")));
        EXPECT_GT(std::stod(r.at("peak_rss_mib")), 1);
        EXPECT_LE(std::stod(r.at("p99")), std::stod(r.at("max")));
    }
    const json j = json::parse(slurp(dir_ / "sweep.json"));
    EXPECT_EQ(j["schema"], "shadediff-sweep/3");
    ASSERT_EQ(j["configurations"].size(), 8u);
    // Two references, each named for the error it gives: the supersampled one
    // (pixel error) and the exact render at the pixel centres (shading error).
    ASSERT_EQ(j["references"].size(), 2u);
    std::map<std::string, json> byKind;
    for (const json& r : j["references"]) byKind[r["kind"]] = r;
    EXPECT_EQ(byKind["pixel"]["samples"], 4);
    EXPECT_EQ(byKind["shading"]["samples"], 1);
    EXPECT_EQ(byKind["shading"]["positions"], "centre");
    for (const json& r : j["references"])
        EXPECT_TRUE(fs::exists(dir_ / r["file"].get<std::string>()));
    EXPECT_NE(j["errors"]["interior"].get<std::string>().find("shading error"), std::string::npos);
    EXPECT_NE(j["errors"]["error"].get<std::string>().find("pixel error"), std::string::npos);
    // The SVG is a whole document; the PNG is the plot's size.
    const std::string svg = slurp(dir_ / "sweep.svg");
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("Pareto front"), std::string::npos);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    const shadediff::Frame png = shadediff::readFrame((dir_ / "sweep.png").string());
    EXPECT_EQ(png.width, 900);
    EXPECT_EQ(png.height, 560);
    EXPECT_NE(slurp(dir_ / "sweep-convergence.svg").find("gouraud interior (shading), slope -"),
              std::string::npos);
}

// Shading error (same sample positions) falls with tessellation, in the
// interior and over all pixels (silhouettes converge too); pixel error
// (against the supersampled reference) levels off at the sampling floor of
// one sample per pixel, which is why the two are never mixed.
TEST_F(Sweep, ShadingErrorFallsAsTessellationRisesPixelErrorMeetsTheSamplingFloor) {
    const json j = json::parse(slurp(dir_ / "sweep.json"));
    std::map<std::string, std::vector<std::array<double, 4>>> rows;
    for (const json& c : j["configurations"])
        rows[c["shading"]].push_back(
            {c["tessellation"].get<double>(), c["interior"]["rmse"].get<double>(),
             c["shading_error"]["rmse"].get<double>(), c["error"]["rmse"].get<double>()});
    for (const char* mode : {"gouraud", "phong"}) {
        auto& v = rows[mode];
        ASSERT_EQ(v.size(), 4u) << mode;
        std::sort(v.begin(), v.end());
        for (std::size_t i = 1; i < v.size(); ++i) {
            EXPECT_LT(v[i][1], v[i - 1][1]) << mode << " interior at t=" << v[i][0];
            EXPECT_LT(v[i][2], v[i - 1][2]) << mode << " all pixels at t=" << v[i][0];
        }
        // At the finest tessellation the pixel error is mostly sampling:
        // several times the shading error over the same pixels.
        EXPECT_GT(v.back()[3], 3.0 * v.back()[2]) << mode;
    }
    // Second order in the interior over t = 1..8 (measured -1.95 gouraud,
    // -1.99 phong at 128x128).
    for (const json& c : j["convergence"]) {
        EXPECT_EQ(c["points"], 4);
        EXPECT_GT(c["slope_interior_rmse"].get<double>(), -2.4) << c["series"];
        EXPECT_LT(c["slope_interior_rmse"].get<double>(), -1.6) << c["series"];
    }
}

TEST_F(Sweep, TargetErrorPicksTheCheapestConfigurationMeetingIt) {
    const json j = json::parse(slurp(dir_ / "sweep.json"));
    const json& t = j["target"];
    ASSERT_TRUE(t["configuration"].is_number()) << t.dump();
    const json& picked = j["configurations"][t["configuration"].get<std::size_t>()];
    EXPECT_LE(picked["error"]["rmse"].get<double>(), 0.02);
    for (const json& c : j["configurations"])
        if (c["error"]["rmse"].get<double>() <= 0.02) {
            EXPECT_GE(c["frame_ms"]["median"].get<double>(),
                      picked["frame_ms"]["median"].get<double>());
        }
    const std::string line = report::targetLine(result_);
    EXPECT_NE(line.find("x cheaper than the reference"), std::string::npos) << line;
}

TEST_F(Sweep, ReusesTheCachedReferenceAndAnUnmetTargetIsExit2) {
    // The command line, same scene, size and reference options: the cached
    // references are read back.
    Process again = shell(std::string(SHADEDIFF_CLI) +
                          " sweep sphere-point --size 128x128 --repeat 1 --reference-spp 4 "
                          "--vary shading=phong --vary tessellation=1 --target-error 1e-9 -o " +
                          dir_.string() + " 2>&1");
    EXPECT_EQ(again.code, 2) << again.out;
    EXPECT_NE(again.out.find("no configuration meets it"), std::string::npos) << again.out;
    const json j = json::parse(slurp(dir_ / "sweep.json"));
    for (const json& r : j["references"]) EXPECT_TRUE(r["cached"].get<bool>()) << r.dump();
    EXPECT_TRUE(j["target"]["configuration"].is_null());
}

// The timed frames are the method's own: colour only, no AOV target drawn
// into or read back, no AOV written or extra ray cast; the regions' ids and
// depth come from an untimed second pass whose colour is the timed colour
// bit for bit. Raster at 1 and 2 samples (MSAA draws a separate AOV pass),
// the ray tracer at 1 and 4 (off the centre it casts an extra AOV ray).
TEST(SweepInstrument, TheTimedPassComputesNoAovAndItsColourIsTheAovPasss) {
    const fs::path dir =
        fs::temp_directory_path() / ("shadediff_sweep_instrument_" + std::to_string(getpid()));
    fs::remove_all(dir);
    pipeline::SweepOptions o;
    o.dir = dir.string();
    o.width = o.height = 40;
    o.repeat = 1;
    o.referenceSpp = 1;
    o.axes.renderer = {pipeline::Renderer::Raster, pipeline::Renderer::Raytrace};
    o.axes.shading = {Shading::Gouraud, Shading::Phong};
    o.axes.msaa = {1, 2};
    o.axes.spp = {1, 4};
    pipeline::SweepResult r;
    try {
        r = pipeline::sweep(loadScene("builtin:sphere-point.json"), o);
    } catch (const Error& e) {
        fs::remove_all(dir);
        if (std::string(e.what()).find("cannot create") != std::string::npos)
            GTEST_SKIP() << "no GL context: " << e.what();
        throw;
    }
    ASSERT_EQ(r.configs.size(), 8u);
    for (std::size_t i = 0; i < r.configs.size(); ++i) {
        const pipeline::SweepMeasured::Instrument& m = r.measured[i].instrument;
        const std::string name = pipeline::label(r.configs[i]);
        EXPECT_TRUE(m.timedAovTargets.empty()) << name << ": " << m.timedAovTargets.front();
        EXPECT_EQ(m.timedAovValues, 0u) << name;
        EXPECT_TRUE(m.colourIdentical) << name;
        EXPECT_GT(m.aovPassMs, 0.0) << name;
        // The AOV pass's ids and depth reached the comparison: an interior.
        EXPECT_GT(r.measured[i].interior.pixels, 200u) << name;  // 252 of 1600
    }
    fs::remove_all(dir);
}

// The records the test above reads are made, not constant: the passes
// with AOVs report their targets, values and pixels.
TEST(SweepInstrument, PassesWithAovsReportThem) {
    const Scene scene = loadScene("builtin:sphere-point.json");
    raytrace::Options ro;
    ro.width = ro.height = 16;
    ro.render.spp = 4;
    raytrace::Timings t;
    const Frame traced = raytrace::render(scene, ro, &t);
    EXPECT_EQ(t.aovPixels, 256u);
    EXPECT_EQ(t.rays, 256u * 5);
    ro.aovs = false;
    const Frame colour = raytrace::render(scene, ro, &t);
    EXPECT_EQ(t.aovPixels, 0u);
    EXPECT_EQ(t.rays, 256u * 4);
    EXPECT_FALSE(colour.hasIds() || colour.hasDepth() || colour.hasNormal());
    EXPECT_TRUE(traced.hasIds() && traced.hasDepth() && traced.hasNormal());
    EXPECT_EQ(std::memcmp(colour.rgba.data(), traced.rgba.data(), 256 * sizeof(glm::vec4)), 0);
    raster::Options go;
    go.width = go.height = 16;
    go.render = scene.render;
    try {
        raster::Rasterizer every(scene, go);
        every.draw();
        EXPECT_EQ(every.timings().aovTargets, (std::vector<std::string>{"id in alpha", "normal"}));
        EXPECT_EQ(every.timings().aovValuesRead, 256u * 3);
        go.render.msaa = 2;
        go.normals = false;
        raster::Rasterizer msaa(scene, go);
        msaa.draw();
        EXPECT_EQ(msaa.timings().aovTargets, (std::vector<std::string>{"id", "depth"}));
        EXPECT_EQ(msaa.timings().aovValuesRead, 256u * 2);
        go.aovs = false;
        raster::Rasterizer bare(scene, go);
        bare.draw();
        EXPECT_TRUE(bare.timings().aovTargets.empty());
        EXPECT_EQ(bare.timings().aovValuesRead, 0u);
    } catch (const Error& e) {
        if (std::string(e.what()).find("cannot create") != std::string::npos)
            GTEST_SKIP() << "no GL context: " << e.what();
        throw;
    }
}

TEST(SweepConfigs, ExpandInKeyOrderSkipRasterExactAndNormalise) {
    pipeline::SweepAxes axes;
    axes.renderer = {pipeline::Renderer::Raster, pipeline::Renderer::Raytrace};
    axes.shading = {Shading::Phong, Shading::Exact};
    axes.msaa = {1, 4};
    pipeline::SweepConfig base;
    base.width = base.height = 8;
    int skipped = -1;
    const std::vector<pipeline::SweepConfig> c = pipeline::expandSweep(axes, base, skipped);
    // raster phong msaa 1, 4; raster exact x2 skipped; raytrace phong and
    // exact, each once (msaa means nothing to the ray tracer).
    EXPECT_EQ(skipped, 2);
    ASSERT_EQ(c.size(), 4u);
    EXPECT_EQ(pipeline::label(c[0]), "raster phong t=1");
    EXPECT_EQ(pipeline::label(c[1]), "raster phong t=1 msaa=4");
    EXPECT_EQ(pipeline::label(c[2]), "raytrace phong t=1");
    EXPECT_EQ(pipeline::label(c[3]), "raytrace exact t=1");
    EXPECT_EQ(c[3].msaa, 1);
}

TEST(SweepCli, BadVaryIsAUsageError) {
    const std::string cli = std::string(SHADEDIFF_CLI) + " sweep sphere-point -o /tmp/never ";
    for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
             {"--vary tessellation=0", "--vary tessellation: \"0\" is not a positive number"},
             {"--vary colour=red", "unknown key \"colour\""},
             {"--vary shading=toon", "\"toon\" is not one of flat, gouraud, phong, exact"},
             {"--vary reflection=ward",
              "\"ward\" is not one of phong, blinn-phong, cook-torrance, oren-nayar"},
             {"--vary msaa=1.5", "\"1.5\" is not a whole number"},
             {"--vary size=12", "--size: expected WxH"},
             {"--vary shading=flat --vary shading=phong", "--vary shading given twice"},
             {"--vary renderer=raster --vary shading=exact", "the rasterizer has no exact mode"},
         }) {
        Process p = shell(cli + args, true);
        EXPECT_EQ(p.code, 64) << args << ": " << p.out;
        EXPECT_NE(p.out.find(message), std::string::npos) << args << ": " << p.out;
    }
    EXPECT_FALSE(fs::exists("/tmp/never"));
}

TEST(SweepCli, VariesTheReflectionModel) {
    // Ray traced only (no GL needed): one row and one cached reference per model.
    const fs::path dir =
        fs::temp_directory_path() / ("shadediff_sweep_reflection_" + std::to_string(getpid()));
    fs::remove_all(dir);
    Process p = shell(std::string(SHADEDIFF_CLI) +
                      " sweep sphere-point --size 32x32 --repeat 1 --reference-spp 1 "
                      "--vary renderer=raytrace --vary shading=phong "
                      "--vary reflection=cook-torrance,oren-nayar -o " +
                      dir.string());
    ASSERT_EQ(p.code, 0) << p.out;
    std::vector<std::string> header;
    const auto rows = readCsv(dir / "sweep.csv", header);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].at("reflection"), "cook-torrance");
    EXPECT_EQ(rows[1].at("reflection"), "oren-nayar");
    EXPECT_NE(p.out.find("reference pixel 32x32 cook-torrance"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("reference pixel 32x32 oren-nayar"), std::string::npos) << p.out;
    fs::remove_all(dir);
}

TEST(SweepErrors, KnownAnswers) {
    // 4x4 frames, one object everywhere but the last column; the test is
    // brighter by 0.1 in one interior pixel and by 0.5 in one corner.
    shadediff::Frame ref(4, 4), test(4, 4);
    ref.allocateAovs();
    test.allocateAovs();
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            const std::size_t i = ref.index(x, y);
            ref.objectId[i] = test.objectId[i] = x < 3 ? 0 : shadediff::kNoHit;
            ref.rgba[i] = test.rgba[i] = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
        }
    test.at(1, 1) += glm::vec4(0.1f, 0.1f, 0.1f, 0.0f);
    test.at(0, 3) += glm::vec4(0.5f, 0.0f, 0.0f, 0.0f);
    const shadediff::compare::SweepErrors e = shadediff::compare::sweepErrors(ref, test, 0.05);
    EXPECT_EQ(e.all.pixels, 16u);
    EXPECT_NEAR(e.all.max, 0.5, 1e-6);
    EXPECT_NEAR(e.all.meanAbs, (0.3 + 0.5) / 48.0, 1e-6);
    EXPECT_NEAR(e.all.rmse, std::sqrt((3 * 0.01 + 0.25) / 48.0), 1e-6);
    EXPECT_NEAR(e.all.percentOver, 100.0 * 2 / 16, 1e-9);
    EXPECT_NEAR(e.all.p99, 0.5, 1e-6);  // rank ceil(0.99 * 16) = 16: the largest
    // Interior: columns 0 and 1 (neighbours outside the frame do not count;
    // column 2 touches the miss in column 3).
    EXPECT_EQ(e.interior.pixels, 8u);
    EXPECT_NEAR(e.interior.max, 0.5, 1e-6);
    EXPECT_NEAR(e.interior.percentOver, 25.0, 1e-9);
    // A coverage difference takes the pixel and its neighbours out of the interior.
    test.objectId[test.index(0, 0)] = shadediff::kNoHit;
    EXPECT_EQ(shadediff::compare::sweepErrors(ref, test, 0.05).interior.pixels, 4u);
    EXPECT_THROW(shadediff::compare::sweepErrors(ref, shadediff::Frame(2, 2), 0.05),
                 shadediff::Error);
}

// The definition of sweepErrors' figures, pixel by pixel, written plainly:
// what the fast version (compare's regions by rows, a histogram select,
// scratch memory) must reproduce.
shadediff::compare::ErrorFigures plainFigures(const shadediff::Frame& ref,
                                              const shadediff::Frame& test, double threshold,
                                              int channels, bool interiorOnly) {
    shadediff::compare::ErrorFigures f;
    std::vector<float> errors;
    double sumAbs = 0, sumSquared = 0;
    std::uint64_t over = 0;
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            const std::size_t i = ref.index(x, y);
            if (interiorOnly && shadediff::testing_support::plainRegion(ref, test, {}, x, y) !=
                                    shadediff::compare::Region::Interior)
                continue;
            ++f.pixels;
            bool finite = true;
            float e = 0;
            double a = 0, sq = 0;
            for (int c = 0; c < channels; ++c) {
                finite = finite && std::isfinite(ref.rgba[i][c]) && std::isfinite(test.rgba[i][c]);
                const double d = double(test.rgba[i][c] - ref.rgba[i][c]);
                e = std::max(e, float(std::abs(d)));
                a += std::abs(d);
                sq += d * d;
            }
            if (!finite) {
                ++f.nonFinite;
                ++over;
                continue;
            }
            sumAbs += a;
            sumSquared += sq;
            over += e > threshold;
            errors.push_back(e);
        }
    f.rmse = f.meanAbs = f.p99 = f.max = NAN;  // no finite pixel: no figure
    if (!errors.empty()) {
        f.max = *std::max_element(errors.begin(), errors.end());
        const double n = double(errors.size()) * channels;
        f.rmse = std::sqrt(sumSquared / n);
        f.meanAbs = sumAbs / n;
        std::sort(errors.begin(), errors.end());
        const std::size_t rank = std::size_t(std::ceil(0.99 * double(errors.size())));
        f.p99 = errors[std::max<std::size_t>(rank, 1) - 1];
    }
    f.percentOver = f.pixels ? 100.0 * double(over) / double(f.pixels) : NAN;
    return f;
}

void expectSameFigures(const shadediff::compare::ErrorFigures& got,
                       const shadediff::compare::ErrorFigures& want, const std::string& what) {
    EXPECT_EQ(got.pixels, want.pixels) << what;
    EXPECT_EQ(got.nonFinite, want.nonFinite) << what;
    // Figures over no finite pixel are NaN in both.
    auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    EXPECT_PRED2(same, got.p99, want.p99) << what;  // a selected value: exact
    EXPECT_PRED2(same, got.max, want.max) << what;
    EXPECT_PRED2(same, got.percentOver, want.percentOver) << what;
    if (std::isnan(want.rmse)) {
        EXPECT_TRUE(std::isnan(got.rmse) && std::isnan(got.meanAbs)) << what;
        return;
    }
    // Sums in another order: equal to a few ulps of a double (the squares
    // of a pixel are summed in float, as compare does).
    EXPECT_NEAR(got.rmse, want.rmse, 1e-6 * std::max(1e-6, want.rmse)) << what;  // float squares
    EXPECT_NEAR(got.meanAbs, want.meanAbs, 1e-12 * std::max(1.0, want.meanAbs)) << what;
}

TEST(SweepErrors, MatchTheirDefinitionOnRandomFramesWithScratchReused) {
    // Frames of several sizes (a 1-pixel row and column, odd widths) with
    // blobs of objects that differ a little between the frames, errors
    // spread over many binades (and exact zeros), a few NaN and Inf pixels;
    // one scratch reused across every size and channel count, as sweep does.
    std::mt19937 rng(19);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    shadediff::compare::SweepScratch scratch;
    const std::array<std::pair<int, int>, 6> sizes{
        {{1, 1}, {1, 37}, {53, 1}, {64, 48}, {97, 61}, {160, 90}}};
    for (const auto& [w, h] : sizes)
        for (int channels : {3, 4}) {
            shadediff::Frame ref(w, h), test(w, h);
            ref.allocateAovs();
            test.allocateAovs();
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const std::size_t i = ref.index(x, y);
                    const int blob = (x / 7 + y / 5) % 4;  // 3: background
                    ref.objectId[i] = blob == 3 ? shadediff::kNoHit : std::uint32_t(blob);
                    test.objectId[i] = unit(rng) < 0.03f ? shadediff::kNoHit : ref.objectId[i];
                    for (int c = 0; c < 4; ++c) {
                        ref.rgba[i][c] = unit(rng);
                        const float u = unit(rng);
                        // 20% exact zeros, the rest 10^-7 to 10^0
                        test.rgba[i][c] =
                            ref.rgba[i][c] + (u < 0.2f ? 0.0f : std::pow(10.0f, -7.0f * unit(rng)));
                    }
                    // Depth with a jump of 50% every 9 rows (a self-occlusion), jittered
                    // by up to 4% in the test: silhouettes inside objects too.
                    if (ref.objectId[i] != shadediff::kNoHit)
                        ref.depth[i] = 1.0f + 0.005f * float(x) + 0.5f * float((y / 9) % 2);
                    if (test.objectId[i] != shadediff::kNoHit)
                        test.depth[i] = (1.0f + 0.005f * float(x) + 0.5f * float((y / 9) % 2)) *
                                        (unit(rng) < 0.05f ? 1.04f : 1.0f);
                    if (unit(rng) < 0.01f) test.rgba[i][unit(rng) < 0.5f ? 0 : 3] = NAN;
                    if (unit(rng) < 0.005f) ref.rgba[i][1] = INFINITY;
                }
            for (double threshold : {0.0, 0.05, 0.3}) {
                const std::string what = std::to_string(w) + "x" + std::to_string(h) +
                                         " C=" + std::to_string(channels) +
                                         " threshold=" + std::to_string(threshold);
                const shadediff::compare::SweepErrors e =
                    shadediff::compare::sweepErrors(ref, test, threshold, channels, &scratch);
                expectSameFigures(e.all, plainFigures(ref, test, threshold, channels, false),
                                  what + " all");
                expectSameFigures(e.interior, plainFigures(ref, test, threshold, channels, true),
                                  what + " interior");
                const shadediff::compare::SweepErrors fresh =
                    shadediff::compare::sweepErrors(ref, test, threshold, channels);
                EXPECT_EQ(fresh.all.p99, e.all.p99) << what;
                if (!std::isnan(e.interior.rmse)) {
                    EXPECT_EQ(fresh.interior.rmse, e.interior.rmse) << what;
                }
            }
        }
}

TEST(Plot, FitsPowerLawsAndHidesWhatALogAxisCannotShow) {
    std::vector<shadediff::plot::Point> pts;
    for (double x : {1.0, 2.0, 4.0, 8.0}) pts.push_back({x, 3.0 * std::pow(x, -2.0), ""});
    const shadediff::plot::LogLogFit f = shadediff::plot::fitLogLog(pts);
    EXPECT_NEAR(f.slope, -2.0, 1e-12);
    EXPECT_NEAR(f.intercept, std::log10(3.0), 1e-12);
    EXPECT_EQ(f.points, 4);
    EXPECT_TRUE(std::isnan(shadediff::plot::fitLogLog({{1, 1, ""}}).slope));

    shadediff::plot::Plot p;
    p.title = "a < b & c";
    shadediff::plot::Series s;
    s.name = "series";
    s.points = {{1, 0.1, "t=1"}, {2, 0.0, ""}, {4, 0.01, ""}};
    p.series.push_back(s);
    const std::string svg = shadediff::plot::toSvg(p).text;
    EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
    EXPECT_NE(svg.find("1 point(s) not shown"), std::string::npos);
    EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 10, true);
    // librsvg renders it to the stated size.
    const fs::path png = fs::temp_directory_path() / ("shadediff_plot_" + std::to_string(getpid()));
    shadediff::plot::writePlot(p, png.string());
    const shadediff::Frame image = shadediff::readFrame(png.string() + ".png");
    EXPECT_EQ(image.width, p.width);
    EXPECT_EQ(image.height, p.height);
    fs::remove(png.string() + ".png");
    fs::remove(png.string() + ".svg");
}

}  // namespace
}  // namespace shadediff
