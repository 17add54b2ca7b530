#include "report/validate_report.h"
#include "pipeline/comparison.h"
#include "report/page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <kainjow/mustache.hpp>
#include <nlohmann/json.hpp>

#include "compare/images.h"
#include "report/run_report.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff {
namespace report {
namespace {

using pipeline::Finding;
using pipeline::ProbeResult;
using pipeline::ValidateResult;

struct ProbeImages {
    std::string reference, yours, heatmap, scale, explained;
};

ProbeImages imageNames(const ProbeResult& p) {
    ProbeImages n{p.name + "-reference.png", p.name + "-yours.png", p.name + "-heatmap.png",
                  p.name + "-scale.png", ""};
    if (!p.explained.rgba.empty()) n.explained = p.name + "-explained.png";
    return n;
}

std::string findingList(const std::vector<Finding>& fs) {
    std::string s;
    for (Finding f : fs) s += (s.empty() ? "" : ", ") + std::string(toString(f));
    return s;
}

nlohmann::json probeJson(const ProbeResult& p, bool images) {
    if (!p.notRun.empty())
        return {{"name", p.name},
                {"description", p.description},
                {"mode", toString(p.mode)},
                {"verdict", "not-run"},
                {"not_run", p.notRun},
                {"error", nullptr},
                {"findings", nlohmann::json::array()}};
    nlohmann::json j = {
        {"name", p.name},
        {"description", p.description},
        {"mode", toString(p.mode)},
        {"verdict", p.pass ? "pass" : "fail"},
        {"error",
         {{"relative", p.error.relative},
          {"max_absolute", p.error.maxAbsolute},
          {"bad_fraction", p.error.badFraction},
          {"peak", p.error.peak},
          {"flip_mean", p.error.flipMean ? nlohmann::json(*p.error.flipMean) : nlohmann::json()},
          {"covered_pixels", p.error.covered},
          {"non_finite_pixels", p.error.nonFinite}}},
        {"findings", nlohmann::json::array()},
        {"variants", p.explanation.variants},
    };
    for (Finding f : p.explanation.findings) j["findings"].push_back(toString(f));
    if (!p.pass) j["residual"] = p.explanation.residual;
    if (images) {
        const ProbeImages n = imageNames(p);
        j["images"] = {{"reference", n.reference},
                       {"yours", n.yours},
                       {"heatmap", n.heatmap},
                       {"scale", n.scale}};
        if (!n.explained.empty()) j["images"]["explained"] = n.explained;
    }
    return j;
}

void writeProbeImages(const ProbeResult& p, const std::string& dir) {
    const ProbeImages n = imageNames(p);
    writeFrame(p.reference, dir + "/" + n.reference);
    // NaN and Inf show in the heatmap (cyan); the image itself shows them black.
    Frame shown = p.test;
    for (glm::vec4& c : shown.rgba)
        for (int k = 0; k < 4; ++k)
            if (!std::isfinite(c[k])) c[k] = 0.0f;
    writeFrame(shown, dir + "/" + n.yours);
    compare::CompareOptions o;
    o.channels = 3;
    o.threads = 1;
    pipeline::ComparisonFiles files;
    files.dir = dir;
    files.heatmap = n.heatmap;
    files.heat.signedMap = true;
    // One scale a student can read across probes: half the probe's brightest
    // reference channel saturates the map.
    files.heat.scale = std::max(0.5 * p.error.peak, 1e-3);
    // The difference at the probe's size, shown as large as its neighbours;
    // its scale bar apart, below it.
    files.heatmapBar = false;
    files.scaleBar = n.scale;
    pipeline::compareAndWrite(p.reference, p.test, o, files);
    if (!n.explained.empty()) writeFrame(p.explained, dir + "/" + n.explained);
}

kainjow::mustache::data pageView(const ValidateResult& r, const std::string& commandLine) {
    using kainjow::mustache::data;
    using kainjow::mustache::list;
    data view;
    view.set("scene", r.sceneName);
    view.set("fragment", r.fragmentFile);
    view.set("vertex", r.vertexFile.empty() ? "none (per-fragment, phong mode)" : r.vertexFile);
    view.set("reflection", toString(r.reflection));
    view.set("mode", toString(r.mode));
    view.set("reference", r.reference);
    view.set("command", commandLine);
    view.set("verdict", r.pass ? "pass" : "fail");
    view.set("verdictClass", r.pass ? "pass" : "fail");
    int failed = 0, notRun = 0;
    for (const ProbeResult& p : r.probes) failed += p.pass ? 0 : 1;
    for (const ProbeResult& p : r.probes) notRun += p.notRun.empty() ? 0 : 1;
    if (notRun > 0)
        view.set("notRunSummary", std::to_string(notRun) +
                                      " probes not run: they need lights your program does not "
                                      "handle (\"supports\" in the bindings).");
    view.set("summary", r.pass ? "Every probe matches the reference."
                               : std::to_string(failed) + " of " + std::to_string(r.probes.size()) +
                                     " probes differ from the reference.");
    if (r.nonFinitePixels > 0)
        view.set("nonFinite", std::to_string(r.nonFinitePixels) +
                                  " pixels are NaN or infinite: sd_colour must be finite "
                                  "(look for a division by zero, normalize of a zero vector, "
                                  "pow or sqrt of a negative number).");
    list findings;
    for (const pipeline::FindingEvidence& f : r.findings) {
        data d;
        d.set("id", toString(f.finding));
        d.set("advice", pipeline::findingAdvice(f.finding));
        list evidence;
        for (const auto& e : f.probes) {
            data row;
            row.set("probe", e.probe);
            row.set("before", formatNumber(e.before));
            row.set("after", formatNumber(e.after));
            row.set("variant", e.variant.empty() ? "-" : e.variant);
            evidence.push_back(row);
        }
        d.set("evidence", evidence);
        findings.push_back(d);
    }
    view.set("findings", findings);
    view.set("hasFindings", !r.findings.empty());
    list probes;
    // The failing probes first: what a student has to look at.
    std::vector<const ProbeResult*> order;
    for (const ProbeResult& p : r.probes)
        if (!p.pass) order.push_back(&p);
    for (const ProbeResult& p : r.probes)
        if (p.pass) order.push_back(&p);
    for (const ProbeResult* probe : order) {
        const ProbeResult& p = *probe;
        const ProbeImages n = imageNames(p);
        data d;
        d.set("name", p.name);
        d.set("description", p.description);
        d.set("verdict", p.pass ? "pass" : "fail");
        if (!p.notRun.empty()) {
            d.set("verdict", "not run");
            d.set("notRun", p.notRun);
            probes.push_back(d);
            continue;
        }
        d.set("error", formatNumber(p.error.relative));
        d.set("maxAbsolute", formatNumber(p.error.maxAbsolute));
        d.set("flipMean", p.error.flipMean ? formatNumber(*p.error.flipMean) : "-");
        d.set("findings", p.pass ? "-" : findingList(p.explanation.findings));
        d.set("residual", p.pass ? "-" : formatNumber(p.explanation.residual));
        d.set("reference", n.reference);
        d.set("yours", n.yours);
        d.set("heatmap", n.heatmap);
        d.set("scale", n.scale);
        if (!n.explained.empty()) d.set("explained", n.explained);
        probes.push_back(d);
    }
    view.set("probes", probes);
    return view;
}

#define SD_APPEND(...) (std::snprintf(line, sizeof line, __VA_ARGS__), out += line)

}  // namespace

std::string validateJson(const ValidateResult& r, const std::string& commandLine, bool images) {
    nlohmann::json j = {
        {"schema", kValidateSchema},
        {"command", commandLine},
        {"interface_version", raster::kShaderInterfaceVersion},
        {"scene", {{"name", r.sceneName}, {"file", r.sceneFile}}},
        {"fragment", r.fragmentFile},
        {"vertex", r.vertexFile.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.vertexFile)},
        {"reflection", toString(r.reflection)},
        {"mode", toString(r.mode)},
        {"reference", r.reference},
        {"thresholds",
         {{"relative", pipeline::kFailRelative},
          {"bad_fraction", pipeline::kFailBadFraction},
          {"bad_pixel", pipeline::kBadPixel},
          {"explained_fraction", pipeline::kExplainedFraction}}},
        {"verdict", r.pass ? "pass" : "fail"},
        {"non_finite_pixels", r.nonFinitePixels},
        {"probes", nlohmann::json::array()},
        {"findings", nlohmann::json::array()},
    };
    for (const ProbeResult& p : r.probes) j["probes"].push_back(probeJson(p, images));
    for (const pipeline::FindingEvidence& f : r.findings) {
        nlohmann::json e = {{"id", toString(f.finding)},
                            {"advice", pipeline::findingAdvice(f.finding)},
                            {"probes", nlohmann::json::array()}};
        for (const auto& p : f.probes)
            e["probes"].push_back({{"probe", p.probe},
                                   {"before", p.before},
                                   {"after", p.after},
                                   {"variant", p.variant}});
        j["findings"].push_back(e);
    }
    return j.dump(2) + "\n";
}

