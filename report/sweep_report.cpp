#include "report/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "pipeline/run.h"
#include "report/plot.h"
#include "src/util/files.h"

namespace shadediff::report {
namespace {

using json = nlohmann::json;
using pipeline::SweepConfig;
using pipeline::SweepMeasured;
using pipeline::SweepResult;

std::string num(double v, const char* format = "%.4g") {
    if (std::isnan(v)) return "nan";
    char b[32];
    std::snprintf(b, sizeof b, format, v);
    return b;
}

json orNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The rule the interior figures were measured with.
compare::RegionRule rule(const SweepResult& r) {
    compare::RegionRule rule;
    rule.silhouetteDepth = r.silhouetteDepth;
    return rule;
}

// Figures over no finite pixel are NaN (compare/figures.h): null here.
json figuresJson(const compare::ErrorFigures& f) {
    return {{"pixels", f.pixels},
            {"rmse", orNull(f.rmse)},
            {"mean_abs", orNull(f.meanAbs)},
            {"p99", orNull(f.p99)},
            {"max", orNull(f.max)},
            {"percent_over", orNull(f.percentOver)},
            {"non_finite", f.nonFinite}};
}

void writeCsv(const SweepResult& r, const std::string& path) {
    std::string out =
        "renderer,shading,reflection,tessellation,msaa,spp,width,height,triangles,setup_ms,"
        "frame_ms_median,frame_ms_min,frame_ms_max,peak_rss_mib,rss_growth_mib,rmse,mean_abs,p99,"
        "max,percent_over,interior_pixels,interior_rmse,interior_mean_abs,interior_p99,"
        "interior_max,interior_percent_over,shading_rmse,shading_max,pareto";
    // FLIP's column only when it was computed (SweepOptions::wantsFlip), last,
    // so that the other columns keep their places.
    out += r.flip ? ",flip_mean\n" : "\n";
    // An empty CSV field for a figure over no pixels.
    auto field = [](double v) { return std::isnan(v) ? std::string() : num(v, "%.6g"); };
    for (std::size_t i = 0; i < r.configs.size(); ++i) {
        const SweepConfig& c = r.configs[i];
        const SweepMeasured& m = r.measured[i];
        const compare::ErrorFigures &a = m.pixel, &n = m.interior;
        out += std::string(toString(c.renderer)) + "," + toString(c.shading) + "," +
               toString(c.reflection) + "," + field(c.tessellation) + "," + std::to_string(c.msaa) +
               "," + std::to_string(c.spp) + "," + std::to_string(c.width) + "," +
               std::to_string(c.height) + "," + std::to_string(m.triangles) + "," +
               field(m.setupMs) + "," + field(m.frameMedianMs) + "," + field(m.frameMinMs) + "," +
               field(m.frameMaxMs) + "," + field(m.peakRssMiB) + "," + field(m.rssGrowthMiB) + "," +
               field(a.rmse) + "," + field(a.meanAbs) + "," + field(a.p99) + "," + field(a.max) +
               "," + field(a.percentOver) + "," + std::to_string(n.pixels) + "," + field(n.rmse) +
               "," + field(n.meanAbs) + "," + field(n.p99) + "," + field(n.max) + "," +
               field(n.percentOver) + "," + field(m.shading.rmse) + "," + field(m.shading.max) +
               "," + (m.pareto ? "1" : "0");
        if (r.flip) out += "," + (m.flip && m.flip->pixels ? field(m.flip->mean) : std::string());
        out += "\n";
    }
    writeFileAtomically(path, out);
}

json sweepJson(const SweepResult& r, const std::string& commandLine) {
    json out;
    out["schema"] = kSweepSchema;
    out["command"] = commandLine;
    out["scene"] = {{"name", r.sceneName},
                    {"file", r.sceneFile},
                    {"fingerprint", pipeline::fingerprintText(r.fingerprint)}};
    out["threshold"] = r.threshold;
    out["repeat"] = r.repeat;
    out["regions"] = {{"definition", compare::describeRule(rule(r), true)},
                      {"silhouette_depth", r.silhouetteDepth}};
    out["errors"] = {
        {"error", "pixel error over all pixels: against the supersampled exact reference (" +
                      std::to_string(r.referenceSpp) + " stratified samples, box filter)"},
        {"interior",
         "shading error over the interior: against the exact render at the configuration's "
         "own sample positions (coverage and sampling cancel)"},
        {"shading_error", "shading error over all pixels"}};
    if (r.flip)
        out["errors"]["flip"] =
            "HDR-FLIP over all pixels against the supersampled exact reference (compare --flip's "
            "defaults: ACES, exposures from the reference, 67 pixels per degree)";
    out["references"] = json::array();
    for (const pipeline::SweepReference& ref : r.references)
        out["references"].push_back({{"kind", ref.kind},
                                     {"width", ref.width},
                                     {"height", ref.height},
                                     {"reflection", toString(ref.reflection)},
                                     {"samples", ref.samples},
                                     {"positions", ref.positions},
                                     {"tessellation", ref.tessellation},
                                     {"file", ref.file},
                                     {"seconds", ref.seconds},
                                     {"cached", ref.cached}});
    out["configurations"] = json::array();
    for (std::size_t i = 0; i < r.configs.size(); ++i) {
        const SweepConfig& c = r.configs[i];
        const SweepMeasured& m = r.measured[i];
        out["configurations"].push_back(
            {{"renderer", toString(c.renderer)},
             {"shading", toString(c.shading)},
             {"reflection", toString(c.reflection)},
             {"tessellation", c.tessellation},
             {"msaa", c.msaa},
             {"spp", c.spp},
             {"width", c.width},
             {"height", c.height},
             {"triangles", m.triangles},
             {"setup_ms", m.setupMs},
             {"frame_ms",
              {{"median", m.frameMedianMs}, {"min", m.frameMinMs}, {"max", m.frameMaxMs}}},
             {"peak_rss_mib", m.peakRssMiB},
             {"rss_growth_mib", m.rssGrowthMiB},
             {"error", figuresJson(m.pixel)},
             {"interior", figuresJson(m.interior)},
             {"shading_error", figuresJson(m.shading)},
             {"pareto", m.pareto},
             {"instrument",
              {{"timed_aov_targets", m.instrument.timedAovTargets},
               {"timed_aov_values", m.instrument.timedAovValues},
               {"aov_pass_ms", m.instrument.aovPassMs},
               {"colour_identical", m.instrument.colourIdentical}}}});
        if (m.flip) {
            json& config = out["configurations"].back();
            const compare::FlipStats& f = *m.flip;
            const bool any = f.pixels > 0;
            config["flip"] = {{"pixels", f.pixels},
                              {"mean", any ? json(f.mean) : json(nullptr)},
                              {"weighted_median", any ? json(f.weightedMedian) : json(nullptr)},
                              {"max", any ? json(f.max) : json(nullptr)}};
        }
    }
    out["convergence"] = json::array();
    for (const pipeline::SweepSeries& s : r.series) {
        json local = json::array();
        for (double v : s.localInteriorSlopes) local.push_back(orNull(v));
        out["convergence"].push_back({{"series", s.name},
                                      {"slope_rmse", orNull(s.pixelFit.slope)},
                                      {"slope_interior_rmse", orNull(s.interiorFit.slope)},
                                      {"local_slopes_interior_rmse", local},
                                      {"points", s.interiorFit.points}});
    }
    out["plots"] = {"sweep.svg", "sweep.png"};
    if (r.target) {
        const pipeline::SweepTarget& t = *r.target;
        json target = {{"metric", toString(t.metric)}, {"error", t.error}};
        if (t.best) {
            target["configuration"] = *t.best;
            target["frame_ms"] = r.measured[*t.best].frameMedianMs;
            target["reference_ms"] = t.referenceMs;
            target["speedup"] = t.speedup;
        } else {
            target["configuration"] = nullptr;
            target["lowest"] = t.lowest;
        }
        out["target"] = target;
    }
    return out;
}

// Plot 1: pixel error against frame time, one series per group, the Pareto front.
void timePlot(const SweepResult& r, const std::string& dir) {
    plot::Plot p;
    p.title = r.sceneName + ": error against frame time";
    p.xLabel = "frame time, ms (median of " + std::to_string(r.repeat) + ")";
    p.yLabel = "RMSE, pixel error against the supersampled reference (all pixels)";
    for (const pipeline::SweepSeries& g : r.series) {
        plot::Series s;
        s.name = g.name;
        for (std::size_t i : g.configs)
            s.points.push_back({r.measured[i].frameMedianMs, r.measured[i].pixel.rmse,
                                "t=" + num(r.configs[i].tessellation, "%g")});
        p.series.push_back(s);
    }
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < r.configs.size(); ++i)
        if (r.measured[i].pareto) front.push_back(i);
    std::sort(front.begin(), front.end(), [&](std::size_t x, std::size_t y) {
        return r.measured[x].frameMedianMs < r.measured[y].frameMedianMs;
    });
    plot::Series s;
    s.name = "Pareto front";
    s.connect = true;
    s.markers = false;
    s.dashed = true;
    s.color = "#000000";
    for (std::size_t i : front)
        s.points.push_back({r.measured[i].frameMedianMs, r.measured[i].pixel.rmse, ""});
    p.series.push_back(s);
    p.notes.push_back("reference: raytrace exact, spp " + std::to_string(r.referenceSpp) +
                      ", t=" + num(r.referenceTessellation, "%g"));
    for (const pipeline::SweepReference& ref : r.references)
        if (ref.kind == "pixel") {
            p.notes.push_back("reference cost: " + num(1e3 * ref.seconds, "%.0f") + " ms");
            break;
        }
    plot::writePlot(p, dir + "/sweep");
}

// Plot 2: error against tessellation, the fitted slopes in the legend.
bool convergencePlot(const SweepResult& r, const std::string& dir) {
    std::set<double> tessellations;
    for (const SweepConfig& c : r.configs) tessellations.insert(c.tessellation);
    if (tessellations.size() < 2) return false;
    plot::Plot q;
    q.title = r.sceneName + ": convergence with tessellation";
    q.xLabel = "tessellation factor (x the scene's segments)";
    q.yLabel = "RMSE against the exact reference";
    for (const pipeline::SweepSeries& g : r.series) {
        std::vector<std::size_t> idx = g.configs;
        std::sort(idx.begin(), idx.end(), [&](std::size_t x, std::size_t y) {
            return r.configs[x].tessellation < r.configs[y].tessellation;
        });
        plot::Series interior, all;
        interior.name = g.name + " interior (shading), slope " + num(g.interiorFit.slope, "%.2f");
        all.name = g.name + " all (pixel), slope " + num(g.pixelFit.slope, "%.2f");
        interior.connect = all.connect = true;
        all.dashed = true;
        for (std::size_t i : idx) {
            interior.points.push_back({r.configs[i].tessellation, r.measured[i].interior.rmse, ""});
            all.points.push_back({r.configs[i].tessellation, r.measured[i].pixel.rmse, ""});
        }
        q.series.push_back(interior);
        q.series.push_back(all);
    }
    // Matching colours per group: interior solid, all pixels dashed.
    static const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                           "#E69F00", "#56B4E9", "#000000"};
    for (std::size_t i = 0; i < q.series.size(); ++i)
        q.series[i].color = kColours[(i / 2) % std::size(kColours)];
    q.notes.push_back("slope: least squares on log-log");
    q.notes.push_back("solid: interior, shading error (same sample positions)");
    q.notes.push_back("dashed: all pixels, pixel error (supersampled reference)");
    plot::writePlot(q, dir + "/sweep-convergence");
    return true;
}

}  // namespace

