// suite merge says what it merged: the shards and the total, the wall time
// from the first start to the last end beside the CPU sum; a missing or
// unfinished shard is named and makes the result partial (exit 2, never a
// pass); overlapping shards, shards of different counts, manifests or
// filters are bad input (exit 4). Shards here are plain results (the cluster
// runs them for real in tests/slurm).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/shard.h"
#include "pipeline/suite.h"
#include "report/suite_report.h"
#include "src/util/error.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

using pipeline::CaseResult;
using pipeline::CaseStatus;
using pipeline::SuiteResult;

// Shard I/N of a manifest (fingerprint 7) that ran from `start` to `end`
// (Unix seconds) with `cpu` CPU seconds and passed its cases.
SuiteResult shard(int index, int count, double start, double end, double cpu,
                  std::vector<std::string> cases) {
    SuiteResult s;
    s.manifest = "m.json";
    s.fingerprint = 7;
    s.manifestCases = 10;
    s.shardIndex = index;
    s.shardCount = count;
    s.dir = "shard-" + std::to_string(index);
    s.startedAt = start;
    s.endedAt = end;
    s.wallSeconds = end - start;
    s.cpuSeconds = cpu;
    int line = index * 10;
    for (const std::string& name : cases) {
        CaseResult c;
        c.spec.name = name;
        c.spec.line = line++;
        c.status = CaseStatus::Pass;
        s.cases.push_back(c);
    }
    return s;
}

ExitCode mergeError(const std::vector<SuiteResult>& shards, std::string* what) {
    try {
        pipeline::mergeSuites(shards);
    } catch (const Error& e) {
        *what = e.what();
        return e.code();
    }
    *what = "no error";
    return ExitCode::Success;
}

TEST(SuiteMerge, NamesTheShardsAndTimesTheWholeFromFirstStartToLastEnd) {
    const SuiteResult m = pipeline::mergeSuites({shard(2, 3, 105, 130, 20, {"c", "d"}),
                                                 shard(1, 3, 100, 120, 18, {"a", "b"}),
                                                 shard(3, 3, 110, 125, 15, {"e"})});
    EXPECT_EQ(m.mergedShards, (std::vector<int>{1, 2, 3}));
    EXPECT_TRUE(m.missingShards.empty());
    ASSERT_EQ(m.cases.size(), 5u);
    EXPECT_EQ(m.cases.front().spec.name, "a");  // manifest order
    EXPECT_DOUBLE_EQ(m.startedAt, 100);
    EXPECT_DOUBLE_EQ(m.endedAt, 130);
    EXPECT_DOUBLE_EQ(m.wallSeconds, 30);
    EXPECT_DOUBLE_EQ(m.cpuSeconds, 53);
    EXPECT_EQ(pipeline::suiteExitCode(m), 0);
    const std::string summary = report::suiteSummary(m);
    EXPECT_NE(summary.find("5 cases of 10 in the manifest (shards 1-3 of 3 merged): 5 pass, 0 "
                           "fail, 0 error; 30.0 s wall from the first start to the last end, "
                           "53.0 s CPU over 3 shard(s)"),
              std::string::npos)
        << summary;
    EXPECT_EQ(summary.find("shard 3/3"), std::string::npos) << summary;
}

// Cases one manifest entry expands to share its line: the merge restores
// the expansion's order (that of one run), not the names' ("m-phong" before
// "m-blinn-phong").
TEST(SuiteMerge, CasesComeBackInTheManifestsOrder) {
    SuiteResult a = shard(1, 2, 0, 1, 1, {"m-phong", "m-oren-nayar"});
    SuiteResult b = shard(2, 2, 0, 1, 1, {"m-blinn-phong", "m-cook-torrance"});
    const int order[] = {0, 3, 1, 2};
    int i = 0;
    for (SuiteResult* s : {&a, &b})
        for (CaseResult& c : s->cases) {
            c.spec.line = 5;
            c.spec.order = order[i++];
        }
    const SuiteResult m = pipeline::mergeSuites({b, a});
    std::vector<std::string> names;
    for (const CaseResult& c : m.cases) names.push_back(c.spec.name);
    EXPECT_EQ(names, (std::vector<std::string>{"m-phong", "m-blinn-phong", "m-cook-torrance",
                                               "m-oren-nayar"}));
}

