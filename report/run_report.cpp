#include "report/run_report.h"
#include "report/page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <optional>
#include <vector>

#include <kainjow/mustache.hpp>
#include <nlohmann/json.hpp>

#include "compare/json.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff {
namespace report {
namespace {

using json = nlohmann::json;
using kainjow::mustache::data;
using pipeline::ModeRun;
using pipeline::RunComparison;
using pipeline::RunResult;

std::string num(double v) { return formatNumber(v); }

// A figure of a set: "–" when the set has no finite pixel (never 0).
std::string figure(const compare::SetStats& s, double v) { return s.finite ? num(v) : "–"; }
json figureJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

double count(const compare::CompareResult& c, compare::Cause cause) {
    return double(c.causes[int(cause)]);
}

// The attribution in the order run.json lists it (by name).
std::vector<std::pair<std::string, double>> causesByName(const compare::CompareResult& c) {
    std::vector<std::pair<std::string, double>> out;
    for (int k = 0; k < compare::kCauseCount; ++k)
        out.emplace_back(compare::toString(compare::Cause(k)), double(c.causes[k]));
    std::sort(out.begin(), out.end());
    return out;
}

// The report's view of one comparison, every number formatted from `c`.
data comparisonView(const RunComparison& rc) {
    const compare::CompareResult& c = rc.result;
    data d;
    d.set("rms", num(c.rmsError));
    d.set("mean", num(c.meanError));
    d.set("p99", num(c.pixelErrorPercentiles.p99));
    d.set("max", num(c.max.value));
    d.set("maxX", num(c.max.x));
    d.set("maxY", num(c.max.y));
    d.set("psnr", num(c.psnr));
    d.set("percentOver", num(c.overFail.percent));
    d.set("verdict", compare::toString(c.verdict));
    d.set("heatmap", rc.files.heatmap);
    d.set("attribution", rc.files.attribution);
    d.set("json", rc.stem + ".json");
    d.set("scale", num(rc.files.heatmapScale));
    data causes;
    data causeRows = data::type::list;
    for (const auto& [name, pixels] : causesByName(c)) {
        causes.set(name, num(pixels));
        data row;
        row.set("name", name);
        row.set("pixels", num(pixels));
        row.set("percent", num(100.0 * pixels / double(c.pixels)));
        causeRows.push_back(row);
    }
    d.set("causes", causes);
    d.set("causeRows", causeRows);
    data regions = data::type::list;
    std::string interiorMax = "n/a";
    if (c.hasIds) {
        // In the order of compare/regions.h; primitive-edge only for twins.
        for (int k = 0; k < compare::kRegionCount; ++k) {
            const compare::Region region = compare::Region(k);
            if (region == compare::Region::PrimitiveEdge && !c.regionRule.twin) continue;
            const compare::SetStats& r = c.regions[k];
            data row;
            row.set("name", compare::regionWords(region));
            row.set("pixels", num(double(r.pixels)));
            row.set("differing", num(double(r.differing)));
            row.set("mean", figure(r, r.meanError));
            row.set("rms", figure(r, r.rmsError));
            row.set("max", figure(r, r.maxError));
            if (region == compare::Region::Interior) interiorMax = figure(r, r.maxError);
            regions.push_back(row);
        }
        d.set("regionRule", compare::describeRule(c.regionRule, c.regionsUseDepth));
    }
    d.set("regions", regions);
    d.set("interiorMax", interiorMax);
    return d;
}

// A mode's FLIP as compare's JSON has it (compare::flipJson): no rule, so
// "rule" holds nulls and "failed" is false.
nlohmann::ordered_json runFlipJson(const pipeline::RunFlip& f) {
    return compare::flipJson(f.result, compare::FlipRule{}, compare::FlipVerdict{},
                             f.hasRegions ? &f.regions : nullptr, f.map);
}

// The report's view of a mode's FLIP: the figures formatted, the map.
data flipView(const pipeline::RunFlip& f) {
    const compare::FlipStats& s = f.result.stats;
    data d;
    d.set("mean", s.pixels ? num(s.mean) : "–");
    d.set("median", s.pixels ? num(s.weightedMedian) : "–");
    d.set("max", s.pixels ? num(s.max) : "–");
    d.set("map", f.map);
    d.set("ppd", num(f.result.ppd));
    d.set("toneMapper", compare::toString(f.result.toneMapper));
    d.set("startExposure", num(f.result.startExposure));
    d.set("stopExposure", num(f.result.stopExposure));
    d.set("exposures", num(f.result.exposures));
    data regions = data::type::list;
    if (f.hasRegions)
        for (int k = 0; k < compare::kRegionCount; ++k) {
            const compare::Region region = compare::Region(k);
            if (region == compare::Region::PrimitiveEdge) continue;  // twins only
            const compare::FlipRegionStats& g = f.regions[std::size_t(k)];
            data row;
            row.set("name", compare::regionWords(region));
            row.set("pixels", num(double(g.pixels)));
            row.set("mean", g.pixels ? num(g.mean) : "–");
            row.set("max", g.pixels ? num(g.max) : "–");
            regions.push_back(row);
        }
    d.set("regions", regions);
    return d;
}

json modeJson(const RunResult& r, const ModeRun& e) {
    const raster::Timings& rt = e.rasterTimings;
    json entry;
    entry["mode"] = toString(e.mode);
    entry["raster"] = {{"image", e.raster.png},
                       {"exr", e.raster.exr},
                       {"setup_ms", 1e3 * rt.setupSeconds},
                       {"draw_ms", 1e3 * rt.drawSeconds},
                       {"readback_ms", 1e3 * rt.readbackSeconds},
                       {"samples", rt.samples},
                       {"renderer", rt.renderer}};
    entry["twin"] = {{"image", e.twin.png}, {"exr", e.twin.exr}, {"seconds", e.twinSeconds}};
    entry["vs_reference"] = json(compare::toJson(e.vsReference.result, e.vsReference.files));
    // With --flip, as `compare REF TEST --flip --json` puts it: beside the
    // comparison's keys.
    if (e.flip) entry["vs_reference"]["flip"] = json(runFlipJson(*e.flip));
    entry["vs_supersampled"] =
        json(compare::toJson(e.vsPixelReference.result, e.vsPixelReference.files));
    entry["vs_twin"] = json(compare::toJson(e.vsTwin.result, e.vsTwin.files));
    const std::vector<Claim> claims = explanation(r, e);
    entry["explanation"] = explanationText(claims);
    entry["claims"] = json::array();
    for (const Claim& c : claims) {
        json figures = json::array();
        for (const ClaimFigure& f : c.figures)
            figures.push_back({{"value", f.value},
                               {"from", f.numerator},
                               {"per", f.denominator.empty() ? json(nullptr) : json(f.denominator)},
                               {"stated", formatNumber(f.value)}});
        entry["claims"].push_back({{"sentence", c.text}, {"figures", figures}});
    }
    entry["gate"] = {{"twin_interior_max", figureJson(e.twinInteriorMax)},
                     {"twin_fails", e.twinFails},
                     {"reference_interior_max", figureJson(e.referenceInteriorMax)},
                     {"reference_fails", e.referenceFails},
                     {"error", e.gateError.empty() ? json(nullptr) : json(e.gateError)},
                     {"coverage_gaps", e.coverageGaps}};
    return entry;
}

json runJson(const RunResult& r, const std::string& commandLine) {
    json run;
    run["schema"] = kRunSchema;
    run["scene"] = {{"name", r.sceneName},
                    {"description", r.description},
                    {"file", r.sceneFile},
                    {"width", r.width},
                    {"height", r.height},
                    {"triangles", r.triangles},
                    {"lights", r.lights},
                    {"reflection", toString(r.reflection)},
                    {"fingerprint", pipeline::fingerprintText(r.fingerprint)}};
    run["threshold"] = r.threshold;
    run["command"] = commandLine;
    run["reference"] = {{"image", r.reference.png},
                        {"exr", r.reference.exr},
                        {"seconds", r.referenceSeconds},
                        {"spp", r.referenceSpp},
                        {"positions", r.referencePositions}};
    for (const ModeRun& e : r.modes) run["modes"].push_back(modeJson(r, e));
    run["pixel_reference"] = {{"image", r.pixelReference.png},
                              {"exr", r.pixelReference.exr},
                              {"seconds", r.pixelReferenceSeconds},
                              {"spp", r.pixelReferenceSpp}};
    run["exact_surfaces"] = json::array();
    for (const auto& [object, surface] : r.exactSurfaces)
        run["exact_surfaces"].push_back({{"object", object}, {"surface", surface}});
    run["gate"] = {{"fail_twin", r.failTwin}, {"failed", r.failed}};
    // Where run()'s wall time went (pipeline::RunTimings: the parts overlap).
    const pipeline::RunTimings& t = r.timings;
    run["timings"] = {
        {"total_ms", 1e3 * t.total},         {"rasters_ms", 1e3 * t.rasters},
        {"reference_ms", 1e3 * t.reference}, {"pixel_reference_ms", 1e3 * t.pixelReference},
        {"twins_ms", 1e3 * t.twins},         {"compares_ms", 1e3 * t.compares},
        {"writes_ms", 1e3 * t.writes},       {"waiting_ms", 1e3 * t.waiting}};
    if (!r.sweepPlot.empty()) run["sweep"] = r.sweepPlot;
    if (!r.convergencePlot.empty()) run["sweep_convergence"] = r.convergencePlot;
    return run;
}

data pageView(const RunResult& r, const std::string& commandLine) {
    data view;
    data sceneView;
    sceneView.set("description", r.description);
    sceneView.set("file", r.sceneFile);
    sceneView.set("height", num(r.height));
    sceneView.set("lights", num(double(r.lights)));
    sceneView.set("name", r.sceneName);
    sceneView.set("reflection", toString(r.reflection));
    sceneView.set("triangles", num(double(r.triangles)));
    sceneView.set("width", num(r.width));
    view.set("scene", sceneView);
    data refView;
    refView.set("image", r.reference.png);
    refView.set("seconds", num(r.referenceSeconds));
    refView.set("spp", num(r.referenceSpp));
    refView.set("positions", r.referencePositions);
    view.set("reference", refView);
    data pixelView;
    pixelView.set("spp", num(r.pixelReferenceSpp));
    pixelView.set("seconds", num(r.pixelReferenceSeconds));
    view.set("pixelReference", pixelView);
    data surfaces = data::type::list;
    for (std::size_t i = 0; i < r.exactSurfaces.size(); ++i) {
        data item;
        item.set("object", r.exactSurfaces[i].first);
        item.set("surface", r.exactSurfaces[i].second);
        item.set("last", i + 1 == r.exactSurfaces.size());
        surfaces.push_back(item);
    }
    view.set("exactSurfaces", surfaces);
    view.set("failTwin", num(r.failTwin));
    view.set("gate", r.failed ? "fail" : "pass");
    view.set("failReferenceText", false);
    view.set("threshold", num(r.threshold));
    view.set("command", commandLine);
    data displaySize;
    // Images are shown at about 360 px on their long side (pixelated when enlarged).
    const double shown = 360.0 / std::max(r.width, r.height);
    displaySize.set("width", num(std::round(r.width * shown)));
    displaySize.set("height", num(std::round(r.height * shown)));
    view.set("display", displaySize);
    // The FLIP column and maps only with --flip (RunOptions::flip); a
    // mode's "flip" then shadows this one.
    const bool anyFlip =
        std::any_of(r.modes.begin(), r.modes.end(), [](const ModeRun& e) { return bool(e.flip); });
    view.set("flip", anyFlip);
    data modes = data::type::list;
    for (const ModeRun& e : r.modes) {
        data mv;
        mv.set("mode", toString(e.mode));
        mv.set("explanation", explanationText(explanation(r, e)));
        data rv;
        rv.set("image", e.raster.png);
        rv.set("exr", e.raster.exr);
        rv.set("drawMs", num(1e3 * e.rasterTimings.drawSeconds));
        mv.set("raster", rv);
        data tv;
        tv.set("image", e.twin.png);
        tv.set("exr", e.twin.exr);
        mv.set("twin", tv);
        mv.set("reference", refView);
        mv.set("vsReference", comparisonView(e.vsReference));
        mv.set("vsPixelReference", comparisonView(e.vsPixelReference));
        mv.set("vsTwin", comparisonView(e.vsTwin));
        if (e.flip) mv.set("flip", flipView(*e.flip));
        modes.push_back(mv);
    }
    view.set("modes", modes);
    data rasterView;
    if (!r.modes.empty()) {
        rasterView.set("renderer", r.modes[0].rasterTimings.renderer);
        rasterView.set("samples", num(r.modes[0].rasterTimings.samples));
    }
    view.set("raster", rasterView);
    if (!r.sweepPlot.empty()) {
        data sweep;
        sweep.set("plot", r.sweepPlot);
        if (!r.convergencePlot.empty())
            sweep.set("convergence", r.convergencePlot);
        else
            sweep.set("convergence", false);
        view.set("sweep", sweep);
    } else {
        view.set("sweep", false);
    }
    return view;
}

}  // namespace

std::string formatNumber(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char b[32];
    // Counts and pixel coordinates print whole; measurements with 4 digits.
    if (v == std::floor(v) && std::abs(v) < 1e15)
        std::snprintf(b, sizeof b, "%.0f", v);
    else
        std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

std::vector<Claim> explanation(const pipeline::RunResult& run, const pipeline::ModeRun& e) {
    using compare::Cause;
    using compare::Region;
    const compare::CompareResult& c = e.vsReference.result;
    const compare::CompareResult& p = e.vsPixelReference.result;
    const std::string T = formatNumber(run.threshold);
    std::vector<Claim> out;
    auto percent = [](double a, double b) { return b > 0 ? 100.0 * a / b : 0.0; };
    auto add = [&](std::string text, std::vector<ClaimFigure> figures) {
        out.push_back({std::move(text), std::move(figures)});
    };
    switch (e.mode) {
        case Shading::Flat:
            add("Flat: the model runs once per triangle, at its centroid with the face normal, so "
                "every facet has one colour; a highlight either fills a whole triangle or is "
                "missed.",
                {});
            break;
        case Shading::Gouraud:
            add("Gouraud: the model runs at the vertices and the colours are interpolated across "
                "each triangle; a highlight smaller than a triangle falls between the vertices.",
                {});
            break;
        default:
            add("Phong: the model runs at every pixel with the interpolated, renormalised normal "
                "of "
                "the tessellation; the exact reference shades the true surface.",
                {});
            break;
    }
    if (c.hasIds) {
        const compare::SetStats& in = c.regions[int(Region::Interior)];
        const double pct = percent(double(in.overFail), double(in.pixels));
        const std::vector<ClaimFigure> figures = {
            {"/vs_reference/regions/interior/over_fail", "/vs_reference/regions/interior/pixels",
             pct},
            {"/vs_reference/regions/interior/max/value", "", in.maxError}};
        if (in.finite == 0)
            add("No interior pixels: every pixel of an object lies on a silhouette or a coverage "
                "difference at this size, so no shading error is measured.",
                {});
        else if (in.overFail > 0)
            add("In the interior of objects " + formatNumber(pct) +
                    "% of the pixels differ from the exact reference by more than " + T +
                    " (shading error, at the same sample positions; the largest by " +
                    formatNumber(in.maxError) + ").",
                figures);
        else
            add("In the interior of objects no pixel differs from the exact reference by more "
                "than " +
                    T + " (shading error; the largest difference is " + formatNumber(in.maxError) +
                    ").",
                figures);
    }
    const double interpolation = percent(count(c, Cause::Interpolation), double(c.pixels));
    const double geometry = percent(count(c, Cause::Geometry), double(c.pixels));
    if (c.hasIds)
        add(formatNumber(interpolation) +
                "% of all pixels differ inside objects (attributed to interpolation), " +
                formatNumber(geometry) +
                "% on silhouettes and where the two see different objects (attributed to "
                "geometry).",
            {{"/vs_reference/attribution/interpolation", "/vs_reference/pixels", interpolation},
             {"/vs_reference/attribution/geometry", "/vs_reference/pixels", geometry}});
    if (count(c, Cause::Transparency) > 0) {
        const double t = percent(count(c, Cause::Transparency), double(c.pixels));
        add(formatNumber(t) +
                "% lie under a transparent surface: the rasterizer blends objects sorted back to "
                "front, the reference composites every surface along the ray in depth order.",
            {{"/vs_reference/attribution/transparency", "/vs_reference/pixels", t}});
    }
    add("Against the supersampled reference (" + std::to_string(run.pixelReferenceSpp) +
            " samples per pixel) the RMSE over all pixels is " + formatNumber(p.rmsError) +
            " (pixel error, aliasing included), against " + formatNumber(c.rmsError) +
            " at the same sample positions.",
        {{"/vs_supersampled/error/rms", "", p.rmsError},
         {"/vs_reference/error/rms", "", c.rmsError}});
    if (e.mode == Shading::Phong) {
        std::string same;
        for (const auto& [object, surface] : run.exactSurfaces)
            if (surface == "the mesh itself") same += (same.empty() ? "" : ", ") + object;
        if (!same.empty())
            add("The reference of " + same +
                    " is the mesh itself (a mesh has no truer surface), so Phong shading equals "
                    "the reference there.",
                {});
    }
    return out;
}

std::string explanationText(const std::vector<Claim>& claims) {
    std::string text;
    for (const Claim& c : claims) text += (text.empty() ? "" : " ") + c.text;
    return text;
}

// One formatted line appended to `out` (through `line`).
#define SD_APPEND(...) (std::snprintf(line, sizeof line, __VA_ARGS__), out += line)

std::string runProblems(const RunResult& r) {
    std::string text;
    for (const ModeRun& e : r.modes) {
        if (!e.gateError.empty()) text += "shadediff: run: " + e.gateError + "\n";
        for (const std::string& gap : e.coverageGaps)
            text += "shadediff: run: " + std::string(toString(e.mode)) + ": " + gap + "\n";
    }
    if (r.failed) text += "shadediff: run: the gate failed (see the gate column)\n";
    return text;
}

std::string runSummary(const RunResult& r) {
    std::string out;
    char line[512];
    // The FLIP column only with --flip: without, the summary is as before.
    const bool flip =
        std::any_of(r.modes.begin(), r.modes.end(), [](const ModeRun& e) { return bool(e.flip); });
    auto flipCell = [&](const std::string& text) {
        if (flip) SD_APPEND(" %10s", text.c_str());
    };
    SD_APPEND("%-8s %14s %14s %14s %14s %12s %8s %8s", "mode", "interior max", "% int. > ",
              "RMSE all px", "max all px", "int. max vs", "gate", "draw ms");
    flipCell("FLIP mean");
    SD_APPEND("\n%-8s %14s %14s %14s %14s %12s %8s %8s", "", "(shading)",
              formatNumber(r.threshold).c_str(), "(pixel)", "(pixel)", "twin", "", "");
    flipCell("(HDR)");
    SD_APPEND("\n");
    for (const ModeRun& e : r.modes) {
        const compare::CompareResult& s = e.vsReference.result;
        const compare::CompareResult& p = e.vsPixelReference.result;
        const compare::SetStats& in = s.regions[int(compare::Region::Interior)];
        // An empty interior prints "-" (ASCII, so that printf's widths align).
        const std::string none = "-";
        const std::string max = in.finite ? num(in.maxError) : none;
        const std::string pct =
            in.finite ? num(100.0 * double(in.overFail) / double(in.pixels)) : none;
        const std::string twin = e.twinInteriorMax ? num(*e.twinInteriorMax) : none;
        SD_APPEND("%-8s %14s %14s %14s %14s %12s %8s %8s", toString(e.mode), max.c_str(),
                  pct.c_str(), formatNumber(p.rmsError).c_str(), formatNumber(p.max.value).c_str(),
                  twin.c_str(), pipeline::modeFails(e) ? "FAIL" : "pass",
                  formatNumber(1e3 * e.rasterTimings.drawSeconds).c_str());
        flipCell(e.flip && e.flip->result.stats.pixels ? num(e.flip->result.stats.mean) : none);
        SD_APPEND("\n");
    }
    SD_APPEND(
        "shading error: against the exact reference at %s; pixel error: against %d "
        "samples per pixel; interior: same object, away from silhouettes and depth jumps; "
        "-: no interior pixels\n",
        r.referencePositions.c_str(), r.pixelReferenceSpp);
    if (flip)
        SD_APPEND(
            "FLIP mean: HDR-FLIP against the exact reference, all pixels (0: identical, 1: "
            "most visible)\n");
    return out;
}

#undef SD_APPEND

void writeRunReport(const RunResult& r, const std::string& dir, const std::string& commandLine) {
    // Each file on a thread of its own: a write is mostly its two fsyncs
    // (src/util/files.h; ~6.5 ms each on this project's VM, 11 files for three
    // modes), which then overlap. A future of std::async waits for its
    // thread when destroyed, so a throw leaves no write running.
    std::vector<std::future<void>> writes;
    for (const ModeRun& e : r.modes)
        for (const RunComparison* c : {&e.vsReference, &e.vsPixelReference, &e.vsTwin})
            writes.push_back(
                std::async(std::launch::async, [c, &e, path = dir + "/" + c->stem + ".json"] {
                    if (c != &e.vsReference || !e.flip) {
                        compare::writeJson(c->result, c->files, path);
                        return;
                    }
                    // With --flip, STEM.json is run.json's vs_reference, flip included.
                    nlohmann::ordered_json doc = compare::toJson(c->result, c->files);
                    doc["flip"] = runFlipJson(*e.flip);
                    writeFileAtomically(path, doc.dump(2) + "\n");
                }));
    writes.push_back(std::async(std::launch::async,
                                [path = dir + "/run.json", text = runJson(r, commandLine).dump(2)] {
                                    writeFileAtomically(path, text + "\n");
                                }));

    // The report: a mustache template (HTML-escaped), every number from the result.
    writeFileAtomically(
        dir + "/report.html",
        renderPage("report.html.mustache", pageView(r, commandLine), "run: report template"));
    for (std::future<void>& w : writes) w.get();  // rethrows a failure (the rest then wait)
}

}  // namespace report
}  // namespace shadediff
