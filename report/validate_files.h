// shadediff::report — where `shadediff validate` puts its result and what it
// prints: one submission's files (a class's row, the report folder,
// validate.json) and text, a class's text, and the shards `validate merge`
// reads.
#pragma once

#include <string>
#include <vector>

#include "pipeline/validate.h"
#include "pipeline/validate_class.h"

namespace shadediff::report {

struct ValidateFiles {
    std::string row;             // a class's child: its row (JSON) goes here; empty: none
    std::string submissionName;  // the row's submission
    std::string dir;             // report.html, validate.json and the images; empty: none
    std::string json;            // validate.json's content ("-": stdout); empty: none
};

// Writes the files `f` names, in that order, and returns what validate
// prints: the summary and, with a folder, "report: PATH" (absolute).
std::string writeValidateFiles(const pipeline::ValidateResult& r, const ValidateFiles& f,
                               const std::string& commandLine);

// What validate --submissions prints: the summary and "class: PATH" of
// class.csv in `dir` (absolute).
std::string classText(const pipeline::ClassResult& r, const std::string& dir);

// validate merge: each folder's class.json, every row's report as seen from
// `out`. Throws Error(BadInput) for a folder without a class.json.
std::vector<pipeline::ClassResult> readClassShards(const std::vector<std::string>& dirs,
                                                   const std::string& out);

}  // namespace shadediff::report
