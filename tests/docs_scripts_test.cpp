// The job scripts the docs show are the files the tests run: every file of
// scripts/slurm/ appears whole in docs/suite.md, scale.md, animate.md or
// shader-interface.md, in the fenced block after a line
// `<!-- scripts/slurm/NAME -->`, and every such block is the file as it is
// (so the docs cannot go stale).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;

// The blocks each page shows: file named in the marker -> the block's text.
std::map<std::string, std::string> shownScripts(const std::string& page) {
    std::map<std::string, std::string> out;
    std::istringstream in(testing::readBytes(page));
    std::string line, file;
    while (std::getline(in, line)) {
        if (line.starts_with("<!-- scripts/slurm/") && line.ends_with(" -->")) {
            file = line.substr(5, line.size() - 9);
            std::getline(in, line);  // the opening fence
            EXPECT_TRUE(line.starts_with("```")) << page << ": " << file << ": " << line;
            std::string block;
            while (std::getline(in, line) && !line.starts_with("```")) block += line + "\n";
            EXPECT_FALSE(out.count(file)) << page << " shows " << file << " twice";
            out[file] = block;
        }
    }
    return out;
}

TEST(DocsScripts, EverySlurmJobScriptIsShownAsItIs) {
    const fs::path source = SHADEDIFF_SOURCE_DIR;
    std::map<std::string, std::string> shown;
    for (const char* page :
         {"docs/suite.md", "docs/scale.md", "docs/animate.md", "docs/shader-interface.md"})
        for (const auto& [file, block] : shownScripts((source / page).string()))
            shown[file] = block;
    int scripts = 0;
    for (const auto& e : fs::directory_iterator(source / "scripts/slurm")) {
        const std::string name = "scripts/slurm/" + e.path().filename().string();
        ++scripts;
        ASSERT_TRUE(shown.count(name)) << name << " is not shown in the docs";
        EXPECT_EQ(shown[name], testing::readBytes(e.path().string()))
            << "the docs show another " << name;
    }
    EXPECT_GE(scripts, 2);
    for (const auto& [file, block] : shown)
        EXPECT_TRUE(fs::is_regular_file(source / file)) << "the docs show " << file << ": no file";
}

}  // namespace
}  // namespace shadediff
