// The job-array recipes of docs/suite.md, scale.md, animate.md and
// shader-interface.md on a real Slurm cluster: the job scripts of
// scripts/slurm/ submitted with sbatch, as a user would, and their merged
// results set beside one machine's run of the same cases. scripts/test starts a one-node cluster
// (scripts/slurm-cluster run) around the plain ctest pass and sets SLURM_CONF; without a cluster
// these tests skip, unless SHADEDIFF_REQUIRE_SLURM=1 (CI), where they fail.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "pipeline/manifest.h"
#include "pipeline/suite.h"
#include "tests/shell.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::TempDir;
using testing_support::shell;

const std::string kSource = SHADEDIFF_SOURCE_DIR;
const std::string kScripts = kSource + "/scripts/slurm/";
// Eight cases of the shipped suite, 3, 3 and 2 in three shards (FNV-1a of
// the names), twin and exact references: the recipe, made small.
// Four of them expand from one manifest line, so their order is the
// expansion's, not their names'.
const std::string kManifest = kSource + "/scenes/suite.json";
const std::string kFilter = "^teapot-phong-";

std::string quote(const std::string& s) { return "'" + s + "'"; }

// What the job scripts run: this build's shadediff first on PATH (sbatch
// exports the submitter's environment to the jobs).
std::string withCli(const std::string& command) {
    return "PATH=" + quote(fs::path(SHADEDIFF_CLI).parent_path().string()) + ":\"$PATH\" " +
           command;
}

json readJson(const std::string& path) { return json::parse(testing::readBytes(path)); }

std::string jobId(const testing_support::Process& p) {
    std::smatch m;
    static const std::regex id("^([0-9]+)");
    if (p.code != 0 || !std::regex_search(p.out, m, id)) return "";
    return m[1];
}

class SlurmRecipes : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        const bool required = std::getenv("SHADEDIFF_REQUIRE_SLURM") != nullptr;
        const auto up = shell("sinfo -h -N -o %t");
        if (up.code != 0 || up.out.find("idle") == std::string::npos) {
            skipWhy_ =
                "no Slurm cluster with an idle node (scripts/slurm-cluster run ctest ...): " +
                up.out;
            if (required) failWhy_ = skipWhy_;
            return;
        }
        // One machine's run of the same cases, with the thread count a task has.
        single_ = new TempDir("slurm-single");
        const auto one = shell(withCli("shadediff suite " + kManifest + " --filter " +
                                       quote(kFilter) + " --threads 1 -o " + single_->file("out")));
        singleCode_ = one.code;
        singleOut_ = one.out;
    }
    static void TearDownTestSuite() {
        delete single_;
        single_ = nullptr;
    }
    void SetUp() override {
        if (!failWhy_.empty()) FAIL() << failWhy_;
        if (!skipWhy_.empty()) GTEST_SKIP() << skipWhy_;
        ASSERT_TRUE(singleCode_ == 0 || singleCode_ == 2) << singleOut_;
    }

    // sbatch ARGS, its job id ("" on failure, with the output in `out`).
    std::string submit(const std::string& args, std::string* out = nullptr) {
        const auto p = shell(
            withCli("sbatch --parsable --output=" + quote(dir_.file("%x-%A_%a.out")) + " " + args));
        if (out) *out = p.out;
        return jobId(p);
    }
    // The dependent job of a recipe (scripts/slurm/SCRIPT OUT after the
    // array), waited for: its exit code.
    int after(const std::string& array, const std::string& script, const std::string& out) {
        const auto p =
            shell(withCli("sbatch --wait --parsable --output=" + quote(dir_.file("merge-%j.out")) +
                          " --dependency=afterany:" + array + " " + kScripts + script + " " + out));
        return p.code;
    }
    int mergeAfter(const std::string& array, const std::string& out) {
        return after(array, "suite-merge.sbatch", out);
    }
    // The dependent jobs' output (the summary a merge printed).
    std::string mergeOutput() {
        std::string all;
        for (const auto& e : fs::directory_iterator(dir_.file("")))
            if (e.path().filename().string().starts_with("merge-"))
                all += testing::readBytes(e.path().string());
        return all;
    }

    // The merged result equals one machine's, case by case.
    void expectSameAsOneMachine(const std::string& merged) {
        const json one = readJson(single_->file("out/suite.json"));
        const json m = readJson(merged);
        ASSERT_EQ(m["cases"].size(), one["cases"].size()) << m.dump(1);
        ASSERT_GT(one["cases"].size(), 3u);
        for (std::size_t i = 0; i < one["cases"].size(); ++i) {
            const json &a = one["cases"][i], &b = m["cases"][i];
            EXPECT_EQ(b["name"], a["name"]);
            EXPECT_EQ(b["status"], a["status"]) << a["name"];
            EXPECT_EQ(b["message"], a["message"]) << a["name"];
            EXPECT_EQ(b["figures"], a["figures"]) << a["name"];
        }
        EXPECT_EQ(m["counts"], one["counts"]);
        EXPECT_EQ(m["exit_code"], one["exit_code"]);
        EXPECT_EQ(m["merged_shards"], json::array({1, 2, 3}));
        EXPECT_EQ(m["missing_shards"], json::array());
    }

    TempDir dir_{"slurm"};
    static inline TempDir* single_ = nullptr;
    static inline int singleCode_ = 0;
    static inline std::string singleOut_, skipWhy_, failWhy_;
};

