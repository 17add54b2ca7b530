// shadediff::report — what `shadediff suite` leaves in its folder, from a
// pipeline::SuiteResult: suite.json (schema shadediff-suite/2, docs/suite.md;
// read back by `suite merge`), junit.xml (one testcase per case, as Jenkins,
// GitLab and GitHub test reporters read it) and index.html (a row per case,
// failing first, sortable, linking each case's images and comparison).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/suite.h"

namespace shadediff::report {

inline constexpr const char* kSuiteSchema = "shadediff-suite/2";

nlohmann::ordered_json suiteJson(const pipeline::SuiteResult& result,
                                 const std::string& commandLine);
// suite.json back into a result (paths as written: relative to its folder).
// Throws Error(BadInput) "FILE: not a shadediff-suite/2 file: ..." .
pipeline::SuiteResult readSuiteJson(const std::string& path);

// JUnit XML: <testsuites><testsuite> with a <testcase> per case; a failing
// case has <failure message="the figures">, a case that could not run
// <error>; properties name the reference, the figures and the heatmap
// (property "attachment", and [[ATTACHMENT|path]] in system-out, the form
// Jenkins' and GitLab's JUnit readers take).
std::string junitXml(const pipeline::SuiteResult& result);

// The HTML summary.
std::string suiteHtml(const pipeline::SuiteResult& result, const std::string& commandLine);

// Writes suite.json, junit.xml and index.html into `dir`, and the JSON and
// JUnit also to `jsonPath` / `junitPath` when not empty ("-": stdout).
void writeSuiteReport(const pipeline::SuiteResult& result, const std::string& dir,
                      const std::string& commandLine, const std::string& jsonPath = "",
                      const std::string& junitPath = "");

// The lines `suite` prints: one per case (verdict, name, figure), then the counts.
std::string suiteSummary(const pipeline::SuiteResult& result);

}  // namespace shadediff::report
