#include "report/suite_files.h"

#include <filesystem>

#include "pipeline/shard.h"
#include "report/appendf.h"
#include "report/suite_report.h"
#include "src/util/error.h"

namespace shadediff::report {

namespace fs = std::filesystem;

std::string suiteCasesText(const pipeline::Manifest& manifest, const pipeline::SuiteOptions& o) {
    std::size_t filtered = 0;
    const std::vector<pipeline::SuiteCase> cases = pipeline::selectCases(manifest, o, &filtered);
    std::string text;
    for (const pipeline::SuiteCase& c : cases)
        appendf(text, "%s  %s %s\n", c.name.c_str(), c.scene.c_str(),
                pipeline::describeCase(c).c_str());
    appendf(text, "%zu cases of %zu in %s (shard %d/%d, %zu left out by --filter)\n", cases.size(),
            manifest.cases.size(), manifest.file.c_str(), o.shardIndex, o.shardCount, filtered);
    return text;
}

std::string suitePageLine(const std::string& dir) {
    return "summary: " + fs::absolute(fs::path(dir) / "index.html").string() + "\n";
}

pipeline::SuiteResult mergeSuiteFolders(const std::vector<std::string>& dirs,
                                        const std::string& out) {
    std::vector<pipeline::SuiteResult> shards;
    const fs::path to = fs::absolute(out);
    for (const std::string& dir : dirs) {
        const fs::path record = fs::path(dir) / "suite.json";
        std::error_code ec;
        // A folder without a record (or none at all): a shard that never
        // started; mergeSuites counts it as missing.
        pipeline::SuiteResult s;
        s.shardIndex = 0;
        if (fs::exists(record, ec)) s = readSuiteJson(record.string());
        // Each case's files as seen from the merged folder.
        s.dir = fs::relative(fs::absolute(dir), to).generic_string();
        shards.push_back(std::move(s));
    }
    pipeline::SuiteResult m = pipeline::mergeSuites(shards);
    std::error_code ec;
    fs::create_directories(to, ec);
    if (ec || !fs::is_directory(to))
        throw Error(ExitCode::BadInput,
                    "suite merge: cannot create the output folder " + out + ": " + ec.message());
    return m;
}

std::string suiteMergeProblems(const pipeline::SuiteResult& m) {
    if (m.missingShards.empty()) return {};
    std::string text;
    appendf(text, "shadediff: suite merge: partial: shard%s %s of %d missing (exit 2 at least)\n",
            m.missingShards.size() > 1 ? "s" : "",
            pipeline::describeShards(m.missingShards).c_str(), m.shardCount);
    return text;
}

}  // namespace shadediff::report