TEST_F(SlurmRecipes, SuiteArrayThenDependentMergeIsOneMachinesRun) {
    const std::string out = dir_.file("out");
    std::string why;
    const std::string array = submit("--array=1-3 " + kScripts + "suite.sbatch " + kManifest + " " +
                                         out + " --filter " + quote(kFilter),
                                     &why);
    ASSERT_FALSE(array.empty()) << why;
    EXPECT_EQ(mergeAfter(array, out), singleCode_) << mergeOutput();
    expectSameAsOneMachine(out + "/merged/suite.json");
    // The merge says what it is: the shards and the total, not one shard's.
    const std::string summary = mergeOutput();
    EXPECT_NE(summary.find("8 cases of 360 in the manifest (shards 1-3 of 3 merged)"),
              std::string::npos)
        << summary;
    EXPECT_NE(summary.find("s wall from the first start to the last end"), std::string::npos)
        << summary;
    const json m = readJson(out + "/merged/suite.json");
    double first = 1e300, last = 0, cpu = 0;
    for (int shard = 1; shard <= 3; ++shard) {
        const json s = readJson(out + "/shard-" + std::to_string(shard) + "/suite.json");
        EXPECT_EQ(s["shard"]["index"], shard);
        EXPECT_EQ(s["shard"]["count"], 3);
        EXPECT_TRUE(s["finished"].get<bool>());
        first = std::min(first, s["started_at"].get<double>());
        last = std::max(last, s["ended_at"].get<double>());
        cpu += s["cpu_seconds"].get<double>();
    }
    EXPECT_DOUBLE_EQ(m["started_at"].get<double>(), first);
    EXPECT_DOUBLE_EQ(m["wall_seconds"].get<double>(), last - first);
    EXPECT_DOUBLE_EQ(m["cpu_seconds"].get<double>(), cpu);
}

