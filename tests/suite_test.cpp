// Suites: manifests (defaults, lists, globs, names, errors at FILE:LINE:COL),
// shards (a partition, stable under other cases), runSuite's verdicts and
// figures (a failing case does not stop the others; --jobs 2 gives what
// --jobs 1 gives), goldens (--update creates, keeps, reports changes), and the
// CLI end to end: JUnit checked by xmllint against tests/junit.xsd, shards
// merged into what one run gives, index.html in headless Chromium.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "pipeline/manifest.h"
#include "pipeline/suite.h"
#include "report/suite_report.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "tests/shell.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using pipeline::Manifest;
using pipeline::SuiteCase;
using testing_support::shell;

class SuiteTest : public testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("shadediff_suite_" + std::to_string(getpid()) + "_" +
                testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        const fs::path p = dir_ / name;
        std::ofstream(p) << text;
        return p.string();
    }
    Manifest load(const std::string& text) {
        return pipeline::loadManifest(write("suite.json", text));
    }
    // The error loadManifest throws for `text`, as printed.
    std::string error(const std::string& text) {
        try {
            load(text);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::BadInput);
            return e.what();
        }
        return "no error";
    }
    fs::path dir_;
};

std::vector<std::string> names(const std::vector<SuiteCase>& cases) {
    std::vector<std::string> out;
    for (const SuiteCase& c : cases) out.push_back(c.name);
    return out;
}

TEST_F(SuiteTest, ListsExpandInKeyOrderWithDefaultsAndDistinctNames) {
    const Manifest m = load(R"({"version": 1,
      "defaults": {"scene": "sphere-point", "size": "32x24", "against": "twin"},
      "cases": [
        {"name": "modes", "shading": ["flat", "gouraud", "phong"], "reflection": ["phong", "oren-nayar"]},
        {"name": "{scene}-{shading}-exact", "shading": "gouraud", "against": "exact", "fail": 0.5,
         "mask": "all", "metric": "pixel", "msaa": 4}
      ]})");
    EXPECT_EQ(names(m.cases),
              (std::vector<std::string>{"modes-flat-phong", "modes-flat-oren-nayar",
                                        "modes-gouraud-phong", "modes-gouraud-oren-nayar",
                                        "modes-phong-phong", "modes-phong-oren-nayar",
                                        "sphere-point-gouraud-exact"}));
    const SuiteCase& first = m.cases[0];
    EXPECT_EQ(first.sceneFile, "builtin:sphere-point.json");
    EXPECT_EQ(first.width, 32);
    EXPECT_EQ(first.height, 24);
    EXPECT_EQ(first.against, pipeline::Against::Twin);
    EXPECT_EQ(first.fail, 1e-3);  // a twin's default bound (kDefaultFailTwin)
    EXPECT_EQ(first.line, 4);
    const SuiteCase& last = m.cases.back();
    EXPECT_EQ(last.against, pipeline::Against::Exact);
    EXPECT_EQ(last.metric, pipeline::SuiteMetric::Pixel);
    EXPECT_EQ(last.mask, pipeline::SuiteMask::All);
    EXPECT_EQ(last.msaa, 4);
    EXPECT_EQ(last.fail, 0.5);
    EXPECT_FALSE(last.reflectionSet);
    EXPECT_EQ(last.line, 5);
}

TEST_F(SuiteTest, ExpansionDropsCombinationsThatCannotRun) {
    // raster + exact and a ray tracer against its twin are left out of an
    // expansion; written alone they are errors.
    const Manifest m = load(R"({"version": 1, "cases": [
        {"name": "x", "scene": "sphere-point", "renderer": ["raster", "raytrace"],
         "shading": ["phong", "exact"], "against": "twin"}]})");
    EXPECT_EQ(names(m.cases), (std::vector<std::string>{"x-raster-phong"}));
    EXPECT_NE(error(R"({"version": 1, "cases": [
        {"name": "x", "scene": "sphere-point", "renderer": "raytrace", "against": "twin"}]})")
                  .find("suite.json:2:18: a twin is the ray tracer's copy"),
              std::string::npos);
}

