// `shadediff run` end to end: every output written, run.json consistent, and
// report.html opened in headless Chromium: no console errors, every image
// loaded with a size, the A/B control switching the image.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "report/run_report.h"
#include "tests/shell.h"

namespace {

namespace fs = std::filesystem;

using Output = shadediff::testing_support::Process;
using shadediff::testing_support::shell;

class Report : public testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("shadediff_report_" + std::to_string(getpid()));
        fs::remove_all(dir_);
        // A small sweep into the same folder first: the report shows its plots.
        sweep_ = shell(std::string(SHADEDIFF_CLI) +
                       " sweep gouraud-highlight --size 48x48 --repeat 1 --reference-spp 4 "
                       "--vary shading=gouraud,phong --vary tessellation=1,4 -o " +
                       dir_.string());
        run_ = shell(std::string(SHADEDIFF_CLI) + " run gouraud-highlight --size 96x96 -o " +
                     dir_.string());
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    void SetUp() override {
        if (run_.code == 5 && run_.out.find("cannot create") != std::string::npos)
            GTEST_SKIP() << "no GL context: " << run_.out;
        ASSERT_EQ(sweep_.code, 0) << sweep_.out;
        ASSERT_EQ(run_.code, 0) << run_.out;
    }
    static fs::path dir_;
    static Output sweep_, run_;
};
fs::path Report::dir_;
Output Report::sweep_, Report::run_;

