#include "report/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <kainjow/mustache.hpp>
#include <nlohmann/json.hpp>

#include "compare/json.h"
#include "src/embedded.h"
#include "src/error.h"
#include "src/files.h"

namespace shadediff {
namespace report_template {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace report_template

namespace report {
namespace {

using json = nlohmann::json;
using kainjow::mustache::data;
using pipeline::ModeRun;
using pipeline::RunComparison;
using pipeline::RunResult;

std::string num(double v) { return formatNumber(v); }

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
        // By name, as run.json lists them.
        std::vector<std::pair<std::string, int>> names;
        for (int k = 0; k < compare::kRegionCount; ++k)
            names.emplace_back(compare::toString(compare::Region(k)), k);
        std::sort(names.begin(), names.end());
        for (const auto& [name, k] : names) {
            const compare::SetStats& r = c.regions[k];
            data row;
            row.set("name", name);
            row.set("pixels", num(double(r.pixels)));
            row.set("differing", num(double(r.differing)));
            row.set("mean", num(r.meanError));
            row.set("rms", num(r.rmsError));
            row.set("max", num(r.maxError));
            if (compare::Region(k) == compare::Region::Interior) interiorMax = num(r.maxError);
            regions.push_back(row);
        }
    }
    d.set("regions", regions);
    d.set("interiorMax", interiorMax);
    return d;
}

json modeJson(const ModeRun& e) {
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
    entry["vs_twin"] = json(compare::toJson(e.vsTwin.result, e.vsTwin.files));
    entry["explanation"] = explanation(e.mode, e.vsReference.result);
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
                    {"reflection", toString(r.reflection)}};
    run["threshold"] = r.threshold;
    run["command"] = commandLine;
    run["reference"] = {{"image", r.reference.png},
                        {"exr", r.reference.exr},
                        {"seconds", r.referenceSeconds},
                        {"spp", r.referenceSpp}};
    for (const ModeRun& e : r.modes) run["modes"].push_back(modeJson(e));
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
    view.set("reference", refView);
    view.set("threshold", num(r.threshold));
    view.set("command", commandLine);
    data displaySize;
    // Images are shown at about 360 px on their long side (pixelated when enlarged).
    const double shown = 360.0 / std::max(r.width, r.height);
    displaySize.set("width", num(std::round(r.width * shown)));
    displaySize.set("height", num(std::round(r.height * shown)));
    view.set("display", displaySize);
    data modes = data::type::list;
    for (const ModeRun& e : r.modes) {
        data mv;
        mv.set("mode", toString(e.mode));
        mv.set("explanation", explanation(e.mode, e.vsReference.result));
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
        mv.set("vsTwin", comparisonView(e.vsTwin));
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

std::string explanation(Shading mode, const compare::CompareResult& c) {
    using compare::Cause;
    const double pixels = double(c.pixels);
    auto pct = [&](Cause k) { return formatNumber(100.0 * count(c, k) / pixels); };
    const std::string tail =
        " Of all pixels, " + pct(Cause::Interpolation) +
        "% differ from the reference in the interior (shading) and " + pct(Cause::Geometry) +
        "% on edges and silhouettes (geometry); the largest "
        "error is " +
        formatNumber(c.max.value) + "." +
        (count(c, Cause::Transparency) > 0
             ? " " + pct(Cause::Transparency) +
                   "% lie under a transparent surface: the rasterizer "
                   "blends objects sorted back to front, the reference "
                   "composites every surface along the ray in depth order."
             : std::string());
    switch (mode) {
        case Shading::Flat:
            return "Flat: the model runs once per triangle, at its centroid with the face "
                   "normal, so every facet has one colour. Smooth surfaces break into facets, "
                   "edges between them look like Mach bands, and a highlight either fills a whole "
                   "triangle or is missed." +
                   tail;
        case Shading::Gouraud:
            return "Gouraud: the model runs at the vertices and the colours are interpolated "
                   "across each triangle. A highlight smaller than a triangle falls between the "
                   "vertices and is lost or smeared into a star shape; a spot cone's edge wanders "
                   "with the tessellation." +
                   tail;
        default:
            return "Phong: the model runs at every pixel with the interpolated, renormalised "
                   "normal, so what remains against the exact reference is the tessellation: "
                   "silhouettes cut by straight edges and normals that only approximate the true "
                   "surface." +
                   tail;
    }
}

void writeRunReport(const RunResult& r, const std::string& dir, const std::string& commandLine) {
    for (const ModeRun& e : r.modes)
        for (const RunComparison* c : {&e.vsReference, &e.vsTwin})
            compare::writeJson(c->result, c->files, dir + "/" + c->stem + ".json");
    writeFileAtomically(dir + "/run.json", runJson(r, commandLine).dump(2) + "\n");

    // The report: a mustache template (HTML-escaped), every number from the result.
    const EmbeddedFile& tpl = report_template::kFiles[0];
    kainjow::mustache::mustache page(std::string(tpl.data, tpl.size));
    if (!page.is_valid())
        throw Error(ExitCode::RenderFailure, "run: report template: " + page.error_message());
    writeFileAtomically(dir + "/report.html", page.render(pageView(r, commandLine)));
}

}  // namespace report
}  // namespace shadediff
