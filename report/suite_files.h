// shadediff::report — what `shadediff suite` prints beside its summary (the
// cases --list names, where the summary page is, a merge's missing shards)
// and the shards' folders `suite merge` reads.
#pragma once

#include <string>
#include <vector>

#include "pipeline/suite.h"

namespace shadediff::report {

// suite --list: a line per case of this shard (name, scene, what it
// compares), then how many of how many, and how many --filter left out.
std::string suiteCasesText(const pipeline::Manifest& manifest, const pipeline::SuiteOptions& o);

// "summary: PATH" of index.html in `dir` (absolute).
std::string suitePageLine(const std::string& dir);

// suite merge: each folder's suite.json, its cases' files as seen from
// `out`, merged (pipeline::mergeSuites: a folder without one is a shard
// that never started, counted as missing); then creates `out`, throwing
// Error(BadInput) when it cannot.
pipeline::SuiteResult mergeSuiteFolders(const std::vector<std::string>& dirs,
                                        const std::string& out);

// What a merge with shards missing prints on stderr; empty when none is.
std::string suiteMergeProblems(const pipeline::SuiteResult& merged);

}  // namespace shadediff::report