TEST_F(SuiteTest, SceneGlobsMatchBuiltInScenes) {
    const Manifest m = load(R"({"version": 1, "cases": [
        {"name": "t", "scene": "teapot-*", "against": "twin"}]})");
    EXPECT_EQ(names(m.cases), (std::vector<std::string>{"t-teapot-directional", "t-teapot-point",
                                                        "t-teapot-spot"}));
}

TEST_F(SuiteTest, ErrorsNameFileLineAndColumn) {
    EXPECT_NE(error("{\"version\": 1, \"cases\": [\n  {\"name\": \"a\", \"shadin\": \"flat\"}]}")
                  .find("suite.json:2:17: unknown key \"shadin\""),
              std::string::npos);
    EXPECT_NE(error("{\"version\": 1, \"cases\": [\n  {\"name\": \"a\", \"fail\": -1}]}")
                  .find("suite.json:2:25: /cases/0/fail: must be >= 0, got -1"),
              std::string::npos);
    EXPECT_NE(error("{\"version\": 1, \"cases\": [\n  {\"name\": \"a\" \"scene\": 1}]}")
                  .find("suite.json:2:22: invalid JSON"),
              std::string::npos);
    const std::string dup =
        error(R"({"version": 1, "defaults": {"scene": "sphere-point", "against": "twin"},
      "cases": [
        {"name": "a"},
        {"name": "a"}]})");
    EXPECT_NE(dup.find("suite.json:4:18: duplicate case name \"a\" (first at line 3)"),
              std::string::npos)
        << dup;
    EXPECT_NE(error(R"({"version": 1, "cases": [{"name": "a", "scene": "no-such-scene"}]})")
                  .find("no built-in scene \"no-such-scene\""),
              std::string::npos);
    EXPECT_NE(error(R"({"version": 1, "cases": [{"name": "a", "scene": "sphere-point"}]})")
                  .find("a case against exact needs \"fail\""),
              std::string::npos);
    EXPECT_NE(error("{\"version\": 1, \"cases\": [\n  {\"name\": \"a\", \"shading\": [\"fast\"]}]}")
                  .find("suite.json:2:29: /cases/0/shading/0: \"fast\" is not one of \"flat\", "
                        "\"gouraud\", \"phong\", \"exact\""),
              std::string::npos);
    EXPECT_NE(error(R"({"version": 2, "cases": []})").find("unsupported manifest version 2"),
              std::string::npos);
    EXPECT_NE(error(R"({"version": 1, "cases": [{"name": "a b", "scene": "sphere-point",
        "against": "twin"}]})")
                  .find("case name \"a b\" has characters"),
              std::string::npos);
}

TEST_F(SuiteTest, ShardsPartitionTheCasesAndIgnoreOtherCases) {
    std::string cases;
    for (int i = 0; i < 40; ++i)
        cases += std::string(i ? "," : "") + "{\"name\": \"c" + std::to_string(i) + "\"}";
    const std::string head =
        R"({"version": 1, "defaults": {"scene": "sphere-point", "against": "twin"}, "cases": [)";
    const Manifest m = load(head + cases + "]}");
    std::multiset<std::string> all;
    std::map<std::string, int> shardOfCase;
    for (int i = 1; i <= 3; ++i) {
        pipeline::SuiteOptions o;
        o.shardIndex = i;
        o.shardCount = 3;
        const auto selected = pipeline::selectCases(m, o);
        EXPECT_GT(selected.size(), 5u);  // 40 names hash to every shard
        for (const SuiteCase& c : selected) {
            all.insert(c.name);
            shardOfCase[c.name] = i;
        }
    }
    EXPECT_EQ(all.size(), 40u);
    EXPECT_EQ(std::set<std::string>(all.begin(), all.end()).size(), 40u);
    // Adding cases elsewhere moves none of these.
    const Manifest more =
        load(head + "{\"name\": \"new1\"}, {\"name\": \"new2\"}, " + cases + "]}");
    for (int i = 1; i <= 3; ++i) {
        pipeline::SuiteOptions o;
        o.shardIndex = i;
        o.shardCount = 3;
        for (const SuiteCase& c : pipeline::selectCases(more, o))
            if (c.name.rfind("new", 0) != 0) {
                EXPECT_EQ(shardOfCase[c.name], i) << c.name;
            }
    }
    pipeline::SuiteOptions bad;
    bad.shardIndex = 4;
    bad.shardCount = 3;
    EXPECT_THROW(pipeline::selectCases(m, bad), Error);
    bad.shardIndex = 1;
    bad.filter = "c1[";
    EXPECT_THROW(pipeline::selectCases(m, bad), Error);
    bad.filter = "^c1";  // c1, c10..c19
    bad.shardCount = 1;
    EXPECT_EQ(pipeline::selectCases(m, bad).size(), 11u);
}