TEST_F(Report, WritesEveryOutputAndASummary) {
    for (const char* f : {"report.html", "run.json", "reference.exr", "reference.png"})
        EXPECT_TRUE(fs::exists(dir_ / f)) << f;
    for (const char* m : {"flat", "gouraud", "phong"}) {
        for (const std::string& f :
             {"raster-" + std::string(m) + ".exr", "twin-" + std::string(m) + ".png",
              std::string(m) + "-vs-reference.json", std::string(m) + "-vs-reference-heatmap.png",
              std::string(m) + "-vs-reference-attribution.png", std::string(m) + "-vs-twin.json"})
            EXPECT_TRUE(fs::exists(dir_ / f)) << f;
    }
    EXPECT_NE(run_.out.find("report: " + (dir_ / "report.html").string()), std::string::npos)
        << run_.out;
    EXPECT_NE(run_.out.find("gouraud"), std::string::npos);
    // No temporaries left behind.
    for (const auto& e : fs::directory_iterator(dir_))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(Report, GouraudMissesTheHighlightThatPhongFinds) {
    nlohmann::json run = nlohmann::json::parse(std::ifstream(dir_ / "run.json"));
    double interior[3] = {};
    for (const auto& m : run["modes"]) {
        const double e = m["vs_reference"]["regions"]["interior"]["max"]["value"].get<double>();
        if (m["mode"] == "gouraud") interior[1] = e;
        if (m["mode"] == "phong") interior[2] = e;
        // The rasterizer agrees with its ray-traced twin inside triangles.
        EXPECT_LT(m["vs_twin"]["regions"]["interior"]["max"]["value"].get<double>(), 1e-4)
            << m["mode"];
    }
    // The quad is flat, so phong is exact up to float noise; gouraud loses the
    // whole highlight: its interior error is orders of magnitude larger.
    EXPECT_LT(interior[2], 1e-3);
    EXPECT_GT(interior[1], 0.1);
    EXPECT_GT(interior[1], 100.0 * interior[2]);
}

// Every sentence of every mode's paragraph states only numbers that run.json
// holds: each figure a claim names is read back at its JSON pointer (as a
// percentage where it names a denominator), equals the value the claim
// stores, and stands in the sentence as the report formats it.
TEST_F(Report, EverySentenceStatesTheFiguresOfRunJson) {
    const nlohmann::json run = nlohmann::json::parse(std::ifstream(dir_ / "run.json"));
    int figures = 0;
    for (const nlohmann::json& mode : run["modes"]) {
        std::string joined;
        for (const nlohmann::json& claim : mode["claims"]) {
            const std::string sentence = claim["sentence"];
            joined += (joined.empty() ? "" : " ") + sentence;
            for (const nlohmann::json& f : claim["figures"]) {
                double value = mode.at(nlohmann::json::json_pointer(f["from"])).get<double>();
                if (!f["per"].is_null())
                    value = 100.0 * value /
                            mode.at(nlohmann::json::json_pointer(f["per"])).get<double>();
                EXPECT_DOUBLE_EQ(value, f["value"].get<double>()) << sentence;
                EXPECT_EQ(f["stated"], shadediff::report::formatNumber(value));
                EXPECT_NE(sentence.find(f["stated"].get<std::string>()), std::string::npos)
                    << sentence << " does not state " << f["stated"];
                ++figures;
            }
        }
        EXPECT_EQ(joined, mode["explanation"]);  // the paragraph is its claims, nothing else
    }
    EXPECT_GE(figures, 3 * 4);  // interior, its max, edges, both RMSEs for each mode
}

TEST_F(Report, EveryNumberInTheReportComesFromRunJson) {
    std::ifstream in(dir_ / "report.html");
    const std::string html((std::istreambuf_iterator<char>(in)), {});
    nlohmann::json run = nlohmann::json::parse(std::ifstream(dir_ / "run.json"));
    char rms[32];  // not a whole number: printed with 4 significant digits
    std::snprintf(rms, sizeof rms, "%.4g",
                  run["modes"][1]["vs_reference"]["error"]["rms"].get<double>());
    EXPECT_NE(html.find(std::string("<td>") + rms + "</td>"), std::string::npos) << rms;
    EXPECT_NE(html.find(run["modes"][1]["explanation"].get<std::string>().substr(0, 40)),
              std::string::npos);
    EXPECT_EQ(html.find("{{"), std::string::npos);  // no unrendered tag
    // The sweep run into the same folder: both plots, and run.json says so.
    EXPECT_NE(html.find("src=\"sweep.svg\""), std::string::npos);
    EXPECT_NE(html.find("src=\"sweep-convergence.svg\""), std::string::npos);
    EXPECT_EQ(run["sweep"], "sweep.svg");
}

TEST_F(Report, OpensInHeadlessChromiumWithWorkingImagesAndAbControl) {
    if (shell("command -v chromium").code != 0) GTEST_SKIP() << "chromium is not installed";
    const fs::path profile = dir_ / "chromium-profile";
    const std::string flags =
        "--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
        "--disable-component-update --disable-sync --disable-quic --user-data-dir=" +
        profile.string() + " --enable-logging=stderr --v=0 --virtual-time-budget=10000 ";
    const std::string url = "file://" + (dir_ / "report.html").string();
    Output dom = shell("timeout 120 chromium " + flags + "--dump-dom '" + url + "#selftest'");
    ASSERT_EQ(dom.code, 0) << dom.out.substr(0, 2000);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(dom.out, m,
                                  std::regex(R"(SELFTEST images=(\d+) unloaded=(\d+) ab=(\w+))")))
        << dom.out.substr(0, 3000);
    EXPECT_GE(std::stoi(m[1]), 17);  // 3 views + 3 maps per mode, at least, + 2 sweep plots
    EXPECT_EQ(m[2], "0") << dom.out.substr(0, 3000);
    EXPECT_EQ(m[3], "ok");
    EXPECT_EQ(dom.out.find("Uncaught"), std::string::npos) << dom.out.substr(0, 3000);
    EXPECT_EQ(dom.out.find(":ERROR:CONSOLE"), std::string::npos);
    // A screenshot as a test artifact, beside the test binary.
    fs::create_directories("artifacts");
    const fs::path shot = fs::absolute("artifacts/report.png");
    Output s = shell("timeout 120 chromium " + flags +
                     "--window-size=1280,1800 --screenshot=" + shot.string() + " '" + url + "'");
    EXPECT_EQ(s.code, 0) << s.out.substr(0, 2000);
    EXPECT_TRUE(fs::exists(shot));
    EXPECT_GT(fs::file_size(shot), 10000u);
}

}  // namespace
