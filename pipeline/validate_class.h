// shadediff::pipeline — `shadediff validate --submissions`: a whole class.
// Every submission (a folder with the files a bindings file names) is
// validated in its own child process under a time limit, so that a shader
// that loops forever (llvmpipe hangs on one) or crashes the driver costs one
// row, not the class. The child is a command the caller gives (the CLI runs
// itself); it writes its row as JSON (classRowJson). Plain data in and out;
// report/validate_class_report.h writes class.csv, index.html and JUnit.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "pipeline/validate.h"
#include "src/util/error.h"

namespace shadediff::pipeline {

// A submission's verdict: the class.csv "verdict" column.
enum class SubmissionVerdict { Pass, Fail, CompileError, LinkError, Timeout, Error };
const char* toString(SubmissionVerdict v);  // "pass", "fail", "compile-error", "link-error",
                                            // "timeout", "error"

struct ClassRow {
    std::string submission;  // the folder's name
    SubmissionVerdict verdict = SubmissionVerdict::Error;
    std::vector<std::string> findings;       // catalogue ids, catalogue order
    std::vector<std::string> failingProbes;  // probe names, validate's order
    std::string error;   // compile-error, link-error, timeout, error: the message's first line
    std::string report;  // its report folder, relative to the class's folder; empty: none
    double seconds = 0;  // wall time of its process
};

// The row of a validated submission, and of one that threw (a
// raster::ProgramError's fault gives compile-error, link-error or error).
ClassRow classRowOf(const std::string& submission, const ValidateResult& r);
ClassRow classRowOfError(const std::string& submission, const std::exception& e);

// The row as JSON (one object), and back; parseClassRow throws
// Error(BadInput) at `path` for a text that is not one.
std::string classRowJson(const ClassRow& row);
ClassRow parseClassRow(const std::string& path, const std::string& text);

struct Submission {
    std::string name;  // the folder's last component
    std::string dir;   // the folder
};

// The folders a glob pattern ("class/*") names, sorted by name; files are
// left out. Throws Error(Usage) when it names no folder, Error(BadInput)
// when two folders share a name.
std::vector<Submission> findSubmissions(const std::string& pattern);

struct ClassOptions {
    std::string dir;                     // the class's folder: DIR/submissions/NAME/ per submission
    int jobs = 1;                        // submissions run at once (child processes), >= 1
    int shardIndex = 1, shardCount = 1;  // run those with shardOf(name, count) == index
    double timeoutSeconds = 60;          // per submission; then its process group is killed
    // The child's command line (argv[0] a path) for `s`; it writes its row
    // to `rowFile` and its report into `reportDir`. Its output goes to
    // DIR/submissions/NAME/log.txt.
    std::function<std::vector<std::string>(const Submission& s, const std::string& rowFile,
                                           const std::string& reportDir)>
        command;
    // Called after each submission (serialised).
    std::function<void(std::size_t done, std::size_t total)> progress;
};

struct ClassResult {
    std::vector<std::string> submissions;  // every submission of the class (all shards), sorted
    std::vector<ClassRow> rows;            // this shard's, in name order
    int shardIndex = 1, shardCount = 1;
    double wallSeconds = 0;
    bool pass() const;  // every row passes
};

// Runs the class. Throws Error(BadInput) when DIR cannot be made.
ClassResult validateClass(const std::vector<Submission>& submissions, const ClassOptions& options);

// Joins shards into one class: every submission once. Throws Error(BadInput)
// naming a submission two shards both have, one no shard has, or shards of
// different classes.
ClassResult mergeClasses(const std::vector<ClassResult>& shards);

}  // namespace shadediff::pipeline