// A small suite: phong against its twin passes; gouraud against exact with
// a bound of 0 fails (its interior error is not zero) without stopping the
// third case, which passes.
constexpr const char* kSmallSuite = R"({"version": 1,
  "defaults": {"scene": "gouraud-highlight", "size": "80x60"},
  "cases": [
    {"name": "phong-twin", "shading": "phong", "against": "twin"},
    {"name": "gouraud-exact-zero", "shading": "gouraud", "against": "exact", "fail": 0},
    {"name": "flat-exact-loose", "shading": "flat", "against": "exact", "fail": 10,
     "metric": "pixel", "mask": "all"}
  ]})";

bool noGl(const pipeline::SuiteResult& r) {
    for (const auto& c : r.cases)
        if (c.message.find("cannot create") != std::string::npos) return true;
    return false;
}

TEST_F(SuiteTest, RunJudgesEachCaseAndJobsChangeNothing) {
    const Manifest m = load(kSmallSuite);
    pipeline::SuiteOptions o;
    o.dir = (dir_ / "one").string();
    const pipeline::SuiteResult one = pipeline::runSuite(m, o);
    if (noGl(one)) GTEST_SKIP() << "no GL context";
    ASSERT_EQ(one.cases.size(), 3u);
    EXPECT_EQ(one.cases[0].status, pipeline::CaseStatus::Pass) << one.cases[0].message;
    EXPECT_EQ(one.cases[1].status, pipeline::CaseStatus::Fail) << one.cases[1].message;
    EXPECT_EQ(one.cases[2].status, pipeline::CaseStatus::Pass) << one.cases[2].message;
    EXPECT_EQ(pipeline::suiteExitCode(one), 2);
    const pipeline::CaseFigures& g = one.cases[1].figures;
    EXPECT_GT(g.max, 1e-3);  // Gouraud misses the highlight
    EXPECT_GT(g.over, 0u);
    EXPECT_LT(g.pixels, 80u * 60u);  // the interior only
    EXPECT_NE(one.cases[1].message.find("interior shading error against exact"), std::string::npos);
    EXPECT_LE(one.cases[0].figures.max, 1e-3);
    EXPECT_EQ(one.cases[2].figures.pixels, 80u * 60u);
    for (const auto& c : one.cases)
        for (const std::string& f : {c.test, c.reference, c.heatmap, c.json})
            EXPECT_TRUE(fs::is_regular_file(dir_ / "one" / f)) << f;

    o.dir = (dir_ / "two").string();
    o.jobs = 2;
    o.threads = 2;
    const pipeline::SuiteResult two = pipeline::runSuite(m, o);
    EXPECT_EQ(two.jobs, 2);
    EXPECT_EQ(two.threadsPerJob, 1);
    ASSERT_EQ(two.cases.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(two.cases[i].spec.name, one.cases[i].spec.name);
        EXPECT_EQ(two.cases[i].status, one.cases[i].status);
        EXPECT_EQ(two.cases[i].figures.max, one.cases[i].figures.max);
        EXPECT_EQ(two.cases[i].figures.rms, one.cases[i].figures.rms);
        EXPECT_EQ(two.cases[i].figures.over, one.cases[i].figures.over);
        EXPECT_EQ(readFile((dir_ / "one" / one.cases[i].heatmap).string()),
                  readFile((dir_ / "two" / two.cases[i].heatmap).string()));
    }
}