// A shard killed while it runs (scancel) leaves a record the merge reports
// as missing, never as passed; that shard alone run again (--shard 2/3:
// an array of one task has SLURM_ARRAY_TASK_COUNT=1) and merged again gives
// the full result.
TEST_F(SlurmRecipes, KilledShardIsMissingUntilItRunsAgainAlone) {
    const std::string out = dir_.file("out");
    // Shard 2 blocks, deterministically, on writing its first case's render
    // (a FIFO that nobody reads: a hung file system), after it has recorded
    // its start.
    pipeline::SuiteOptions o;
    o.shardIndex = 2;
    o.shardCount = 3;
    o.filter = kFilter;
    const auto cases = pipeline::selectCases(pipeline::loadManifest(kManifest), o);
    ASSERT_FALSE(cases.empty());
    const std::string hang = out + "/shard-2/cases/" + cases.front().name + "/test.png";
    fs::create_directories(fs::path(hang).parent_path());
    ASSERT_EQ(mkfifo(hang.c_str(), 0644), 0);

    std::string why;
    const std::string array = submit("--array=1-3 " + kScripts + "suite.sbatch " + kManifest + " " +
                                         out + " --filter " + quote(kFilter),
                                     &why);
    ASSERT_FALSE(array.empty()) << why;
    const std::string record = out + "/shard-2/suite.json";
    for (int i = 0; i < 1200 && !fs::exists(record); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(fs::exists(record)) << "shard 2 did not start";
    EXPECT_FALSE(readJson(record)["finished"].get<bool>());
    ASSERT_EQ(shell("scancel " + array + "_2").code, 0);

    EXPECT_EQ(mergeAfter(array, out), 2) << mergeOutput();
    const json partial = readJson(out + "/merged/suite.json");
    EXPECT_EQ(partial["merged_shards"], json::array({1, 3}));
    EXPECT_EQ(partial["missing_shards"], json::array({2}));
    EXPECT_EQ(partial["exit_code"], 2);
    EXPECT_LT(partial["cases"].size(), 8u);
    const std::string summary = mergeOutput();
    EXPECT_NE(summary.find("MISSING shard 2/3: ../shard-2 started but did not finish"),
              std::string::npos)
        << summary;
    EXPECT_NE(summary.find("PARTIAL: shard 2 missing"), std::string::npos) << summary;
    const std::string junit = testing::readBytes(out + "/merged/junit.xml");
    EXPECT_NE(junit.find("<testcase name=\"shard 2/3\""), std::string::npos) << junit;

    // What an array of one task sees: shard 1/1, every case (so the rerun
    // names its shard).
    const auto alone =
        shell(withCli("sbatch --wait --array=2 --output=" + quote(dir_.file("alone.out")) + " " +
                      kScripts + "suite.sbatch " + kManifest + " " + dir_.file("alone") +
                      " --filter " + quote(kFilter) + " --list"));
    EXPECT_EQ(alone.code, 0) << alone.out;
    const std::string listed = testing::readBytes(dir_.file("alone.out"));
    EXPECT_NE(listed.find("8 cases of 360 in " + kManifest + " (shard 1/1"), std::string::npos)
        << listed;

    // The file system is back; shard 2 again, alone, then the same merge.
    fs::remove(hang);
    const std::string rerun = submit("--array=2 " + kScripts + "suite.sbatch " + kManifest + " " +
                                         out + " --filter " + quote(kFilter) + " --shard 2/3",
                                     &why);
    ASSERT_FALSE(rerun.empty()) << why;
    fs::remove_all(out + "/merged");
    EXPECT_EQ(mergeAfter(rerun, out), singleCode_) << mergeOutput();
    expectSameAsOneMachine(out + "/merged/suite.json");
}

// Frames rendered by a 3-task array into one folder, then `animate encode`
// in a job that waits for it: every frame's files byte for byte what one
// machine's run writes, figures.csv the same, a video.
TEST_F(SlurmRecipes, AnimateArrayThenDependentEncodeIsOneMachinesFrames) {
    const std::string options = " --frames 4 --size 48x36 --modes gouraud,phong";
    const std::string one = dir_.file("one"), out = dir_.file("out");
    const auto single = shell(withCli("shadediff animate teapot --threads 1 -o " + one + options));
    ASSERT_EQ(single.code, 0) << single.out;
    std::string why;
    const std::string array =
        submit("--array=1-3 " + kScripts + "animate.sbatch teapot " + out + options, &why);
    ASSERT_FALSE(array.empty()) << why;
    ASSERT_EQ(after(array, "animate-encode.sbatch", out), 0) << mergeOutput();
    int frames = 0;
    for (const auto& e : fs::directory_iterator(one + "/frames")) {
        const std::string name = "/frames/" + e.path().filename().string();
        ASSERT_TRUE(fs::is_regular_file(out + name)) << name << "\n" << mergeOutput();
        EXPECT_TRUE(testing::readBytes(one + name) == testing::readBytes(out + name))
            << name << " differs between one machine and the array";
        ++frames;
    }
    EXPECT_EQ(frames, 8);  // frame-K.png and frame-K.csv
    EXPECT_EQ(testing::readBytes(out + "/figures.csv"), testing::readBytes(one + "/figures.csv"));
    EXPECT_GT(fs::file_size(out + "/animation.mp4"), 0u);
}

// A class of three (scenes/lab's program as written, one with the
// view-vector mistake, one that does not compile) split by a 2-task array
// and merged by a dependent job: the class.csv of one machine, byte for
// byte, and its index.html but for the command and where the reports are.
TEST_F(SlurmRecipes, ValidateClassArrayThenDependentMergeIsOneMachinesClass) {
    const std::string lab = kSource + "/scenes/lab/";
    const std::string frag = testing::readBytes(lab + "shader.frag");
    const auto edited = [&](const std::string& from, const std::string& to) {
        std::string text = frag;
        const std::size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) text.replace(at, from.size(), to);
        return text;
    };
    const std::map<std::string, std::string> students = {
        {"alice", frag},
        {"bob", edited("normalize(viewPos - FragPos)", "normalize(-FragPos)")},
        {"carol", edited("vec3 N = normalize(Normal);", "vec3 N = normalise(Normal);")}};
    for (const auto& [name, text] : students) {
        dir_.write("class/" + name + "/shader.vert", testing::readBytes(lab + "shader.vert"));
        dir_.write("class/" + name + "/shader.frag", text);
    }
    const std::string args =
        "sphere-point " + lab + "lab.json " + quote(dir_.file("class") + "/*") + " ";
    const std::string one = dir_.file("one"), out = dir_.file("out");
    const auto single = shell(withCli("shadediff validate sphere-point --bindings " + lab +
                                      "lab.json --submissions " + quote(dir_.file("class") + "/*") +
                                      " --jobs 1 -o " + one));
    ASSERT_EQ(single.code, 2) << single.out;  // bob and carol do not pass
    std::string why;
    const std::string array =
        submit("--array=1-2 " + kScripts + "validate.sbatch " + args + out, &why);
    ASSERT_FALSE(array.empty()) << why;
    EXPECT_EQ(after(array, "validate-merge.sbatch", out), 2) << mergeOutput();
    const std::string csv = testing::readBytes(one + "/class.csv");
    EXPECT_EQ(testing::readBytes(out + "/merged/class.csv"), csv) << mergeOutput();
    EXPECT_NE(csv.find("bob,fail,view-vector,"), std::string::npos) << csv;
    // Each shard ran some of the class, none all of it.
    for (const char* shard : {"/shard-1/class.csv", "/shard-2/class.csv"})
        EXPECT_LT(testing::readBytes(out + shard).size(), csv.size()) << shard;
    // index.html: the same page but for its command line and the reports'
    // folder (the shards' from the merged folder).
    const auto page = [](std::string html, const std::string& prefix) {
        html = std::regex_replace(html, std::regex("Command: <code>[^<]*</code>"), "");
        return std::regex_replace(html, std::regex(prefix), "");
    };
    EXPECT_EQ(page(testing::readBytes(out + "/merged/index.html"), "\\.\\./shard-[12]/"),
              page(testing::readBytes(one + "/index.html"), "\\.\\./shard-[12]/"));
}

}  // namespace
}  // namespace shadediff