TEST(SuiteMerge, AMissingOrUnfinishedShardIsNamedAndThePartialResultIsExit2) {
    SuiteResult killed = shard(2, 4, 101, 0, 0, {});
    killed.finished = false;
    SuiteResult unrecorded;  // a folder without suite.json
    unrecorded.shardIndex = 0;
    unrecorded.dir = "shard-9";
    const SuiteResult m = pipeline::mergeSuites(
        {shard(1, 4, 100, 120, 18, {"a"}), killed, unrecorded, shard(4, 4, 100, 110, 9, {"d"})});
    EXPECT_EQ(m.mergedShards, (std::vector<int>{1, 4}));
    EXPECT_EQ(m.missingShards, (std::vector<int>{2, 3}));
    EXPECT_EQ(m.cases.size(), 2u);  // every case passed, yet:
    EXPECT_EQ(pipeline::suiteExitCode(m), 2);
    const std::string summary = report::suiteSummary(m);
    for (const char* line :
         {"MISSING shard-9: no suite.json", "MISSING shard 2/4: shard-2 started but did not finish",
          "rerun it with --shard 2/4", "MISSING shard 3/4: not among the folders merged",
          "2 cases of 10 in the manifest (shards 1, 4 of 4 merged): 2 pass, 0 fail, 0 error; "
          "PARTIAL: shards 2, 3 missing"})
        EXPECT_NE(summary.find(line), std::string::npos) << line << "\n" << summary;
    // JUnit readers see an error per missing shard.
    const std::string junit = report::junitXml(m);
    EXPECT_NE(junit.find("errors=\"3\""), std::string::npos) << junit;
    EXPECT_NE(junit.find("<testcase name=\"shard 3/4\""), std::string::npos) << junit;
    // The unfinished shard's own record is not a pass either.
    EXPECT_EQ(pipeline::suiteExitCode(killed), 2);
    EXPECT_NE(report::junitXml(killed).find("errors=\"1\""), std::string::npos);
}

TEST(SuiteMerge, OverlappingShardsOrOtherManifestsAreBadInput) {
    std::string what;
    EXPECT_EQ(mergeError({shard(1, 2, 0, 1, 1, {"a"}), shard(1, 2, 0, 1, 1, {"b"})}, &what),
              ExitCode::BadInput);
    EXPECT_NE(what.find("shard 1/2 is in both shard-1 and shard-1"), std::string::npos) << what;
    // A shard of another count (an array of one task run without --shard: 1/1).
    EXPECT_EQ(mergeError({shard(1, 3, 0, 1, 1, {"a"}), shard(1, 1, 0, 1, 1, {"b"})}, &what),
              ExitCode::BadInput);
    EXPECT_NE(what.find("shards of different counts overlap (rerun a shard with --shard I/3)"),
              std::string::npos)
        << what;
    SuiteResult other = shard(2, 2, 0, 1, 1, {"b"});
    other.fingerprint = 8;
    EXPECT_EQ(mergeError({shard(1, 2, 0, 1, 1, {"a"}), other}, &what), ExitCode::BadInput);
    EXPECT_NE(what.find("ran another manifest"), std::string::npos) << what;
    SuiteResult filtered = shard(2, 2, 0, 1, 1, {"b"});
    filtered.filter = "^b";
    EXPECT_EQ(mergeError({shard(1, 2, 0, 1, 1, {"a"}), filtered}, &what), ExitCode::BadInput);
    EXPECT_NE(what.find("--filter"), std::string::npos) << what;
    EXPECT_EQ(mergeError({shard(1, 2, 0, 1, 1, {"a"}), shard(2, 2, 0, 1, 1, {"a"})}, &what),
              ExitCode::BadInput);
    EXPECT_NE(what.find("case \"a\" is in both"), std::string::npos) << what;
}

TEST(SuiteMerge, TheRecordsRoundTripThroughSuiteJson) {
    SuiteResult started = shard(2, 3, 1.5e9, 0, 0, {});
    started.finished = false;
    started.filter = "^t";
    const auto j = report::suiteJson(started, "shadediff suite m.json");
    EXPECT_FALSE(j["finished"].get<bool>());
    EXPECT_TRUE(j["ended_at"].is_null());
    EXPECT_EQ(j["exit_code"], 2);
    const testing::TempDir dir("suite-merge");
    const SuiteResult back = report::readSuiteJson(dir.write("suite.json", j.dump(2)));
    EXPECT_FALSE(back.finished);
    EXPECT_EQ(back.filter, "^t");
    EXPECT_DOUBLE_EQ(back.startedAt, 1.5e9);
    EXPECT_EQ(back.shardIndex, 2);
    EXPECT_EQ(pipeline::describeShards({5, 1, 2, 3, 7, 8}), "1-3, 5, 7, 8");
    EXPECT_EQ(pipeline::describeShards({2}), "2");
}

}  // namespace
}  // namespace shadediff