TEST_F(SuiteTest, UpdateCreatesKeepsAndReportsChangedGoldens) {
    const std::string text =
        R"({"version": 1, "defaults": {"scene": "sphere-point", "size": "32x24",
        "against": "golden", "golden": "goldens/{name}.exr"},
      "cases": [{"name": "g", "shading": "SHADING"}]})";
    auto manifest = [&](const std::string& shading) {
        return load(std::regex_replace(text, std::regex("SHADING"), shading));
    };
    pipeline::SuiteOptions o;
    o.dir = (dir_ / "out").string();
    // No golden yet: the case is bad input, exit 4.
    pipeline::SuiteResult r = pipeline::runSuite(manifest("phong"), o);
    if (noGl(r)) GTEST_SKIP() << "no GL context";
    ASSERT_EQ(r.cases.size(), 1u);
    EXPECT_EQ(r.cases[0].status, pipeline::CaseStatus::Error);
    EXPECT_NE(r.cases[0].message.find("no golden"), std::string::npos);
    EXPECT_EQ(pipeline::suiteExitCode(r), 4);

    o.update = true;
    r = pipeline::runSuite(manifest("phong"), o);
    EXPECT_EQ(r.cases[0].update.action, "created");
    EXPECT_EQ(r.cases[0].status, pipeline::CaseStatus::Pass);
    const fs::path golden = dir_ / "goldens" / "g.exr";
    ASSERT_TRUE(fs::is_regular_file(golden));
    const Frame g = readFrame(golden.string());
    EXPECT_TRUE(g.hasIds());  // with its AOVs
    const auto written = fs::last_write_time(golden);

    r = pipeline::runSuite(manifest("phong"), o);
    EXPECT_EQ(r.cases[0].update.action, "unchanged");
    EXPECT_EQ(fs::last_write_time(golden), written);

    // Without --update a different render fails against the golden...
    o.update = false;
    r = pipeline::runSuite(manifest("flat"), o);
    EXPECT_EQ(r.cases[0].status, pipeline::CaseStatus::Fail);
    EXPECT_NE(r.cases[0].message.find("against golden"), std::string::npos);
    // ... and with it the change is listed with its size.
    o.update = true;
    r = pipeline::runSuite(manifest("flat"), o);
    EXPECT_EQ(r.cases[0].update.action, "changed");
    EXPECT_GT(r.cases[0].update.max, 1e-3);
    EXPECT_GT(r.cases[0].update.differing, 0u);
    EXPECT_NE(report::suiteSummary(r).find("golden changed: max"), std::string::npos);
}

TEST_F(SuiteTest, JsonReadsBackAsWritten) {
    const Manifest m = load(kSmallSuite);
    pipeline::SuiteOptions o;
    o.dir = (dir_ / "out").string();
    o.filter = "twin|loose";
    const pipeline::SuiteResult r = pipeline::runSuite(m, o);
    if (noGl(r)) GTEST_SKIP() << "no GL context";
    EXPECT_EQ(r.filtered, 1u);
    report::writeSuiteReport(r, o.dir, "test");
    const pipeline::SuiteResult back = report::readSuiteJson(o.dir + "/suite.json");
    EXPECT_EQ(report::suiteJson(back, "test").dump(), report::suiteJson(r, "test").dump());
}

