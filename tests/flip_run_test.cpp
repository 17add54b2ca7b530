// FLIP where run and sweep report a figure (issue 31): `run --flip` (HDR-FLIP
// of each raster mode against the exact reference: ModeRun::flip, run.json's
// vs_reference.flip, the summary's column, the report's map) and sweep's
// flip-mean (against the supersampled reference, computed only when asked
// for). In process, on small built-in scenes; skipped without a GL context.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/run.h"
#include "pipeline/sweep.h"
#include "report/run_report.h"
#include "report/sweep_report.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "tests/compare_schema.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string slurp(const std::string& path) { return testing::readBytes(path); }

// The schema's complaints about the compare document at `path`; empty when it is valid.
std::string schemaErrors(const std::string& path) {
    return shadediff::testing_support::compareSchemaErrors(json::parse(slurp(path)));
}

bool noGl(const Error& e) {
    return std::string(e.what()).find("cannot create") != std::string::npos;
}

// gouraud-highlight at 96x96, gouraud and phong, into `dir`; false when the
// machine has no GL context.
bool runInto(const std::string& dir, bool flip, pipeline::RunResult& r,
             std::vector<double>* progress = nullptr) {
    pipeline::RunOptions o;
    o.dir = dir;
    o.width = o.height = 96;
    o.modes = {Shading::Gouraud, Shading::Phong};
    o.flip = flip;
    if (progress) o.progress = [progress](double f) { progress->push_back(f); };
    try {
        r = pipeline::run(loadScene("builtin:gouraud-highlight.json"), o);
    } catch (const Error& e) {
        if (noGl(e)) return false;
        throw;
    }
    report::writeRunReport(r, dir, flip ? "run --flip" : "run");
    return true;
}

TEST(RunFlip, GivesGouraudALargerFlipThanPhongInRunJsonTheSummaryAndTheReport) {
    testing::TempDir tmp("flip-run");
    const std::string dir = tmp.path("run");
    pipeline::RunResult r;
    std::vector<double> progress;
    if (!runInto(dir, true, r, &progress)) GTEST_SKIP() << "no GL context";
    ASSERT_EQ(r.modes.size(), 2u);
    const pipeline::ModeRun &gouraud = r.modes[0], &phong = r.modes[1];
    ASSERT_TRUE(gouraud.flip && phong.flip);
    // One progress step more per mode: the FLIP.
    pipeline::RunOptions o;
    o.modes = {Shading::Gouraud, Shading::Phong};
    o.flip = true;
    EXPECT_EQ(int(progress.size()), pipeline::runProgressSteps(o) - 1);
    EXPECT_EQ(pipeline::runProgressSteps(o), 3 + 6 * 2);

    // HDR-FLIP of linear frames, over every pixel, the map not kept.
    for (const pipeline::ModeRun* m : {&gouraud, &phong}) {
        const compare::FlipResult& f = m->flip->result;
        EXPECT_TRUE(f.hdr);
        EXPECT_EQ(f.stats.pixels, 96u * 96u);
        EXPECT_TRUE(f.map.empty());
        EXPECT_GE(f.exposures, 2);
        EXPECT_LE(f.stats.mean, f.stats.max);
        EXPECT_TRUE(m->flip->hasRegions);
        EXPECT_EQ(m->flip->map, std::string(toString(m->mode)) + "-vs-reference-flip.png");
        EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / m->flip->map));
    }
    // The missed highlight is what a viewer sees: Gouraud's FLIP is several
    // times Phong's (measured: see the figures printed below).
    const double g = gouraud.flip->result.stats.mean, p = phong.flip->result.stats.mean;
    std::printf("FLIP mean at 96x96: gouraud %.6f, phong %.6f\n", g, p);
    EXPECT_GT(g, 2 * p);
    EXPECT_GT(g, 0.01);
    const auto& gi = gouraud.flip->regions[int(compare::Region::Interior)];
    const auto& pi = phong.flip->regions[int(compare::Region::Interior)];
    ASSERT_GT(gi.pixels, 0u);
    EXPECT_GT(gi.mean, 2 * pi.mean);

    // run.json: vs_reference.flip as compare --flip --json writes it.
    const json run = json::parse(slurp(dir + "/run.json"));
    for (std::size_t i = 0; i < 2; ++i) {
        const json& f = run.at("modes").at(i).at("vs_reference").at("flip");
        const compare::FlipResult& want = r.modes[i].flip->result;
        EXPECT_EQ(f.at("mode"), "hdr");
        EXPECT_DOUBLE_EQ(f.at("mean").get<double>(), want.stats.mean);
        EXPECT_DOUBLE_EQ(f.at("max").get<double>(), want.stats.max);
        EXPECT_DOUBLE_EQ(f.at("weighted_median").get<double>(), want.stats.weightedMedian);
        EXPECT_EQ(f.at("exposures").get<int>(), want.exposures);
        EXPECT_EQ(f.at("tone_mapper"), "aces");
        EXPECT_DOUBLE_EQ(f.at("regions").at("interior").at("mean").get<double>(),
                         r.modes[i].flip->regions[int(compare::Region::Interior)].mean);
        EXPECT_EQ(f.at("map").at("path"), r.modes[i].flip->map);
        EXPECT_FALSE(f.at("failed").get<bool>());
        // No FLIP against the supersampled reference or the twin.
        EXPECT_FALSE(run.at("modes").at(i).at("vs_supersampled").contains("flip"));
        EXPECT_FALSE(run.at("modes").at(i).at("vs_twin").contains("flip"));
        // STEM.json is the same document, valid by compare's schema.
        const std::string stemPath = dir + "/" + r.modes[i].vsReference.stem + ".json";
        const json stem = json::parse(slurp(stemPath));
        EXPECT_EQ(stem.at("flip"), f);
        EXPECT_EQ(schemaErrors(stemPath), "");
    }

    // The summary's column, the report's column and maps.
    const std::string summary = report::runSummary(r);
    EXPECT_NE(summary.find("FLIP mean"), std::string::npos) << summary;
    EXPECT_NE(summary.find(report::formatNumber(g)), std::string::npos) << summary;
    const std::string html = slurp(dir + "/report.html");
    EXPECT_NE(html.find("<th>FLIP mean (HDR)</th>"), std::string::npos);
    EXPECT_NE(html.find("src=\"gouraud-vs-reference-flip.png\""), std::string::npos);
    EXPECT_NE(html.find("src=\"phong-vs-reference-flip.png\""), std::string::npos);
    EXPECT_NE(html.find("<td>" + report::formatNumber(g) + "</td>"), std::string::npos);
}

