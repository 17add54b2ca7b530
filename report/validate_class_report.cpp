#include "report/validate_class_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include <kainjow/mustache.hpp>
#include <nlohmann/json.hpp>

#include "report/page.h"
#include "report/plot.h"
#include "src/util/embedded.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/json_schema.h"

namespace shadediff {
namespace report {
namespace {

using pipeline::ClassResult;
using pipeline::ClassRow;
using pipeline::SubmissionVerdict;
using json = nlohmann::json;

constexpr SubmissionVerdict kVerdicts[] = {
    SubmissionVerdict::Pass,      SubmissionVerdict::Fail,    SubmissionVerdict::CompileError,
    SubmissionVerdict::LinkError, SubmissionVerdict::Timeout, SubmissionVerdict::Error};

std::string joined(const std::vector<std::string>& items) {
    std::string s;
    for (const std::string& i : items) s += (s.empty() ? "" : " ") + i;
    return s;
}

// RFC 4180: a field with a comma, a quote or a line break is quoted, its
// quotes doubled.
std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

// Each catalogue id with the submissions that make it, most first (ties by id).
std::vector<std::pair<std::string, int>> mistakeCounts(const ClassResult& r) {
    std::map<std::string, int> counts;
    for (const ClassRow& row : r.rows)
        for (const std::string& f : row.findings) ++counts[f];
    std::vector<std::pair<std::string, int>> out(counts.begin(), counts.end());
    std::stable_sort(out.begin(), out.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    return out;
}

const char* adviceOf(const std::string& id) {
    for (pipeline::Finding f : pipeline::kFindings)
        if (id == pipeline::toString(f)) return pipeline::findingAdvice(f);
    return "";
}

std::string fmt(const char* format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return b;
}

}  // namespace

std::string classCsv(const ClassResult& r) {
    std::string out = "submission,verdict,findings,failing_probes,error\n";
    for (const ClassRow& row : r.rows)
        out += csvField(row.submission) + "," + pipeline::toString(row.verdict) + "," +
               csvField(joined(row.findings)) + "," + csvField(joined(row.failingProbes)) + "," +
               csvField(row.error) + "\n";
    return out;
}

std::string classJson(const ClassResult& r, const std::string& commandLine) {
    json j = {{"schema", kClassSchema},
              {"command", commandLine},
              {"shard", {{"index", r.shardIndex}, {"count", r.shardCount}}},
              {"submissions", r.submissions},
              {"wall_seconds", r.wallSeconds},
              {"rows", json::array()}};
    for (const ClassRow& row : r.rows)
        j["rows"].push_back(json::parse(pipeline::classRowJson(row)));
    return j.dump(2) + "\n";
}

ClassResult parseClassJson(const std::string& path, const std::string& text) {
    const json j = parseJsonText(path, text, "a class.json");
    if (!j.is_object() || j.value("schema", std::string()) != kClassSchema)
        throw Error(ExitCode::BadInput, {path, 0, 0},
                    std::string("not a class.json of validate --submissions (schema ") +
                        kClassSchema + ")");
    ClassResult r;
    try {
        r.shardIndex = j.at("shard").at("index").get<int>();
        r.shardCount = j.at("shard").at("count").get<int>();
        r.submissions = j.at("submissions").get<std::vector<std::string>>();
        r.wallSeconds = j.value("wall_seconds", 0.0);
        for (const json& row : j.at("rows"))
            r.rows.push_back(pipeline::parseClassRow(path, row.dump()));
    } catch (const json::exception& e) {
        throw Error(ExitCode::BadInput, {path, 0, 0}, std::string("not a class.json: ") + e.what());
    }
    return r;
}

std::string classJunit(const ClassResult& r) {
    int failures = 0, errors = 0;
    double total = 0;
    for (const ClassRow& row : r.rows) {
        failures += row.verdict == SubmissionVerdict::Fail;
        errors += row.verdict != SubmissionVerdict::Fail && row.verdict != SubmissionVerdict::Pass;
        total += row.seconds;
    }
    const std::string counts = "tests=\"" + std::to_string(r.rows.size()) + "\" failures=\"" +
                               std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
                               "\" time=\"" + fmt("%.3f", total) + "\"";
    std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += "<testsuites name=\"shadediff.validate\" " + counts + ">\n";
    x += "  <testsuite name=\"shadediff.validate\" " + counts + " skipped=\"0\">\n";
    x += "    <properties>\n      <property name=\"shard\" value=\"" +
         std::to_string(r.shardIndex) + "/" + std::to_string(r.shardCount) +
         "\"/>\n    </properties>\n";
    for (const ClassRow& row : r.rows) {
        x += "    <testcase name=\"" + plot::xmlEscape(row.submission) +
             "\" classname=\"shadediff.validate\" time=\"" + fmt("%.3f", row.seconds) + "\">\n";
        if (!row.report.empty())
            x += "      <properties>\n        <property name=\"attachment\" value=\"" +
                 plot::xmlEscape(row.report) + "\"/>\n      </properties>\n";
        if (row.verdict == SubmissionVerdict::Fail) {
            const std::string m =
                "mistakes: " + (row.findings.empty() ? "none catalogued" : joined(row.findings)) +
                "; failing probes: " + joined(row.failingProbes);
            x += "      <failure message=\"" + plot::xmlEscape(m) + "\" type=\"fail\">" +
                 plot::xmlEscape(m) + "</failure>\n";
        } else if (row.verdict != SubmissionVerdict::Pass) {
            x += "      <error message=\"" + plot::xmlEscape(row.error) + "\" type=\"" +
                 pipeline::toString(row.verdict) + "\">" + plot::xmlEscape(row.error) +
                 "</error>\n";
        }
        x += "    </testcase>\n";
    }
    x += "  </testsuite>\n</testsuites>\n";
    return x;
}

std::string classHtml(const ClassResult& r, const std::string& commandLine) {
    using kainjow::mustache::data;
    using kainjow::mustache::list;
    data view;
    view.set("total", std::to_string(r.rows.size()));
    view.set("command", commandLine);
    list verdicts;
    std::vector<std::pair<SubmissionVerdict, int>> present;
    for (SubmissionVerdict v : kVerdicts) {
        const int n = int(std::count_if(r.rows.begin(), r.rows.end(),
                                        [&](const ClassRow& row) { return row.verdict == v; }));
        if (n > 0) present.push_back({v, n});
    }
    for (std::size_t i = 0; i < present.size(); ++i) {
        data d;
        d.set("verdict", pipeline::toString(present[i].first));
        d.set("count", std::to_string(present[i].second));
        d.set("last", i + 1 == present.size());
        verdicts.push_back(d);
    }
    view.set("verdicts", verdicts);
    const auto counts = mistakeCounts(r);
    list mistakes;
    for (const auto& [id, n] : counts) {
        data d;
        d.set("id", id);
        d.set("count", std::to_string(n));
        d.set("width", std::to_string(int(200.0 * n / std::max<std::size_t>(1, r.rows.size()))));
        d.set("advice", adviceOf(id));
        mistakes.push_back(d);
    }
    view.set("mistakes", mistakes);
    view.set("hasMistakes", !counts.empty());
    list rows;
    for (const ClassRow& row : r.rows) {
        data d;
        d.set("submission", row.submission);
        d.set("verdict", pipeline::toString(row.verdict));
        d.set("findings", row.findings.empty() ? "-" : joined(row.findings));
        d.set("probes", row.failingProbes.empty() ? "-" : joined(row.failingProbes));
        d.set("error", row.error);
        if (!row.report.empty()) d.set("report", row.report);
        rows.push_back(d);
    }
    view.set("rows", rows);
    return renderPage("class.html.mustache", view, "validate: class template");
}

std::string classSummary(const ClassResult& r) {
    std::string out;
    for (const ClassRow& row : r.rows) {
        out += std::string(pipeline::toString(row.verdict)) + "  " + row.submission;
        if (!row.findings.empty()) out += "  " + joined(row.findings);
        if (!row.error.empty()) out += "  " + row.error;
        out += "\n";
    }
    for (const auto& [id, n] : mistakeCounts(r))
        out += id + ": " + std::to_string(n) + " of " + std::to_string(r.rows.size()) +
               " submissions\n";
    int passed = 0;
    for (const ClassRow& row : r.rows) passed += row.verdict == SubmissionVerdict::Pass;
    out += std::to_string(passed) + " of " + std::to_string(r.rows.size()) + " submissions pass (" +
           fmt("%.1f", r.wallSeconds) + " s)\n";
    return out;
}

void writeClassReport(const ClassResult& r, const std::string& dir, const std::string& commandLine,
                      const std::string& junitPath) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error(ExitCode::BadInput, "cannot create folder " + dir + ": " + ec.message());
    const std::string junit = classJunit(r);
    writeFileAtomically(dir + "/class.csv", classCsv(r));
    writeFileAtomically(dir + "/class.json", classJson(r, commandLine));
    writeFileAtomically(dir + "/junit.xml", junit);
    writeFileAtomically(dir + "/index.html", classHtml(r, commandLine));
    if (!junitPath.empty()) writeOutput(junitPath, junit);
}

}  // namespace report
}  // namespace shadediff