// "flip": HDR-FLIP over the case's mask beside the pixel error; the rule
// fails the case on its own (the pixel bound is loose), the figures are
// FLIP's, and they read back from suite.json.
TEST_F(SuiteTest, FlipRuleJudgesOverTheMaskAndReadsBack) {
    const Manifest m = load(R"({"version": 1,
  "defaults": {"scene": "sphere-point", "size": "64x48", "shading": "gouraud", "fail": 1},
  "cases": [
    {"name": "loose", "flip": {"mean": 1, "percentile": [50, 1]}},
    {"name": "tight", "flip": {"mean": 1e-6}},
    {"name": "tight-all", "mask": "all", "flip": {"percentile": [90, 1e-6]}},
    {"name": "none"}]})");
    ASSERT_EQ(m.cases.size(), 4u);
    EXPECT_EQ(m.cases[0].flipRule.failMean, 1.0);
    EXPECT_EQ(m.cases[0].flipRule.percentile, 50.0);
    EXPECT_FALSE(m.cases[3].flipRule.any());
    pipeline::SuiteOptions o;
    o.dir = (dir_ / "out").string();
    const pipeline::SuiteResult r = pipeline::runSuite(m, o);
    if (noGl(r)) GTEST_SKIP() << "no GL context";
    const pipeline::CaseFigures& loose = r.cases[0].figures;
    EXPECT_EQ(r.cases[0].status, pipeline::CaseStatus::Pass) << r.cases[0].message;
    EXPECT_GT(loose.flipMean, 0.0);  // Gouraud's highlight is visible
    EXPECT_LE(loose.flipMean, loose.flipMax);
    EXPECT_GT(loose.flipPercentile, 0.0);
    EXPECT_NE(r.cases[0].message.find("FLIP mean"), std::string::npos);
    EXPECT_EQ(r.cases[1].status, pipeline::CaseStatus::Fail) << r.cases[1].message;
    EXPECT_EQ(r.cases[1].figures.flipMean, loose.flipMean);  // same render, same mask
    EXPECT_TRUE(std::isnan(r.cases[1].figures.flipPercentile));
    EXPECT_EQ(r.cases[2].status, pipeline::CaseStatus::Fail) << r.cases[2].message;
    EXPECT_NE(r.cases[2].figures.flipMean, loose.flipMean);  // every pixel, not the interior
    EXPECT_EQ(r.cases[3].status, pipeline::CaseStatus::Pass);
    EXPECT_TRUE(std::isnan(r.cases[3].figures.flipMean));
    report::writeSuiteReport(r, o.dir, "test");
    const pipeline::SuiteResult back = report::readSuiteJson(o.dir + "/suite.json");
    EXPECT_EQ(report::suiteJson(back, "test").dump(), report::suiteJson(r, "test").dump());
    EXPECT_EQ(back.cases[0].spec.flipRule.percentileThreshold, 1.0);
    EXPECT_NE(error(R"({"version": 1, "cases": [{"name": "a", "scene": "teapot",
      "fail": 1, "flip": {"mean": 2}}]})")
                  .find(":2:"),
              std::string::npos);
}

// ---- the CLI end to end --------------------------------------------------

std::string cli() { return SHADEDIFF_CLI; }

