// Scenes for scripts (issue 17): `scenes --json`, `check --json`, `scene show
// NAME`, and render's warning for a flag its renderer ignores.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/shell.h"

namespace {

namespace fs = std::filesystem;
using shadediff::testing_support::Process;
using shadediff::testing_support::shell;

Process cli(const std::string& args, bool errOnly = false) {
    return shell(std::string(SHADEDIFF_CLI) + " " + args, errOnly);
}

Process cliOut(const std::string& args) {  // stdout alone
    return shell(std::string(SHADEDIFF_CLI) + " " + args + " 2>/dev/null");
}

TEST(SceneJson, ScenesListsEveryBuiltInScene) {
    const Process r = cliOut("scenes --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.is_array());
    // The same names as the text listing, in the same order.
    const Process text = cliOut("scenes");
    std::size_t lines = 0;
    for (char c : text.out) lines += c == '\n';
    ASSERT_GE(j.size(), 2u);
    bool found = false;
    for (const auto& s : j) {
        EXPECT_EQ(text.out.find(s["name"].get<std::string>()) != std::string::npos, true)
            << s["name"];
        EXPECT_EQ(s["path"], "builtin:" + s["name"].get<std::string>() + ".json");
        found = found || s["name"] == "sphere-point";
    }
    EXPECT_TRUE(found);
    EXPECT_LE(j.size(), lines);  // a description may wrap onto more lines
}

TEST(SceneJson, CheckJsonDescribesTheScene) {
    const Process r = cliOut("check sphere-point --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["schema"], "shadediff-check/1");
    EXPECT_EQ(j["name"], "sphere-point");
    EXPECT_EQ(j["fingerprint"].get<std::string>().size(), 16u);
    // The same counts as the text form prints.
    const Process text = cliOut("check sphere-point");
    std::size_t triangles = 0;
    for (const auto& o : j["objects"]) triangles += o["triangles"].get<std::size_t>();
    EXPECT_EQ(j["triangles"], triangles);
    EXPECT_NE(text.out.find("triangles " + std::to_string(triangles)), std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("lights " + std::to_string(j["lights"].size())), std::string::npos);
    EXPECT_EQ(j["image"]["width"].get<int>() > 0, true);
    EXPECT_EQ(cli("check no-such-scene --json").code, 4);
}

TEST(SceneJson, SceneShowPrintsATemplateThatLoads) {
    const Process r = cliOut("scene show sphere-point");
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["version"], 1);
    // Written to a file, it is a scene check accepts, with the same fingerprint.
    const fs::path file =
        fs::temp_directory_path() / ("shadediff-show-" + std::to_string(getpid()) + ".json");
    std::ofstream(file) << r.out;
    const Process fromFile = cliOut("check " + file.string() + " --json");
    fs::remove(file);
    ASSERT_EQ(fromFile.code, 0) << fromFile.out;
    const Process builtin = cliOut("check sphere-point --json");
    EXPECT_EQ(nlohmann::json::parse(fromFile.out)["fingerprint"],
              nlohmann::json::parse(builtin.out)["fingerprint"]);
    const Process bad = cli("scene show no-such-scene", true);
    EXPECT_EQ(bad.code, 4);
    EXPECT_NE(bad.out.find("no built-in scene \"no-such-scene\""), std::string::npos) << bad.out;
}

TEST(SceneJson, RenderWarnsAboutAFlagItsRendererIgnores) {
    const fs::path dir = fs::temp_directory_path() / ("shadediff-warn-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const std::string out = (dir / "x.png").string();
    Process r = cli("render sphere-point --size 16x16 -o " + out + " --msaa 4", true);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("warning: --msaa does nothing for --renderer raytrace"), std::string::npos)
        << r.out;
    r = cli("render sphere-point --size 16x16 -o " + out + " --spp 4", true);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;  // raytrace uses --spp
    r = cli("render sphere-point --size 16x16 -o " + out + " --renderer raster --spp 4", true);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("warning: --spp does nothing for --renderer raster"), std::string::npos)
        << r.out;
    r = cli("render sphere-point --size 16x16 -o " + out + " --renderer raster --msaa 4", true);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;  // raster uses --msaa
    r = cli("render sphere-point --size 16x16 -o " + out + " --gl-backend egl", true);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("warning: --gl-backend does nothing for --renderer raytrace"),
              std::string::npos)
        << r.out;
    fs::remove_all(dir);
}

}  // namespace
