#include "cli/run_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <kainjow/mustache.hpp>
#include <nlohmann/json.hpp>

#include "compare/compare.h"
#include "compare/images.h"
#include "compare/json.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "cli/progress.h"
#include "src/embedded.h"
#include "src/error.h"
#include "src/files.h"
#include "src/frame.h"

namespace shadediff {
namespace report_template {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace report_template

namespace cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

struct RunArgs {
    std::string scene = "teapot";
    std::string dir = "out/run";
    std::string size;
    std::string backend = "osmesa";
    double threshold = 0.01;
    int threads = 0;
};

constexpr Shading kModes[] = {Shading::Flat, Shading::Gouraud, Shading::Phong};

double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// "1.234e-05", "0.0123", "12.5", "114467": the report's number format.
std::string num(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char b[32];
    // Counts and pixel coordinates print whole; measurements with 4 digits.
    if (v == std::floor(v) && std::abs(v) < 1e15)
        std::snprintf(b, sizeof b, "%.0f", v);
    else
        std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

// What each mode's picture shows, in words, with the figures that show it.
std::string explanation(Shading mode, const json& c) {
    const json& causes = c["attribution"];
    const double pixels = c["pixels"].get<double>();
    auto pct = [&](const char* k) { return num(100.0 * causes[k].get<double>() / pixels); };
    const std::string tail = " Of all pixels, " + pct("interpolation") +
                             "% differ from the reference in the interior (shading) and " +
                             pct("geometry") +
                             "% on edges and silhouettes (geometry); the largest "
                             "error is " +
                             num(c["error"]["max"]["value"].get<double>()) + "." +
                             (causes["transparency"].get<double>() > 0
                                  ? " " + pct("transparency") +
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

// The report's view of one comparison, every number formatted from `c`.
kainjow::mustache::data comparisonView(const json& c, const std::string& stem) {
    using kainjow::mustache::data;
    data d;
    d.set("rms", num(c["error"]["rms"].get<double>()));
    d.set("mean", num(c["error"]["mean"].get<double>()));
    d.set("p99", num(c["percentiles"]["pixel_error"]["p99"].get<double>()));
    d.set("max", num(c["error"]["max"]["value"].get<double>()));
    d.set("maxX", num(c["error"]["max"]["x"].get<double>()));
    d.set("maxY", num(c["error"]["max"]["y"].get<double>()));
    d.set("psnr",
          num(c["error"]["psnr"].is_number() ? c["error"]["psnr"].get<double>() : INFINITY));
    d.set("percentOver", num(c["over_fail"]["percent"].get<double>()));
    d.set("verdict", c["verdict"].get<std::string>());
    d.set("heatmap", stem + "-heatmap.png");
    d.set("attribution", stem + "-attribution.png");
    d.set("json", stem + ".json");
    d.set("scale", num(c["outputs"]["heatmap"]["scale"].get<double>()));
    data causes;
    data causeRows = data::type::list;
    for (const auto& [name, count] : c["attribution"].items()) {
        causes.set(name, num(count.get<double>()));
        data row;
        row.set("name", name);
        row.set("pixels", num(count.get<double>()));
        row.set("percent", num(100.0 * count.get<double>() / c["pixels"].get<double>()));
        causeRows.push_back(row);
    }
    d.set("causes", causes);
    d.set("causeRows", causeRows);
    data regions = data::type::list;
    std::string interiorMax = "n/a";
    if (c["masks"].is_object())
        for (const auto& [name, r] : c["masks"].items()) {
            data row;
            row.set("name", name);
            row.set("pixels", num(r["pixels"].get<double>()));
            row.set("differing", num(r["differing"].get<double>()));
            row.set("mean", num(r["mean"].get<double>()));
            row.set("rms", num(r["rms"].get<double>()));
            row.set("max", num(r["max"]["value"].get<double>()));
            if (name == "interior") interiorMax = num(r["max"]["value"].get<double>());
            regions.push_back(row);
        }
    d.set("regions", regions);
    d.set("interiorMax", interiorMax);
    return d;
}

// Writes the heatmap (and attribution map) of one comparison and its JSON;
// returns the JSON as the report reads it.
json compareAndWrite(const Frame& ref, const Frame& test, const compare::CompareOptions& options,
                     const std::string& dir, const std::string& stem, bool attribution) {
    compare::CompareResult result = compare::compareFrames(ref, test, options);
    compare::HeatmapOptions heat;
    heat.threads = options.threads;
    compare::OutputFiles outputs;
    outputs.heatmap = stem + "-heatmap.png";
    outputs.colormap = compare::toString(heat.colormap);
    outputs.heatmapScale = compare::heatmapScale(result, heat);
    compare::writeImage(compare::renderHeatmap(ref, test, result, heat),
                        dir + "/" + outputs.heatmap);
    if (attribution) {
        outputs.attribution = stem + "-attribution.png";
        compare::writeImage(compare::renderAttributionMap(ref, test, result, options),
                            dir + "/" + outputs.attribution);
    }
    compare::writeJson(result, outputs, dir + "/" + stem + ".json");
    return json::parse(compare::toJsonText(result, outputs));
}

void writeBoth(const Frame& frame, const std::string& dir, const std::string& stem) {
    writeFrame(frame, dir + "/" + stem + ".exr");
    writeFrame(frame, dir + "/" + stem + ".png");
}

int runJob(const RunArgs& a, const std::string& commandLine) {
    Scene scene = loadSceneArgument(a.scene);
    int width = scene.image.width, height = scene.image.height;
    if (!a.size.empty()) parseSize(a.size, width, height);
    std::error_code ec;
    fs::create_directories(a.dir, ec);
    if (ec || !fs::is_directory(a.dir))
        throw Error(ExitCode::BadInput,
                    "run: cannot create the output folder " + a.dir + ": " + ec.message());

    compare::CompareOptions copt;
    copt.warnThreshold = copt.failThreshold = a.threshold;
    copt.channels = 3;
    copt.threads = a.threads;
    for (const Object& o : scene.objects) {
        copt.objectNames.push_back(o.name);
        const std::uint32_t m = o.mesh.materials.empty() ? 0 : o.mesh.materials[0];
        copt.objectMaterials.push_back(scene.materials[m].name);
        bool transparent = false;
        for (std::uint32_t id : o.mesh.materials) transparent |= scene.materials[id].d < 1.0f;
        copt.transparentObjects.push_back(transparent);
    }

    ProgressBar bar("run " + scene.name);
    const int steps = 1 + 3 * 4;
    int step = 0;
    auto advance = [&] { bar.update(double(++step) / steps); };

    json run;
    run["schema"] = "shadediff-run/1";
    run["scene"] = {{"name", scene.name},
                    {"description", scene.description},
                    {"file", scene.file},
                    {"width", width},
                    {"height", height},
                    {"triangles", scene.triangleCount()},
                    {"lights", scene.lights.size()},
                    {"reflection", toString(scene.render.reflection)}};
    run["threshold"] = a.threshold;
    run["command"] = commandLine;

    // The reference: ray traced, exact.
    raytrace::Options ref;
    ref.render = scene.render;
    ref.render.shading = Shading::Exact;
    ref.width = width;
    ref.height = height;
    ref.threads = a.threads;
    Clock::time_point t = Clock::now();
    const Frame reference = raytrace::render(scene, ref);
    run["reference"] = {{"image", "reference.png"},
                        {"exr", "reference.exr"},
                        {"seconds", since(t)},
                        {"spp", std::max(1, ref.render.spp)}};
    writeBoth(reference, a.dir, "reference");
    advance();

    std::vector<std::vector<std::string>> rows;
    for (Shading mode : kModes) {
        const std::string m = toString(mode);
        raster::Options ro;
        ro.render = scene.render;
        ro.render.shading = mode;
        ro.width = width;
        ro.height = height;
        ro.backend = a.backend == "egl" ? raster::Backend::Egl : raster::Backend::OSMesa;
        raster::Rasterizer rasterizer(scene, ro);
        const Frame raster = rasterizer.draw();
        const raster::Timings rt = rasterizer.timings();
        writeBoth(raster, a.dir, "raster-" + m);
        advance();

        // The twin: the ray tracer in the same mode, at the GL's own sample positions.
        raytrace::Options to = ref;
        to.render.shading = mode;
        to.samplePositions = rasterizer.samplePositions();
        t = Clock::now();
        const Frame twin = raytrace::render(scene, to);
        const double twinSeconds = since(t);
        writeBoth(twin, a.dir, "twin-" + m);
        advance();

        copt.referenceLabel = "reference.exr";
        copt.testLabel = "raster-" + m + ".exr";
        json vsRef = compareAndWrite(reference, raster, copt, a.dir, m + "-vs-reference", true);
        advance();
        copt.referenceLabel = "twin-" + m + ".exr";
        json vsTwin = compareAndWrite(twin, raster, copt, a.dir, m + "-vs-twin", true);
        advance();

        json entry;
        entry["mode"] = m;
        entry["raster"] = {{"image", "raster-" + m + ".png"},
                           {"exr", "raster-" + m + ".exr"},
                           {"setup_ms", 1e3 * rt.setupSeconds},
                           {"draw_ms", 1e3 * rt.drawSeconds},
                           {"readback_ms", 1e3 * rt.readbackSeconds},
                           {"samples", rt.samples},
                           {"renderer", rt.renderer}};
        entry["twin"] = {{"image", "twin-" + m + ".png"},
                         {"exr", "twin-" + m + ".exr"},
                         {"seconds", twinSeconds}};
        entry["vs_reference"] = vsRef;
        entry["vs_twin"] = vsTwin;
        entry["explanation"] = explanation(mode, vsRef);
        run["modes"].push_back(entry);
        rows.push_back({m, num(vsRef["error"]["rms"].get<double>()),
                        num(vsRef["percentiles"]["pixel_error"]["p99"].get<double>()),
                        num(vsRef["error"]["max"]["value"].get<double>()),
                        num(vsRef["over_fail"]["percent"].get<double>()),
                        num(vsTwin["error"]["max"]["value"].get<double>()),
                        num(1e3 * rt.drawSeconds)});
    }
    // A sweep run into the same folder (shadediff sweep SCENE -o DIR): its plots join the report.
    const std::string sweepPlot = fs::exists(fs::path(a.dir) / "sweep.svg") ? "sweep.svg" : "";
    const std::string convergencePlot =
        fs::exists(fs::path(a.dir) / "sweep-convergence.svg") ? "sweep-convergence.svg" : "";
    if (!sweepPlot.empty()) run["sweep"] = sweepPlot;
    if (!convergencePlot.empty()) run["sweep_convergence"] = convergencePlot;
    writeFileAtomically(a.dir + "/run.json", run.dump(2) + "\n");

    // The report: a mustache template (HTML-escaped), every number from run.json.
    using kainjow::mustache::data;
    data view;
    data sceneView;
    for (const auto& [k, v] : run["scene"].items())
        sceneView.set(k, v.is_string() ? v.get<std::string>() : num(v.get<double>()));
    view.set("scene", sceneView);
    data refView;
    refView.set("image", "reference.png");
    refView.set("seconds", num(run["reference"]["seconds"].get<double>()));
    refView.set("spp", num(run["reference"]["spp"].get<double>()));
    view.set("reference", refView);
    view.set("threshold", num(a.threshold));
    view.set("command", commandLine);
    data displaySize;
    // Images are shown at about 360 px on their long side (pixelated when enlarged).
    const double shown = 360.0 / std::max(width, height);
    displaySize.set("width", num(std::round(width * shown)));
    displaySize.set("height", num(std::round(height * shown)));
    view.set("display", displaySize);
    data modes = data::type::list;
    for (const json& e : run["modes"]) {
        const std::string m = e["mode"];
        data mv;
        mv.set("mode", m);
        mv.set("explanation", e["explanation"].get<std::string>());
        data rv;
        rv.set("image", e["raster"]["image"].get<std::string>());
        rv.set("exr", e["raster"]["exr"].get<std::string>());
        rv.set("drawMs", num(e["raster"]["draw_ms"].get<double>()));
        mv.set("raster", rv);
        data tv;
        tv.set("image", e["twin"]["image"].get<std::string>());
        tv.set("exr", e["twin"]["exr"].get<std::string>());
        mv.set("twin", tv);
        mv.set("reference", refView);
        mv.set("vsReference", comparisonView(e["vs_reference"], m + "-vs-reference"));
        mv.set("vsTwin", comparisonView(e["vs_twin"], m + "-vs-twin"));
        modes.push_back(mv);
    }
    view.set("modes", modes);
    data rasterView;
    rasterView.set("renderer", run["modes"][0]["raster"]["renderer"].get<std::string>());
    rasterView.set("samples", num(run["modes"][0]["raster"]["samples"].get<double>()));
    view.set("raster", rasterView);
    if (!sweepPlot.empty()) {
        data sweep;
        sweep.set("plot", sweepPlot);
        if (!convergencePlot.empty())
            sweep.set("convergence", convergencePlot);
        else
            sweep.set("convergence", false);
        view.set("sweep", sweep);
    } else {
        view.set("sweep", false);
    }

    const EmbeddedFile& tpl = report_template::kFiles[0];
    kainjow::mustache::mustache page(std::string(tpl.data, tpl.size));
    if (!page.is_valid())
        throw Error(ExitCode::RenderFailure, "run: report template: " + page.error_message());
    const std::string html = page.render(view);
    writeFileAtomically(a.dir + "/report.html", html);
    advance();

    std::printf("%-8s %10s %10s %10s %10s %12s %10s\n", "mode", "RMSE", "p99", "max",
                ("% > " + num(a.threshold)).c_str(), "max vs twin", "draw ms");
    for (const auto& r : rows)
        std::printf("%-8s %10s %10s %10s %10s %12s %10s\n", r[0].c_str(), r[1].c_str(),
                    r[2].c_str(), r[3].c_str(), r[4].c_str(), r[5].c_str(), r[6].c_str());
    std::printf("report: %s\n", fs::absolute(fs::path(a.dir) / "report.html").string().c_str());
    return 0;
}

}  // namespace

std::vector<Command> registerRunCommands(CLI::App& app) {
    auto a = std::make_shared<RunArgs>();
    CLI::App* cmd = app.add_subcommand(
        "run",
        "The main job: reference + every raster mode and its ray-traced twin, compared, "
        "with DIR/report.html");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name")->default_str("teapot");
    cmd->add_option("-o,--output", a->dir, "Output folder")->default_str("out/run");
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    cmd->add_option("--threshold", a->threshold,
                    "Pixel error counted as differing in the summary (linear units)")
        ->check(CLI::PositiveNumber)
        ->default_str("0.01");
    cmd->add_option("--gl-backend", a->backend, "Headless GL for the rasterizer")
        ->check(CLI::IsMember({"osmesa", "egl"}))
        ->default_str("osmesa");
    cmd->add_option("--threads", a->threads, "Ray tracer threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    return {{cmd, [a] { return runJob(*a, "shadediff run " + a->scene + " -o " + a->dir); }}};
}

}  // namespace cli
}  // namespace shadediff