// One formatted line appended to `out` (through `line`).
#define SD_APPEND(...) (std::snprintf(line, sizeof line, __VA_ARGS__), out += line)

std::string sweepTable(const SweepResult& r) {
    std::string out;
    char line[512];
    SD_APPEND("%-8s %-7s %-11s %6s %4s %4s %9s %9s %10s %10s %10s %10s %9s", "renderer", "shading",
              "reflection", "tess", "msaa", "spp", "size", "triangles", "setup ms", "frame ms",
              "RMSE", "int. RMSE", "% over");
    // FLIP's column only when it was computed.
    if (r.flip) SD_APPEND(" %10s", "FLIP mean");
    SD_APPEND(" %s\n", "pareto");
    for (std::size_t i = 0; i < r.configs.size(); ++i) {
        const SweepConfig& c = r.configs[i];
        const SweepMeasured& m = r.measured[i];
        // "-" for a figure over no pixels.
        auto cell = [](double v) { return std::isnan(v) ? std::string("-") : num(v, "%.3g"); };
        SD_APPEND("%-8s %-7s %-11s %6g %4d %4d %9s %9zu %10.3g %10.3g %10s %10s %9s",
                  toString(c.renderer), toString(c.shading), toString(c.reflection), c.tessellation,
                  c.msaa, c.spp, (std::to_string(c.width) + "x" + std::to_string(c.height)).c_str(),
                  m.triangles, m.setupMs, m.frameMedianMs, cell(m.pixel.rmse).c_str(),
                  cell(m.interior.rmse).c_str(), cell(m.pixel.percentOver).c_str());
        if (r.flip) SD_APPEND(" %10s", cell(m.flip && m.flip->pixels ? m.flip->mean : NAN).c_str());
        SD_APPEND(" %s\n", m.pareto ? "*" : "");
    }
    SD_APPEND(
        "RMSE: pixel error against the supersampled reference (all pixels); int. RMSE: "
        "shading error at the same sample positions (interior: %s; -: no pixels)\n",
        compare::describeRule(rule(r), true).c_str());
    if (r.flip) SD_APPEND("FLIP mean: HDR-FLIP against the supersampled reference (all pixels)\n");
    auto slope = [](double s) { return std::isfinite(s) ? std::to_string(s).substr(0, 5) : "n/a"; };
    for (const pipeline::SweepSeries& s : r.series)
        SD_APPEND(
            "convergence %s: slope %s (interior, shading error), %s (all pixels, pixel "
            "error)\n",
            s.name.c_str(), slope(s.interiorFit.slope).c_str(), slope(s.pixelFit.slope).c_str());
    for (const pipeline::SweepReference& ref : r.references)
        SD_APPEND("reference %s %dx%d %s, %d samples (%s): %s, %.0f ms%s\n", ref.kind.c_str(),
                  ref.width, ref.height, toString(ref.reflection), ref.samples,
                  ref.positions.c_str(), ref.file.c_str(), 1e3 * ref.seconds,
                  ref.cached ? " (cached)" : "");
    return out;
}

