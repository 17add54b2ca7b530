#include "report/suite_report.h"
#include "report/page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include <kainjow/mustache.hpp>

#include "pipeline/shard.h"
#include "report/plot.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/json_schema.h"

namespace shadediff {
namespace report {
namespace {

using json = nlohmann::ordered_json;
using kainjow::mustache::data;
using pipeline::CaseResult;
using pipeline::CaseStatus;
using pipeline::SuiteCase;
using pipeline::SuiteResult;
using plot::xmlEscape;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
// null stands for +inf (PSNR of equal images, an update's max) except for
// interior_max, where it is a figure over no pixels (NaN).
double numberOf(const nlohmann::json& j, const char* key) {
    if (j.contains(key) && j[key].is_number()) return j[key].get<double>();
    const std::string_view k(key);
    return k == "interior_max" || k.starts_with("flip_") ? std::numeric_limits<double>::quiet_NaN()
                                                         : std::numeric_limits<double>::infinity();
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

std::string hex(std::uint64_t v) {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
    return b;
}

// Each figure and timing by its suite.json key: one list for writing and reading.
using pipeline::CaseFigures;
using pipeline::CaseTimings;
constexpr std::pair<const char*, double CaseFigures::*> kFigureDoubles[] = {
    {"percent_over", &CaseFigures::percentOver},
    {"max", &CaseFigures::max},
    {"rms", &CaseFigures::rms},
    {"mean", &CaseFigures::mean},
    {"all_max", &CaseFigures::allMax},
    {"all_rms", &CaseFigures::allRms},
    {"psnr", &CaseFigures::psnr},
    {"interior_max", &CaseFigures::interiorMax},
    {"flip_mean", &CaseFigures::flipMean},
    {"flip_max", &CaseFigures::flipMax},
    {"flip_percentile", &CaseFigures::flipPercentile}};
constexpr std::pair<const char*, std::uint64_t CaseFigures::*> kFigureCounts[] = {
    {"pixels", &CaseFigures::pixels}, {"over", &CaseFigures::over}};
constexpr std::pair<const char*, int CaseFigures::*> kFigurePixels[] = {
    {"max_x", &CaseFigures::maxX}, {"max_y", &CaseFigures::maxY}};
constexpr std::pair<const char*, double CaseTimings::*> kTimings[] = {
    {"scene", &CaseTimings::sceneSeconds},         {"setup", &CaseTimings::setupSeconds},
    {"context", &CaseTimings::contextSeconds},     {"render", &CaseTimings::renderSeconds},
    {"reference", &CaseTimings::referenceSeconds}, {"compare", &CaseTimings::compareSeconds},
    {"write", &CaseTimings::writeSeconds},         {"total", &CaseTimings::totalSeconds}};

// A case's "flip" rule as the manifest writes it; null when it has none.
json flipRuleJson(const compare::FlipRule& rule) {
    if (!rule.any()) return nullptr;
    json j = json::object();
    if (rule.failMean == rule.failMean) j["mean"] = rule.failMean;
    if (rule.percentile == rule.percentile)
        j["percentile"] = {rule.percentile, rule.percentileThreshold};
    return j;
}

compare::FlipRule flipRuleOf(const nlohmann::json& j) {
    compare::FlipRule rule;
    if (j.is_null()) return rule;
    if (j.contains("mean")) rule.failMean = j["mean"].get<double>();
    if (j.contains("percentile")) {
        rule.percentile = j["percentile"][0].get<double>();
        rule.percentileThreshold = j["percentile"][1].get<double>();
    }
    return rule;
}

json caseJson(const CaseResult& c) {
    const SuiteCase& s = c.spec;
    json j;
    j["name"] = s.name;
    j["status"] = pipeline::toString(c.status);
    j["message"] = c.message;
    j["error_code"] = c.errorCode;
    j["case"] = {
        {"line", s.line},
        {"order", s.order},
        {"scene", s.scene},
        {"scene_file", s.sceneFile},
        {"renderer", pipeline::toString(s.renderer)},
        {"shading", toString(s.shading)},
        {"reflection", s.reflectionSet ? json(toString(s.reflection)) : json(nullptr)},
        {"width", s.width},
        {"height", s.height},
        {"msaa", s.msaa},
        {"spp", s.spp},
        {"against", pipeline::toString(s.against)},
        {"golden", s.against == pipeline::Against::Golden ? json(s.golden) : json(nullptr)},
        {"fail", s.fail},
        {"fail_percent", s.failPercent},
        {"metric", pipeline::toString(s.metric)},
        {"mask", pipeline::toString(s.mask)},
        {"flip", flipRuleJson(s.flipRule)}};
    j["reference"] = c.referenceKind;
    json& f = j["figures"];
    for (const auto& [key, field] : kFigureCounts) f[key] = c.figures.*field;
    for (const auto& [key, field] : kFigurePixels) f[key] = c.figures.*field;
    for (const auto& [key, field] : kFigureDoubles) f[key] = number(c.figures.*field);
    json& t = j["seconds"];
    for (const auto& [key, field] : kTimings) t[key] = c.timings.*field;
    j["threads"] = c.threads;
    if (!c.update.action.empty())
        j["update"] = {{"action", c.update.action},
                       {"max", number(c.update.max)},
                       {"rms", c.update.rms},
                       {"differing", c.update.differing}};
    j["files"] = {
        {"test", c.test}, {"reference", c.reference}, {"heatmap", c.heatmap}, {"compare", c.json}};
    return j;
}

template <typename E, std::size_t N>
E enumOf(const nlohmann::json& j, const char* key, const E (&values)[N]) {
    const auto v = parseEnum(j.at(key).get<std::string>(), values);
    if (!v) throw std::runtime_error(std::string("bad \"") + key + "\"");
    return *v;
}

CaseResult caseFromJson(const nlohmann::json& j) {
    CaseResult c;
    SuiteCase& s = c.spec;
    s.name = j.at("name").get<std::string>();
    const std::string status = j.at("status").get<std::string>();
    c.status = status == "pass"   ? CaseStatus::Pass
               : status == "fail" ? CaseStatus::Fail
                                  : CaseStatus::Error;
    c.message = j.at("message").get<std::string>();
    c.errorCode = j.at("error_code").get<int>();
    const nlohmann::json& k = j.at("case");
    s.line = k.at("line").get<int>();
    s.order = k.value("order", -1);
    s.scene = k.at("scene").get<std::string>();
    s.sceneFile = k.at("scene_file").get<std::string>();
    s.renderer = enumOf(k, "renderer", pipeline::kRenderers);
    s.shading = enumOf(k, "shading", kShadings);
    s.reflectionSet = !k.at("reflection").is_null();
    if (s.reflectionSet) s.reflection = enumOf(k, "reflection", kReflections);
    s.width = k.at("width").get<int>();
    s.height = k.at("height").get<int>();
    s.msaa = k.at("msaa").get<int>();
    s.spp = k.at("spp").get<int>();
    s.against = enumOf(k, "against", pipeline::kAgainst);
    if (!k.at("golden").is_null()) s.golden = k.at("golden").get<std::string>();
    s.fail = k.at("fail").get<double>();
    s.failPercent = k.at("fail_percent").get<double>();
    s.metric = enumOf(k, "metric", pipeline::kSuiteMetrics);
    s.mask = enumOf(k, "mask", pipeline::kSuiteMasks);
    if (k.contains("flip")) s.flipRule = flipRuleOf(k["flip"]);
    c.referenceKind = j.at("reference").get<std::string>();
    const nlohmann::json& f = j.at("figures");
    for (const auto& [key, field] : kFigureCounts)
        c.figures.*field = f.at(key).get<std::uint64_t>();
    for (const auto& [key, field] : kFigurePixels) c.figures.*field = f.at(key).get<int>();
    for (const auto& [key, field] : kFigureDoubles) c.figures.*field = numberOf(f, key);
    const nlohmann::json& t = j.at("seconds");
    for (const auto& [key, field] : kTimings) c.timings.*field = t.at(key).get<double>();
    c.threads = j.at("threads").get<int>();
    if (j.contains("update")) {
        const nlohmann::json& u = j["update"];
        c.update.action = u.at("action").get<std::string>();
        c.update.max = numberOf(u, "max");
        c.update.rms = u.at("rms").get<double>();
        c.update.differing = u.at("differing").get<std::uint64_t>();
    }
    const nlohmann::json& files = j.at("files");
    c.test = files.at("test").get<std::string>();
    c.reference = files.at("reference").get<std::string>();
    c.heatmap = files.at("heatmap").get<std::string>();
    c.json = files.at("compare").get<std::string>();
    return c;
}

struct Counts {
    std::size_t pass = 0, fail = 0, error = 0;
};
Counts count(const SuiteResult& r) {
    Counts n;
    for (const CaseResult& c : r.cases)
        (c.status == CaseStatus::Pass ? n.pass : c.status == CaseStatus::Fail ? n.fail : n.error)++;
    return n;
}

// The cases in the summary's order: failing and erring first, then by the
// bounded error relative to its bound, largest first.
std::vector<const CaseResult*> summaryOrder(const SuiteResult& r) {
    std::vector<const CaseResult*> out;
    for (const CaseResult& c : r.cases) out.push_back(&c);
    auto rank = [](const CaseResult* c) { return c->status == CaseStatus::Pass ? 1 : 0; };
    auto ratio = [](const CaseResult* c) {
        return c->spec.fail > 0 ? c->figures.max / c->spec.fail : c->figures.max;
    };
    std::stable_sort(out.begin(), out.end(), [&](const CaseResult* a, const CaseResult* b) {
        if (rank(a) != rank(b)) return rank(a) < rank(b);
        return ratio(a) > ratio(b);
    });
    return out;
}

// Which shard(s) a result holds: "shard 2/3", or a merge's "shards 1-3 of 3
// merged".
std::string shardText(const SuiteResult& r) {
    if (r.shards.empty())
        return "shard " + std::to_string(r.shardIndex) + "/" + std::to_string(r.shardCount);
    return "shard" + std::string(r.mergedShards.size() == 1 ? " " : "s ") +
           (r.mergedShards.empty() ? "none" : pipeline::describeShards(r.mergedShards)) + " of " +
           std::to_string(r.shardCount) + " merged";
}

// Wall and CPU time: a merge's wall time is from its first shard's start to
// its last one's end, its CPU time the shards' sum.
std::string timeText(const SuiteResult& r) {
    if (r.shards.empty())
        return fmt("%.1f", r.wallSeconds) + " s with " + std::to_string(r.jobs) + " job(s) x " +
               std::to_string(r.threadsPerJob) + " thread(s), " + fmt("%.1f", r.cpuSeconds) +
               " s CPU";
    return fmt("%.1f", r.wallSeconds) + " s wall from the first start to the last end, " +
           fmt("%.1f", r.cpuSeconds) + " s CPU over " + std::to_string(r.mergedShards.size()) +
           " shard(s)";
}

}  // namespace

json suiteJson(const SuiteResult& r, const std::string& commandLine) {
    json j;
    j["schema"] = kSuiteSchema;
    j["command"] = commandLine;
    j["manifest"] = {{"file", r.manifest},
                     {"description", r.description},
                     {"fingerprint", hex(r.fingerprint)},
                     {"cases", r.manifestCases}};
    j["shard"] = {{"index", r.shardIndex}, {"count", r.shardCount}};
    j["filter"] = r.filter;
    j["filtered"] = r.filtered;
    j["jobs"] = r.jobs;
    j["threads_per_job"] = r.threadsPerJob;
    j["finished"] = r.finished;
    j["started_at"] = r.startedAt;
    j["ended_at"] = r.finished ? json(r.endedAt) : json(nullptr);
    j["wall_seconds"] = r.wallSeconds;
    j["cpu_seconds"] = r.cpuSeconds;
    j["scenes"] = {{"loaded", r.scenes}, {"seconds", r.sceneSeconds}};
    const Counts n = count(r);
    j["counts"] = {
        {"cases", r.cases.size()}, {"pass", n.pass}, {"fail", n.fail}, {"error", n.error}};
    j["exit_code"] = pipeline::suiteExitCode(r);
    if (!r.shards.empty()) {
        j["merged"] = r.shards;
        j["merged_shards"] = r.mergedShards;
        j["missing_shards"] = r.missingShards;
        j["missing"] = r.missingNotes;
    }
    j["cases"] = json::array();
    for (const CaseResult& c : r.cases) j["cases"].push_back(caseJson(c));
    return j;
}

SuiteResult readSuiteJson(const std::string& path) {
    const std::string text = readTextFile(path);
    checkJsonDepth(path, text);
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        if (j.value("schema", "") != kSuiteSchema)
            throw std::runtime_error("\"schema\" is not \"" + std::string(kSuiteSchema) + "\"");
        SuiteResult r;
        r.manifest = j.at("manifest").at("file").get<std::string>();
        r.description = j.at("manifest").at("description").get<std::string>();
        r.fingerprint =
            std::stoull(j.at("manifest").at("fingerprint").get<std::string>(), nullptr, 16);
        r.manifestCases = j.at("manifest").at("cases").get<std::size_t>();
        r.shardIndex = j.at("shard").at("index").get<int>();
        r.shardCount = j.at("shard").at("count").get<int>();
        r.filter = j.value("filter", "");
        r.filtered = j.at("filtered").get<std::size_t>();
        r.jobs = j.at("jobs").get<int>();
        r.threadsPerJob = j.at("threads_per_job").get<int>();
        r.finished = j.value("finished", true);
        r.startedAt = j.value("started_at", 0.0);
        r.wallSeconds = j.at("wall_seconds").get<double>();
        r.endedAt = r.finished ? j.value("ended_at", r.startedAt + r.wallSeconds) : 0.0;
        r.cpuSeconds = j.value("cpu_seconds", 0.0);
        r.scenes = j.at("scenes").at("loaded").get<std::size_t>();
        r.sceneSeconds = j.at("scenes").at("seconds").get<double>();
        for (const nlohmann::json& c : j.at("cases")) r.cases.push_back(caseFromJson(c));
        return r;
    } catch (const std::exception& e) {
        throw Error(ExitCode::BadInput, path + ": not a " + kSuiteSchema + " file: " + e.what());
    }
}

std::string junitXml(const SuiteResult& r) {
    const Counts n = count(r);
    const std::size_t missing = r.missingNotes.size() + (r.finished ? 0 : 1);
    const std::string tests = std::to_string(r.cases.size() + missing);
    const std::string errors = std::to_string(n.error + missing);
    double total = 0;
    for (const CaseResult& c : r.cases) total += c.timings.totalSeconds;
    std::string suiteName = "shadediff";
    if (!r.manifest.empty()) suiteName += "." + std::filesystem::path(r.manifest).stem().string();
    std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += "<testsuites name=\"" + xmlEscape(suiteName) + "\" tests=\"" + tests + "\" failures=\"" +
         std::to_string(n.fail) + "\" errors=\"" + errors + "\" time=\"" + fmt("%.3f", total) +
         "\">\n";
    x += "  <testsuite name=\"" + xmlEscape(suiteName) + "\" tests=\"" + tests + "\" failures=\"" +
         std::to_string(n.fail) + "\" errors=\"" + errors + "\" skipped=\"0\" time=\"" +
         fmt("%.3f", total) + "\">\n";
    x += "    <properties>\n      <property name=\"manifest\" value=\"" + xmlEscape(r.manifest) +
         "\"/>\n      <property name=\"shard\" value=\"" + shardText(r) +
         "\"/>\n    </properties>\n";
    for (const CaseResult& c : r.cases) {
        const SuiteCase& s = c.spec;
        const std::string classname = suiteName + "." +
                                      (s.scene.find('/') == std::string::npos
                                           ? s.scene
                                           : std::filesystem::path(s.scene).stem().string());
        x += "    <testcase name=\"" + xmlEscape(s.name) + "\" classname=\"" +
             xmlEscape(classname) + "\" time=\"" + fmt("%.3f", c.timings.totalSeconds) + "\">\n";
        x += "      <properties>\n";
        auto prop = [&](const std::string& name, const std::string& value) {
            x += "        <property name=\"" + xmlEscape(name) + "\" value=\"" + xmlEscape(value) +
                 "\"/>\n";
        };
        prop("case", pipeline::describeCase(s));
        prop("reference", c.referenceKind);
        prop("max", fmt("%.6g", c.figures.max));
        prop("rms", fmt("%.6g", c.figures.rms));
        prop("percent_over", fmt("%.6g", c.figures.percentOver));
        if (!c.heatmap.empty()) prop("attachment", c.heatmap);
        x += "      </properties>\n";
        if (c.status == CaseStatus::Fail)
            x += "      <failure message=\"" + xmlEscape(c.message) + "\" type=\"threshold\">" +
                 xmlEscape(pipeline::describeCase(s) + "\n" + c.message) + "</failure>\n";
        else if (c.status == CaseStatus::Error)
            x += "      <error message=\"" + xmlEscape(c.message) + "\" type=\"exit " +
                 std::to_string(c.errorCode) + "\">" + xmlEscape(c.message) + "</error>\n";
        if (!c.heatmap.empty())
            x += "      <system-out>[[ATTACHMENT|" + xmlEscape(c.heatmap) + "]]</system-out>\n";
        x += "    </testcase>\n";
    }
    // A merge missing shards, or a run that has not finished, is not green:
    // one erring testcase per missing shard.
    auto missingCase = [&](const std::string& name, const std::string& what) {
        x += "    <testcase name=\"" + xmlEscape(name) + "\" classname=\"" + xmlEscape(suiteName) +
             "\" time=\"0\">\n      <error message=\"" + xmlEscape(what) +
             "\" type=\"missing shard\">" + xmlEscape(what) + "</error>\n    </testcase>\n";
    };
    for (const std::string& note : r.missingNotes)
        missingCase(note.substr(0, note.find(':')), note);
    if (!r.finished) missingCase("unfinished", "the run started and has not finished");
    x += "  </testsuite>\n</testsuites>\n";
    return x;
}

std::string suiteHtml(const SuiteResult& r, const std::string& commandLine) {
    data view;
    const Counts n = count(r);
    view.set("manifest", r.manifest);
    view.set("description", r.description);
    view.set("command", commandLine);
    view.set("cases", std::to_string(r.cases.size()));
    view.set("pass", std::to_string(n.pass));
    view.set("fail", std::to_string(n.fail));
    view.set("error", std::to_string(n.error));
    view.set("shard", shardText(r));
    view.set("wall", timeText(r));
    data missing = data::type::list;
    for (const std::string& note : r.missingNotes) missing.push_back(data(note));
    if (!r.finished) missing.push_back(data(std::string("the run has not finished")));
    view.set("missing", missing);
    view.set("partial", r.missingNotes.empty() && r.finished ? data(false) : data(true));
    data rows = data::type::list;
    int order = 0;
    for (const CaseResult* c : summaryOrder(r)) {
        data row;
        row.set("order", std::to_string(order++));
        row.set("name", c->spec.name);
        row.set("status", pipeline::toString(c->status));
        row.set("failing", c->status == CaseStatus::Pass ? "1" : "0");
        row.set("case", pipeline::describeCase(c->spec));
        row.set("reference", c->referenceKind);
        row.set("message", c->message);
        row.set("max", fmt("%.4g", c->figures.max));
        row.set("max_raw", fmt("%.9g", c->figures.max));
        row.set("ratio", fmt("%.9g", c->spec.fail > 0 ? c->figures.max / c->spec.fail : 0));
        row.set("bound", fmt("%g", c->spec.fail));
        row.set("rms", fmt("%.4g", c->figures.rms));
        row.set("percent", fmt("%.3g", c->figures.percentOver));
        row.set("seconds", fmt("%.2f", c->timings.totalSeconds));
        row.set("test", c->test);
        row.set("heatmap", c->heatmap);
        row.set("reference_png", c->reference);
        row.set("json", c->json);
        row.set("has_images", c->test.empty() ? data(false) : data(true));
        rows.push_back(row);
    }
    view.set("rows", rows);
    return renderPage("suite.html.mustache", view, "suite: summary template");
}

void writeSuiteReport(const SuiteResult& r, const std::string& dir, const std::string& commandLine,
                      const std::string& jsonPath, const std::string& junitPath) {
    const std::string jsonText = suiteJson(r, commandLine).dump(2) + "\n";
    const std::string junit = junitXml(r);
    writeFileAtomically(dir + "/suite.json", jsonText);
    writeFileAtomically(dir + "/junit.xml", junit);
    writeFileAtomically(dir + "/index.html", suiteHtml(r, commandLine));
    if (!jsonPath.empty()) writeOutput(jsonPath, jsonText);
    if (!junitPath.empty()) writeOutput(junitPath, junit);
}

std::string suiteSummary(const SuiteResult& r) {
    std::string out;
    for (const CaseResult& c : r.cases) {
        std::string status = pipeline::toString(c.status);
        std::transform(status.begin(), status.end(), status.begin(), ::toupper);
        out += status + std::string(6 - status.size(), ' ') + c.spec.name;
        if (c.status == CaseStatus::Error)
            out += ": " + c.message;
        else
            out += "  max " + fmt("%.4g", c.figures.max) + " (bound " + fmt("%g", c.spec.fail) +
                   ", " + fmt("%.3g", c.figures.percentOver) + "% over)";
        if (!c.update.action.empty()) {
            out += "  golden " + c.update.action;
            if (c.update.action == "changed")
                out += ": max " + fmt("%.4g", c.update.max) + ", rms " + fmt("%.4g", c.update.rms) +
                       ", " + std::to_string(c.update.differing) + " pixels differ";
        }
        out += "\n";
    }
    for (const std::string& note : r.missingNotes) out += "MISSING " + note + "\n";
    const Counts n = count(r);
    out += std::to_string(r.cases.size()) + " cases of " + std::to_string(r.manifestCases) +
           " in the manifest (" + shardText(r) + "): " + std::to_string(n.pass) + " pass, " +
           std::to_string(n.fail) + " fail, " + std::to_string(n.error) + " error";
    if (!r.missingShards.empty())
        out += "; PARTIAL: shard" + std::string(r.missingShards.size() > 1 ? "s " : " ") +
               pipeline::describeShards(r.missingShards) + " missing";
    out += "; " + timeText(r) + "\n";
    return out;
}

}  // namespace report
}  // namespace shadediff
