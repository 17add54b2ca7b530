// The shadediff executable: output, exit codes and error format.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/shell.h"

namespace {

using CliRun = shadediff::testing_support::Process;

CliRun run(const std::string& args, bool errOnly = false) {
    return shadediff::testing_support::shell(std::string(SHADEDIFF_CLI) + " " + args, errOnly);
}

TEST(Cli, ScenesListsEveryBuiltinSceneWithItsDescription) {
    CliRun r = run("scenes");
    EXPECT_EQ(r.code, 0);
    for (const char* name :
         {"sphere-point", "gouraud-highlight", "spot-plane", "teapot", "cornell-box"})
        EXPECT_NE(r.out.find(name), std::string::npos) << name;
    // Not a terminal: lines wrapped to 100 columns, continuation lines
    // indented; joined again, the descriptions read whole.
    std::istringstream lines(r.out);
    std::string joined;
    for (std::string line; std::getline(lines, line);) {
        EXPECT_LE(line.size(), 100u) << line;
        const std::size_t text = line.find_first_not_of(' ');
        joined += (text > 0 ? " " + line.substr(text) : "\n" + line);
    }
    EXPECT_NE(joined.find("Gouraud shading evaluates the model only at the four corners"),
              std::string::npos)
        << joined;
}

TEST(Cli, CheckPrintsTheSummary) {
    CliRun r = run("check gouraud-highlight");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("scene gouraud-highlight (builtin:gouraud-highlight.json)"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("objects 1, triangles 2"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("lights 1"), std::string::npos);
    EXPECT_NE(r.out.find("bounds (-2, 0, -2) .. (2, 0, 2)"), std::string::npos) << r.out;
}

TEST(Cli, CheckAcceptsAPathAndAMeshScene) {
    CliRun r = run(std::string("check ") + SHADEDIFF_SOURCE_DIR + "/scenes/cornell-box.json");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("triangles 32"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("cornell-box.obj:red"), std::string::npos) << r.out;
}

TEST(Cli, BadSceneIsExit4WithFileLineColumn) {
    std::filesystem::path f = std::filesystem::temp_directory_path() / "shadediff_cli_bad.json";
    std::ofstream(f) << "{\"objects\": [\n  {\"type\": \"sphere\", \"radius\": -1}\n]}\n";
    CliRun r = run("check " + f.string(), true);
    EXPECT_EQ(r.code, 4);
    EXPECT_EQ(r.out,
              "shadediff: " + f.string() + ":2:32: /objects/0/radius: must be > 0, got -1\n");
    std::filesystem::remove(f);
}

TEST(Cli, UnknownSceneIsExit4AndListsBuiltins) {
    CliRun r = run("check no-such-scene", true);
    EXPECT_EQ(r.code, 4);
    EXPECT_NE(r.out.find("shadediff: no scene file or built-in scene \"no-such-scene\""),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("gouraud-highlight"), std::string::npos);
}

TEST(Cli, UsageErrorsAreExit64) {
    EXPECT_EQ(run("").code, 64);
    EXPECT_EQ(run("frobnicate").code, 64);
    EXPECT_EQ(run("check").code, 64);
    EXPECT_EQ(run("check a b").code, 64);
}

TEST(Cli, HelpListsOnlyCommandsThatExist) {
    CliRun r = run("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("scenes"), std::string::npos);
    EXPECT_NE(r.out.find("check"), std::string::npos);
    for (const char* command : {"render", "compare", "run", "sweep", "stability"})
        EXPECT_NE(r.out.find(command), std::string::npos) << command;
}

}  // namespace

namespace {

TEST(CliRender, WritesAnExrWithAovsAndReportsTimes) {
    std::filesystem::path out = std::filesystem::temp_directory_path() /
                                ("shadediff_cli_render_" + std::to_string(getpid()) + ".exr");
    CliRun r =
        run("render sphere-point --size 32x24 --spp 2 --threads 1 --time -o " + out.string());
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("scene build"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Mrays/s"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("wrote " + out.string() + " (32x24, raytrace, shading phong, reflection "),
              std::string::npos)
        << r.out;
    EXPECT_TRUE(std::filesystem::exists(out));
    std::filesystem::remove(out);
}

TEST(CliRender, EveryReflectionModelByName) {
    const std::filesystem::path out =
        std::filesystem::temp_directory_path() /
        ("shadediff_cli_reflection_" + std::to_string(getpid()) + ".exr");
    for (const char* model : {"phong", "blinn-phong", "cook-torrance", "oren-nayar"}) {
        CliRun r = run("render sphere-point --size 16x12 --reflection " + std::string(model) +
                       " -o " + out.string());
        EXPECT_EQ(r.code, 0) << r.out;
        EXPECT_NE(r.out.find("shading phong, reflection " + std::string(model) + ","),
                  std::string::npos)
            << r.out;
    }
    std::filesystem::remove(out);
    CliRun bad = run("render sphere-point --reflection ward -o " + out.string(), true);
    EXPECT_EQ(bad.code, 64);
    EXPECT_NE(bad.out.find("cook-torrance"), std::string::npos) << bad.out;  // the choices
}

TEST(Cli, CheckShowsEachMaterialsRoughness) {
    CliRun r = run("check reflection-models");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("cook-torrance reflection"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ns 200 roughness 0.1 d 1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ns 2 roughness 0.7 d 1"), std::string::npos) << r.out;
}

TEST(CliRender, BadOutputFailsBeforeRendering) {
    CliRun r = run("render sphere-point -o /tmp/shadediff-no-such-dir/x.exr", true);
    EXPECT_EQ(r.code, 4);
    EXPECT_NE(r.out.find("cannot write /tmp/shadediff-no-such-dir/x.exr"), std::string::npos)
        << r.out;
    r = run("render sphere-point -o /tmp/x.tga", true);
    EXPECT_EQ(r.code, 64);  // an unknown output format is a usage error
    EXPECT_NE(r.out.find("unknown image format \".tga\""), std::string::npos) << r.out;
}

TEST(CliRender, UsageErrors) {
    EXPECT_EQ(run("render sphere-point -o /tmp/x.png --size 32").code, 64);
    EXPECT_EQ(run("render sphere-point -o /tmp/x.png --shading smooth").code, 64);
    EXPECT_EQ(run("render sphere-point -o /tmp/x.png --spp 0").code, 64);
    EXPECT_EQ(run("render sphere-point").code, 64);  // no -o
}

}  // namespace

namespace {

TEST(CliRender, RasterWritesAnExrAndReportsSetupDrawReadback) {
    std::filesystem::path out = std::filesystem::temp_directory_path() /
                                ("shadediff_cli_raster_" + std::to_string(getpid()) + ".exr");
    CliRun r =
        run("render teapot --renderer raster --shading flat --msaa 4 --size 40x30 --time -o " +
            out.string());
    if (r.code == 5 && r.out.find("cannot create") != std::string::npos)
        GTEST_SKIP() << "no GL context: " << r.out;
    EXPECT_EQ(r.code, 0) << r.out;
    for (const char* line :
         {"osmesa: 4.5", "setup ", "draw ", "(4 samples per pixel)", "readback "})
        EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
    EXPECT_NE(r.out.find("(40x30, raster, shading flat, reflection phong, 4 samples per pixel)"),
              std::string::npos)
        << r.out;
    EXPECT_TRUE(std::filesystem::exists(out));
    std::filesystem::remove(out);
}

TEST(CliRender, RasterTimingsSayOneSampleInTheSingular) {
    std::filesystem::path out = std::filesystem::temp_directory_path() /
                                ("shadediff_cli_raster1_" + std::to_string(getpid()) + ".png");
    CliRun r = run("render teapot --renderer raster --size 40x30 --time -o " + out.string());
    if (r.code == 5 && r.out.find("cannot create") != std::string::npos)
        GTEST_SKIP() << "no GL context: " << r.out;
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("(1 sample per pixel)\nreadback"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("1 samples"), std::string::npos) << r.out;
    std::filesystem::remove(out);
}

TEST(CliRender, RasterRejectsAnUnknownBackend) {
    EXPECT_EQ(run("render teapot --renderer raster --gl-backend glx -o /tmp/x.png").code, 64);
}

}  // namespace

namespace {

TEST(CliRender, NoGlContextIsExit5NamingTheBackend) {
    // glvnd with no vendor library: EGL cannot give a display at all.
    const std::string cmd = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json " +
                            std::string(SHADEDIFF_CLI) +
                            " render teapot --renderer raster --gl-backend egl -o "
                            "/tmp/shadediff_noctx.png 2>&1 >/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    int status = pclose(p);
    EXPECT_EQ(WEXITSTATUS(status), 5) << out;
    EXPECT_EQ(out.rfind("shadediff: raster: cannot create an EGL context: ", 0), 0u) << out;
    EXPECT_FALSE(std::filesystem::exists("/tmp/shadediff_noctx.png"));
}

}  // namespace

namespace {

TEST(CliStability, PrintsTheTableAndWritesJson) {
    const std::filesystem::path json =
        std::filesystem::temp_directory_path() /
        ("shadediff_stability_" + std::to_string(getpid()) + ".json");
    CliRun r = run("stability teapot --json " + json.string());
    EXPECT_EQ(r.code, 0) << r.out;
    for (const char* row : {"ns = 0", "ns = 1e+30", "N.L = -1e-8", "L = -V (Blinn)", "d = 1e-20",
                            "spot inner = outer", "zero-length N", "porcelain / light 2",
                            "cook-torrance r = 1e-6, head-on", "cook-torrance VH = 1e-8",
                            "oren-nayar theta = 90 deg"})
        EXPECT_NE(r.out.find(row), std::string::npos) << row;
    EXPECT_EQ(r.out.find(" YES "), std::string::npos) << "a NaN or Inf in the table\n" << r.out;
    // Long case names ("porcelain / light 2: grazing, N.L = 1e-8") keep the
    // columns aligned: every row's float column ends where the header's does.
    std::istringstream lines(r.out);
    std::string line, header;
    std::getline(lines, header);
    const std::size_t end = header.find("float/double") + std::string("float/double").size();
    int rows = 0;
    while (std::getline(lines, line) && !line.empty()) {
        ++rows;
        ASSERT_GT(line.size(), end) << line;
        EXPECT_NE(line[end - 1], ' ') << line;
        EXPECT_EQ(line[end], ' ') << line;
    }
    EXPECT_GT(rows, 30);
    // The line that says where float stops being enough (ns = 1e6: 2.2e-2).
    EXPECT_NE(r.out.find("it is not from ns = 1e+06"), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(json));
    std::filesystem::remove(json);
}

}  // namespace

namespace {

// run as a CI gate: a twin bound of 0 fails on float noise (exit 2, the gate
// column says FAIL), the default passes; bad --fail-reference is a usage
// error; the full command line is recorded.
TEST(CliRun, TheGateFailsOverItsBoundAndRecordsTheCommandLine) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("shadediff_cli_gate_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    const std::string base =
        "run gouraud-highlight --size 48x48 --spp 4 --modes phong -o " + dir.string();
    CliRun pass = run(base);
    if (pass.code == 5 && pass.out.find("cannot create") != std::string::npos)
        GTEST_SKIP() << pass.out;
    EXPECT_EQ(pass.code, 0) << pass.out;
    EXPECT_NE(pass.out.find(" pass "), std::string::npos) << pass.out;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "run.json"));
    EXPECT_NE(j["command"].get<std::string>().find("--size 48x48 --spp 4 --modes phong"),
              std::string::npos)
        << j["command"];
    EXPECT_EQ(j["modes"].size(), 1u);
    EXPECT_EQ(j["pixel_reference"]["spp"], 4);
    CliRun fail = run(base + " --fail-twin 0");
    EXPECT_EQ(fail.code, 2) << fail.out;
    EXPECT_NE(fail.out.find(" FAIL "), std::string::npos) << fail.out;
    CliRun ref = run(base + " --fail-reference phong=0");
    EXPECT_EQ(ref.code, 2) << ref.out;
    CliRun bad = run(base + " --fail-reference toon=1", true);
    EXPECT_EQ(bad.code, 64) << bad.out;
    EXPECT_NE(bad.out.find("\"toon\" is not one of flat, gouraud, phong"), std::string::npos);
    std::filesystem::remove_all(dir);
}

}  // namespace