#undef SD_APPEND

std::string targetLine(const SweepResult& r) {
    if (!r.target) return "";
    const pipeline::SweepTarget& t = *r.target;
    const std::string head =
        std::string("target ") + toString(t.metric) + " <= " + num(t.error) + ": ";
    if (!t.best) return head + "no configuration meets it (lowest " + num(t.lowest) + ")";
    const SweepConfig& c = r.configs[*t.best];
    const SweepMeasured& m = r.measured[*t.best];
    return head + pipeline::label(c) + " (" + toString(t.metric) + " " +
           num(pipeline::metric(m, t.metric)) + ", " + num(m.frameMedianMs) + " ms/frame, " +
           std::to_string(m.triangles) + " triangles): " + num(t.speedup, "%.3g") +
           "x cheaper than the reference (" + num(t.referenceMs, "%.0f") + " ms)";
}

void writeSweepReport(const SweepResult& r, const std::string& dir,
                      const std::string& commandLine) {
    writeCsv(r, dir + "/sweep.csv");
    json out = sweepJson(r, commandLine);
    timePlot(r, dir);
    if (convergencePlot(r, dir)) {
        out["plots"].push_back("sweep-convergence.svg");
        out["plots"].push_back("sweep-convergence.png");
    }
    writeFileAtomically(dir + "/sweep.json", out.dump(2) + "\n");
}

}  // namespace shadediff::report
