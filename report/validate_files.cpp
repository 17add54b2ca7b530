#include "report/validate_files.h"

#include <filesystem>

#include "report/validate_class_report.h"
#include "report/validate_report.h"
#include "src/util/files.h"

namespace shadediff::report {

namespace fs = std::filesystem;

std::string writeValidateFiles(const pipeline::ValidateResult& r, const ValidateFiles& f,
                               const std::string& commandLine) {
    if (!f.row.empty())
        writeOutput(f.row, pipeline::classRowJson(pipeline::classRowOf(f.submissionName, r)));
    if (!f.dir.empty()) writeValidateReport(r, f.dir, commandLine);
    if (!f.json.empty()) writeOutput(f.json, validateJson(r, commandLine, false));
    std::string text = validateSummary(r);
    if (!f.dir.empty())
        text += "report: " + fs::absolute(fs::path(f.dir) / "report.html").string() + "\n";
    return text;
}

std::string classText(const pipeline::ClassResult& r, const std::string& dir) {
    return classSummary(r) + "class: " + (fs::absolute(dir) / "class.csv").string() + "\n";
}

std::vector<pipeline::ClassResult> readClassShards(const std::vector<std::string>& dirs,
                                                   const std::string& out) {
    const fs::path to = fs::absolute(out);
    std::vector<pipeline::ClassResult> shards;
    for (const std::string& d : dirs) {
        const std::string path = (fs::path(d) / "class.json").string();
        pipeline::ClassResult r = parseClassJson(path, readTextFile(path));
        // Each submission's report as seen from the merged folder.
        for (pipeline::ClassRow& row : r.rows)
            if (!row.report.empty())
                row.report = fs::relative(fs::absolute(d) / row.report, to).string();
        shards.push_back(std::move(r));
    }
    return shards;
}

}  // namespace shadediff::report