TEST(RunFlip, WithoutFlipNothingOfFlipIsWritten) {
    testing::TempDir tmp("flip-run-off");
    const std::string dir = tmp.path("run");
    pipeline::RunResult r;
    if (!runInto(dir, false, r)) GTEST_SKIP() << "no GL context";
    for (const pipeline::ModeRun& m : r.modes) EXPECT_FALSE(m.flip);
    const json run = json::parse(slurp(dir + "/run.json"));
    for (const json& m : run.at("modes")) {
        EXPECT_FALSE(m.contains("flip"));
        EXPECT_FALSE(m.at("vs_reference").contains("flip"));
    }
    EXPECT_EQ(report::runSummary(r).find("FLIP"), std::string::npos);
    EXPECT_EQ(slurp(dir + "/report.html").find("FLIP"), std::string::npos);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find("flip"), std::string::npos) << e.path();
    EXPECT_EQ(json::parse(slurp(dir + "/gouraud-vs-reference.json")).count("flip"), 0u);
}

// gouraud-highlight, gouraud and phong at tessellation 1, 64x64.
bool sweepInto(const std::string& dir, pipeline::SweepOptions o, pipeline::SweepResult& r) {
    o.dir = dir;
    o.width = o.height = 64;
    o.repeat = 1;
    o.referenceSpp = 4;
    o.axes.shading = {Shading::Gouraud, Shading::Phong};
    o.axes.tessellation = {1};
    try {
        r = pipeline::sweep(loadScene("builtin:gouraud-highlight.json"), o);
    } catch (const Error& e) {
        if (noGl(e)) return false;
        throw;
    }
    report::writeSweepReport(r, dir, "sweep test");
    return true;
}

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