std::string validateSummary(const ValidateResult& r) {
    std::string out;
    char line[1024];
    SD_APPEND("validate %s against %s (%s, %s)\n", r.fragmentFile.c_str(), r.sceneName.c_str(),
              toString(r.mode), toString(r.reflection));
    SD_APPEND("%-23s %-7s %11s %11s %11s  %s\n", "probe", "verdict", "rel. error", "FLIP mean",
              "residual", "explained by");
    for (const ProbeResult& p : r.probes) {
        if (!p.notRun.empty()) {
            SD_APPEND("%-23s %-7s %11s %11s %11s  %s\n", p.name.c_str(), "not run", "-", "-", "",
                      p.notRun.c_str());
            continue;
        }
        std::string why = p.pass ? "" : findingList(p.explanation.findings);
        if (p.error.nonFinite > 0)
            why += " (" + std::to_string(p.error.nonFinite) + " NaN/Inf pixels)";
        SD_APPEND("%-23s %-7s %11s %11s %11s  %s\n", p.name.c_str(), p.pass ? "pass" : "FAIL",
                  formatNumber(p.error.relative).c_str(),
                  p.error.flipMean ? formatNumber(*p.error.flipMean).c_str() : "-",
                  p.pass ? "" : formatNumber(p.explanation.residual).c_str(), why.c_str());
    }
    for (const pipeline::FindingEvidence& f : r.findings)
        SD_APPEND("%s: %s\n", toString(f.finding), pipeline::findingAdvice(f.finding));
    if (r.nonFinitePixels > 0)
        SD_APPEND("non-finite: %llu pixels are NaN or infinite; sd_colour must be finite\n",
                  static_cast<unsigned long long>(r.nonFinitePixels));
    SD_APPEND("reference: %s\nverdict: %s\n", r.reference.c_str(), r.pass ? "pass" : "FAIL");
    return out;
}

#undef SD_APPEND

void writeValidateReport(const ValidateResult& r, const std::string& dir,
                         const std::string& commandLine) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error(ExitCode::BadInput, "cannot create folder " + dir + ": " + ec.message());
    for (const ProbeResult& p : r.probes)
        if (p.notRun.empty()) writeProbeImages(p, dir);
    writeFileAtomically(dir + "/validate.json", validateJson(r, commandLine, true));
    writeFileAtomically(dir + "/report.html",
                        renderPage("validate.html.mustache", pageView(r, commandLine),
                                   "validate: report template"));
}

}  // namespace report
}  // namespace shadediff
