// shadediff validate --submissions (pipeline/validate_class.h): a class of
// five, made from the shipped lab program (scenes/lab/): a correct one, one
// with a view-vector mistake, one that does not compile, one that loops
// forever (llvmpipe stops a loop after 65535 iterations, so the endless
// loop has a long body: hours per probe) and one without its fragment stage. Each is a row of
// class.csv with the verdict a teacher expects; the endless loop is stopped by the time limit
// without stopping the others; shards merge into the same rows; a missing shard is named.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "shell.h"
#include "src/util/files.h"
#include "temp_dir.h"

namespace shadediff {
namespace {

using testing_support::shell;

const std::string kLab = std::string(SHADEDIFF_SOURCE_DIR) + "/scenes/lab/";
const std::string kCli = SHADEDIFF_CLI;

std::string edited(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = readTextFile(kLab + file);
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

// DIR/class/NAME/{shader.vert,shader.frag} for each student.
void makeClass(const testing::TempDir& dir, bool withLoop) {
    const std::string vert = readTextFile(kLab + "shader.vert");
    auto student = [&](const std::string& name, const std::string& frag) {
        dir.write("class/" + name + "/shader.vert", vert);
        if (!frag.empty()) dir.write("class/" + name + "/shader.frag", frag);
    };
    student("alice", readTextFile(kLab + "shader.frag"));
    student("bob", edited("shader.frag", "normalize(viewPos - FragPos)", "normalize(-FragPos)"));
    student("carol",
            edited("shader.frag", "vec3 N = normalize(Normal);", "vec3 N = normalise(Normal);"));
    if (withLoop)
        student("dave", edited("shader.frag", "FragColor = vec4(result, 1.0);",
                               "float x = FragPos.x;\n"
                               "    while (x != 12345.678)\n"
                               "        for (int k = 0; k < 200; k++) x = sin(x) * 1.0001 + 1.0;\n"
                               "    FragColor = vec4(result + x, 1.0);"));
    student("eve", "");  // no shader.frag
}

TEST(ValidateClass, RowsATeacherExpects) {
    testing::TempDir dir("validate-class");
    makeClass(dir, true);
    const std::string out = dir.file("out");
    auto run = shell(kCli + " validate sphere-point --bindings " + kLab +
                     "lab.json --submissions '" + dir.file("class") + "/*' -o " + out +
                     " --jobs 2 --timeout 15 --junit " + dir.file("junit.xml"));
    if (run.out.find("cannot create") != std::string::npos) GTEST_SKIP() << run.out;
    EXPECT_EQ(run.code, 2) << run.out;
    const std::string csv = readTextFile(out + "/class.csv");
    std::istringstream lines(csv);
    std::vector<std::string> rows;
    for (std::string line; std::getline(lines, line);) rows.push_back(line);
    ASSERT_EQ(rows.size(), 6u) << csv;
    EXPECT_EQ(rows[0], "submission,verdict,findings,failing_probes,error");
    EXPECT_EQ(rows[1], "alice,pass,,,");
    EXPECT_EQ(rows[2].rfind("bob,fail,view-vector,", 0), 0u) << rows[2];
    EXPECT_EQ(rows[3].rfind("carol,compile-error,,,", 0), 0u) << rows[3];
    EXPECT_NE(rows[3].find("class/carol/shader.frag:89:"), std::string::npos) << rows[3];
    EXPECT_NE(rows[3].find("fragment shader does not compile"), std::string::npos) << rows[3];
    EXPECT_EQ(rows[4].rfind("dave,timeout,,,did not finish in 15 s", 0), 0u) << rows[4];
    EXPECT_EQ(rows[5].rfind("eve,error,,,", 0), 0u) << rows[5];
    EXPECT_NE(rows[5].find("shader.frag"), std::string::npos) << rows[5];
    // A report per submission that ran, linked from the index with the mistakes' counts.
    EXPECT_TRUE(fileExists(out + "/submissions/alice/report.html"));
    EXPECT_TRUE(fileExists(out + "/submissions/bob/report.html"));
    const std::string index = readTextFile(out + "/index.html");
    EXPECT_NE(index.find("<td><code>view-vector</code></td><td>1</td>"), std::string::npos);
    EXPECT_NE(index.find("href=\"submissions/bob/report.html\""), std::string::npos);
    const std::string junit = readTextFile(dir.file("junit.xml"));
    EXPECT_NE(junit.find("tests=\"5\" failures=\"1\" errors=\"3\""), std::string::npos) << junit;
}

TEST(ValidateClass, ShardsMergeIntoOneClass) {
    testing::TempDir dir("validate-class");
    makeClass(dir, false);
    const std::string base = kCli + " validate sphere-point --bindings " + kLab +
                             "lab.json --submissions '" + dir.file("class") + "/*'";
    auto whole = shell(base + " -o " + dir.file("whole"));
    if (whole.out.find("cannot create") != std::string::npos) GTEST_SKIP() << whole.out;
    EXPECT_EQ(whole.code, 2) << whole.out;
    EXPECT_EQ(shell(base + " --shard 1/2 -o " + dir.file("s1")).code, 2);
    shell(base + " --shard 2/2 -o " + dir.file("s2"));
    auto merged = shell(kCli + " validate merge " + dir.file("s1") + " " + dir.file("s2") + " -o " +
                        dir.file("merged"));
    EXPECT_EQ(merged.code, 2) << merged.out;
    EXPECT_EQ(readTextFile(dir.file("merged/class.csv")),
              readTextFile(dir.file("whole/class.csv")));
    auto missing = shell(kCli + " validate merge " + dir.file("s1") + " -o " + dir.file("m1"));
    EXPECT_EQ(missing.code, 4) << missing.out;
    EXPECT_NE(missing.out.find("submissions are in no shard"), std::string::npos) << missing.out;
    auto twice = shell(kCli + " validate merge " + dir.file("s1") + " " + dir.file("s1") + " -o " +
                       dir.file("m2"));
    EXPECT_EQ(twice.code, 4) << twice.out;
    EXPECT_NE(twice.out.find("is in two shards"), std::string::npos) << twice.out;
    // Bad bindings are the class's error (exit 4), no submission runs.
    auto bad = shell(kCli + " validate sphere-point --bindings " +
                     dir.write("bad.json", "{\"version\": 1}") + " --submissions '" +
                     dir.file("class") + "/*' -o " + dir.file("bad"));
    EXPECT_EQ(bad.code, 4) << bad.out;
    EXPECT_EQ(shell(kCli + " validate sphere-point --bindings " + kLab +
                    "lab.json --submissions '" + dir.file("none") + "/*'")
                  .code,
              64);
}

}  // namespace
}  // namespace shadediff