TEST(SweepFlip, TargetMetricFlipMeanComputesFlipAndPicksTheConfigurationMeetingIt) {
    EXPECT_STREQ(pipeline::toString(pipeline::SweepMetric::FlipMean), "flip-mean");
    EXPECT_EQ(parseEnum("flip-mean", pipeline::kSweepMetrics), pipeline::SweepMetric::FlipMean);
    testing::TempDir tmp("flip-sweep");
    pipeline::SweepOptions o;
    o.targetMetric = pipeline::SweepMetric::FlipMean;
    EXPECT_TRUE(o.wantsFlip());
    // First with a target every configuration meets, to read the figures.
    o.targetError = 1.0;
    pipeline::SweepResult all;
    if (!sweepInto(tmp.path("all"), o, all)) GTEST_SKIP() << "no GL context";
    ASSERT_TRUE(all.flip);
    ASSERT_EQ(all.configs.size(), 2u);
    ASSERT_EQ(all.configs[0].shading, Shading::Gouraud);
    ASSERT_TRUE(all.measured[0].flip && all.measured[1].flip);
    const double g = all.measured[0].flip->mean, p = all.measured[1].flip->mean;
    std::printf("sweep FLIP mean at 64x64: gouraud %.6f, phong %.6f\n", g, p);
    EXPECT_GT(g, 2 * p);
    ASSERT_TRUE(all.target && all.target->best);
    EXPECT_EQ(pipeline::metric(all.measured[0], pipeline::SweepMetric::FlipMean), g);

    // A target between the two: only Phong meets it, whatever the timings.
    o.targetError = std::sqrt(g * p);
    pipeline::SweepResult r;
    ASSERT_TRUE(sweepInto(tmp.path("between"), o, r));
    ASSERT_TRUE(r.target && r.target->best);
    EXPECT_EQ(r.configs[*r.target->best].shading, Shading::Phong);
    EXPECT_EQ(r.target->metric, pipeline::SweepMetric::FlipMean);
    EXPECT_NE(report::targetLine(r).find("target flip-mean <= "), std::string::npos);
    // The FLIP of the same frames against the same reference: the same figures.
    EXPECT_DOUBLE_EQ(r.measured[1].flip->mean, p);

    const std::string csv = slurp(tmp.path("between/sweep.csv"));
    EXPECT_TRUE(firstLine(csv).ends_with(",pareto,flip_mean")) << firstLine(csv);
    std::istringstream rows(csv);
    std::string line;
    std::getline(rows, line);
    for (int i = 0; std::getline(rows, line); ++i) {
        const std::string last = line.substr(line.rfind(',') + 1);
        EXPECT_NEAR(std::stod(last), r.measured[std::size_t(i)].flip->mean, 1e-5) << line;
    }
    const json doc = json::parse(slurp(tmp.path("between/sweep.json")));
    EXPECT_EQ(doc.at("target").at("metric"), "flip-mean");
    EXPECT_EQ(doc.at("target").at("configuration").get<std::size_t>(), *r.target->best);
    EXPECT_TRUE(doc.at("errors").contains("flip"));
    for (std::size_t i = 0; i < 2; ++i)
        EXPECT_DOUBLE_EQ(doc.at("configurations").at(i).at("flip").at("mean").get<double>(),
                         r.measured[i].flip->mean);
    EXPECT_NE(report::sweepTable(r).find("FLIP mean"), std::string::npos);
}

TEST(SweepFlip, FlipFlagComputesItAndWithoutItThereIsNoColumn) {
    testing::TempDir tmp("flip-sweep-off");
    pipeline::SweepOptions o;
    o.axes.shading = {Shading::Phong};
    pipeline::SweepResult off;
    if (!sweepInto(tmp.path("off"), o, off)) GTEST_SKIP() << "no GL context";
    EXPECT_FALSE(off.flip);
    for (const pipeline::SweepMeasured& m : off.measured) EXPECT_FALSE(m.flip);
    EXPECT_TRUE(firstLine(slurp(tmp.path("off/sweep.csv"))).ends_with(",pareto"));
    const json doc = json::parse(slurp(tmp.path("off/sweep.json")));
    EXPECT_FALSE(doc.at("errors").contains("flip"));
    for (const json& c : doc.at("configurations")) EXPECT_FALSE(c.contains("flip"));
    EXPECT_EQ(report::sweepTable(off).find("FLIP"), std::string::npos);
    EXPECT_TRUE(std::isnan(pipeline::metric(off.measured[0], pipeline::SweepMetric::FlipMean)));

    o.flip = true;
    pipeline::SweepResult on;
    ASSERT_TRUE(sweepInto(tmp.path("on"), o, on));
    ASSERT_TRUE(on.flip);
    for (const pipeline::SweepMeasured& m : on.measured) {
        ASSERT_TRUE(m.flip);
        EXPECT_EQ(m.flip->pixels, 64u * 64u);
    }
    EXPECT_TRUE(firstLine(slurp(tmp.path("on/sweep.csv"))).ends_with(",pareto,flip_mean"));
    EXPECT_FALSE(on.target);
}

}  // namespace
}  // namespace shadediff