TEST_F(SuiteTest, CliListShowsTheExpansion) {
    const std::string path = write("s.json", R"({"version": 1, "cases": [
      {"name": "m", "scene": "sphere-point", "shading": ["flat", "phong"], "against": "twin"}]})");
    const auto p = shell(cli() + " suite " + path + " --list");
    EXPECT_EQ(p.code, 0) << p.out;
    EXPECT_NE(p.out.find("m-flat  sphere-point raster flat"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("m-phong  sphere-point raster phong"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("2 cases of 2"), std::string::npos) << p.out;
    const auto bad = shell(cli() + " suite " + write("bad.json", "{\"version\": 1}"));
    EXPECT_EQ(bad.code, 4) << bad.out;
    EXPECT_NE(bad.out.find("bad.json:1:1: the top level: missing required key \"cases\""),
              std::string::npos)
        << bad.out;
    EXPECT_EQ(shell(cli() + " suite " + path + " --shard 3/2").code, 64);
}

TEST_F(SuiteTest, CliShardsMergeIntoWhatOneRunGives) {
    const std::string path = write("s.json", kSmallSuite);
    const auto whole = shell(cli() + " suite " + path + " -o " + (dir_ / "whole").string());
    if (whole.out.find("cannot create") != std::string::npos) GTEST_SKIP() << whole.out;
    EXPECT_EQ(whole.code, 2) << whole.out;
    // Shard 1 by --shard, shard 2 as a Slurm array task would see it.
    const auto a = shell(cli() + " suite " + path + " --shard 1/2 -o " + (dir_ / "s1").string());
    const auto b = shell("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=2 " +
                         cli() + " suite " + path + " -o " + (dir_ / "s2").string());
    EXPECT_NE(a.code, 4) << a.out;
    EXPECT_NE(b.code, 4) << b.out;
    const auto merged = shell(cli() + " suite merge " + (dir_ / "s1").string() + " " +
                              (dir_ / "s2").string() + " -o " + (dir_ / "merged").string());
    EXPECT_EQ(merged.code, 2) << merged.out;
    const auto j = [&](const char* d) {
        return nlohmann::json::parse(readFile((dir_ / d / "suite.json").string()));
    };
    const nlohmann::json w = j("whole"), s1 = j("s1"), s2 = j("s2"), m = j("merged");
    EXPECT_EQ(s1["shard"]["index"], 1);
    EXPECT_EQ(s2["shard"]["index"], 2);
    EXPECT_EQ(s1["cases"].size() + s2["cases"].size(), 3u);
    ASSERT_EQ(m["cases"].size(), 3u);
    std::map<std::string, nlohmann::json> byName;
    for (const auto& c : w["cases"]) byName[c["name"]] = c;
    for (const auto& c : m["cases"]) {
        const nlohmann::json& one = byName.at(c["name"]);
        EXPECT_EQ(c["status"], one["status"]);
        EXPECT_EQ(c["figures"], one["figures"]);
        // Files point into the shard folders, from the merged folder.
        EXPECT_TRUE(fs::is_regular_file(dir_ / "merged" / c["files"]["heatmap"].get<std::string>()))
            << c["files"]["heatmap"];
    }
    EXPECT_EQ(m["counts"], w["counts"]);
    // Merging a shard twice is an error.
    const auto twice = shell(cli() + " suite merge " + (dir_ / "s1").string() + " " +
                             (dir_ / "s1").string() + " -o " + (dir_ / "m2").string());
    EXPECT_EQ(twice.code, 4) << twice.out;
    EXPECT_NE(twice.out.find("is in both"), std::string::npos) << twice.out;
}

TEST_F(SuiteTest, JunitValidatesAgainstTheSchema) {
    if (shell("command -v xmllint").code != 0) GTEST_SKIP() << "xmllint is not installed";
    const std::string path = write("s.json", kSmallSuite);
    const std::string junit = (dir_ / "junit.xml").string();
    const auto run =
        shell(cli() + " suite " + path + " -o " + (dir_ / "out").string() + " --junit " + junit);
    if (run.out.find("cannot create") != std::string::npos) GTEST_SKIP() << run.out;
    EXPECT_EQ(run.code, 2) << run.out;
    const auto valid = shell("xmllint --noout --schema " + std::string(SHADEDIFF_SOURCE_DIR) +
                             "/tests/junit.xsd " + junit);
    EXPECT_EQ(valid.code, 0) << valid.out;
    const std::string xml = readFile(junit);
    EXPECT_EQ(xml, readFile((dir_ / "out" / "junit.xml").string()));
    // One testcase per case; the failing one carries its figures and heatmap.
    const auto count = [&](const char* what) {
        std::string out = shell("xmllint --xpath 'count(" + std::string(what) + ")' " + junit).out;
        while (!out.empty() && out.back() == '\n') out.pop_back();
        return out;
    };
    EXPECT_EQ(count("//testcase"), "3");
    EXPECT_EQ(count("//testcase[failure]"), "1");
    EXPECT_EQ(count(R"(//testcase[@name="gouraud-exact-zero"]/failure[contains(@message,"max ")])"),
              "1");
    EXPECT_EQ(count(R"(//testcase/properties/property[@name="attachment"])"), "3");
    EXPECT_EQ(count(R"(/testsuites[@tests="3" and @failures="1" and @errors="0"])"), "1");
    // A broken document must not validate (the check can fail).
    std::ofstream(dir_ / "broken.xml") << "<testsuites><testcase/></testsuites>";
    EXPECT_NE(shell("xmllint --noout --schema " + std::string(SHADEDIFF_SOURCE_DIR) +
                    "/tests/junit.xsd " + (dir_ / "broken.xml").string())
                  .code,
              0);
}

TEST_F(SuiteTest, SummaryOpensInHeadlessChromiumFailingFirstAndSorts) {
    if (shell("command -v chromium").code != 0) GTEST_SKIP() << "chromium is not installed";
    const std::string path = write("s.json", kSmallSuite);
    const auto run = shell(cli() + " suite " + path + " -o " + (dir_ / "out").string());
    if (run.out.find("cannot create") != std::string::npos) GTEST_SKIP() << run.out;
    ASSERT_EQ(run.code, 2) << run.out;
    // A page that loads the summary in a frame, checks its images and sorts it.
    std::ofstream(dir_ / "out" / "check.html") << R"(<!DOCTYPE html><html><body>
<iframe id="f" src="index.html" width="1200" height="800"></iframe><pre id="result">pending</pre>
<script>
document.getElementById('f').addEventListener('load', function () {
  const d = this.contentDocument, w = this.contentWindow;
  const names = () => Array.from(d.querySelectorAll('#cases tbody tr')).map(r => r.dataset.name).join(',');
  const imgs = Array.from(d.querySelectorAll('img.thumb'));
  const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).length;
  const first = names();
  w.sortSuiteBy('name');
  const byName = names();
  w.sortSuiteBy('max');
  const byMax = names();
  document.getElementById('result').textContent = 'RESULT images=' + imgs.length + ' broken=' + broken +
    ' first=' + first + ' name=' + byName + ' max=' + byMax;
});
</script></body></html>)";
    const fs::path profile = dir_ / "chromium-profile";
    const std::string flags =
        "--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
        "--disable-component-update --disable-sync --disable-quic --allow-file-access-from-files "
        "--user-data-dir=" +
        profile.string() + " --virtual-time-budget=10000 ";
    const auto dom = shell("timeout 120 chromium " + flags + "--dump-dom 'file://" +
                           (dir_ / "out" / "check.html").string() + "'");
    ASSERT_EQ(dom.code, 0) << dom.out.substr(0, 2000);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        dom.out, m,
        std::regex(R"(RESULT images=(\d+) broken=(\d+) first=(\S+) name=(\S+) max=([^<\s]+))")))
        << dom.out.substr(0, 3000);
    EXPECT_EQ(m[1], "9");  // test, reference and heatmap of each case
    EXPECT_EQ(m[2], "0");
    EXPECT_EQ(m[3].str().substr(0, m[3].str().find(',')), "gouraud-exact-zero");  // failing first
    EXPECT_EQ(m[4], "flat-exact-loose,gouraud-exact-zero,phong-twin");
    // By max error, largest first (from the name order): Gouraud's interior
    // shading error, flat's pixel error, phong against its twin. (At 40x30
    // the quad, seen at 45 degrees, changes depth by more than 2% a row, so
    // it is silhouette but for 40 pixels: docs/compare.md, Regions.)
    EXPECT_EQ(m[5], "gouraud-exact-zero,flat-exact-loose,phong-twin");
}

}  // namespace
}  // namespace shadediff
