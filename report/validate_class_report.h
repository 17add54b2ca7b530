// shadediff::report — what `shadediff validate --submissions` leaves in its
// folder: class.csv (a row per submission), class.json (the same, read back
// by `validate merge`), junit.xml (a testcase per submission) and index.html
// (the class at a glance: each mistake with how many submissions make it,
// then a row per submission linking its report).
#pragma once

#include <string>

#include "pipeline/validate_class.h"

namespace shadediff::report {

inline constexpr const char* kClassSchema = "shadediff-validate-class/1";

// The header is "submission,verdict,findings,failing_probes,error"; lists
// are space-separated; fields are quoted as RFC 4180 asks.
std::string classCsv(const pipeline::ClassResult& r);
std::string classJson(const pipeline::ClassResult& r, const std::string& commandLine);
// Throws Error(BadInput) at `path` for a text that is not a class.json.
pipeline::ClassResult parseClassJson(const std::string& path, const std::string& text);
std::string classJunit(const pipeline::ClassResult& r);
std::string classHtml(const pipeline::ClassResult& r, const std::string& commandLine);
// A line per verdict and the mistakes' counts, for the terminal.
std::string classSummary(const pipeline::ClassResult& r);

// Writes class.csv, class.json, junit.xml and index.html into `dir`, and
// the JUnit also to `junitPath` when not empty ("-": stdout).
void writeClassReport(const pipeline::ClassResult& r, const std::string& dir,
                      const std::string& commandLine, const std::string& junitPath = "");

}  // namespace shadediff::report
