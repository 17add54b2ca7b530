// shadediff.render, run, sweep, validate: the pipeline's jobs with the
// options of their CLI commands, the GIL released while they work, and
// their results as the documents the CLI writes (report/).
#include "pipeline/render.h"
#include "pipeline/run.h"
#include "pipeline/stability.h"
#include "pipeline/sweep.h"
#include "pipeline/sweep_axes.h"
#include "pipeline/validate.h"
#include "python/binding/binding.h"
#include "python/binding/options.h"
#include "report/run_report.h"
#include "report/sweep_report.h"
#include "report/validate_report.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::python {
namespace {

// A progress callback for a job: `fn(fraction)` under the GIL, from
// whichever thread reports. The callable is held by the caller's frame
// (`fn` outlives the job), so copies of the std::function own nothing and
// may be destroyed without the GIL. An exception it raises is reported as
// unraisable (printed) and the job goes on.
std::function<void(double)> progressOf(const py::object& fn) {
    if (fn.is_none()) return {};
    PyObject* callable = fn.ptr();
    return [callable](double fraction) {
        py::gil_scoped_acquire acquire;
        const py::handle fn(callable);
        try {
            fn(fraction);
        } catch (py::error_already_set& e) {
            e.discard_as_unraisable("the progress callback of shadediff");
        }
    };
}

nlohmann::ordered_json timingsJson(const pipeline::RenderJob& job,
                                   const pipeline::RenderOutput& out) {
    const pipeline::RenderTimings& t = out.timings;
    nlohmann::ordered_json j = {{"setup_seconds", t.setupSeconds},
                                {"render_seconds", t.renderSeconds}};
    if (job.renderer == pipeline::Renderer::Raytrace) {
        j["rays"] = t.rays;
        j["samples"] = out.samplePositions.size();
        return j;
    }
    const raster::Timings& r = t.raster;
    j["context_seconds"] = r.contextSeconds;
    j["compile_seconds"] = r.compileSeconds;
    j["draw_seconds"] = r.drawSeconds;
    j["readback_seconds"] = r.readbackSeconds;
    j["samples"] = r.samples;
    j["gl_renderer"] = r.renderer;
    return j;
}

// The render job of `shadediff render`: the scene's settings, each option
// given replacing its value.
pipeline::RenderJob renderJob(const PyScene& s, Options& o) {
    pipeline::RenderJob job;
    job.renderer = o.choice(opt::kRenderer, pipeline::Renderer::Raytrace, pipeline::kRenderers);
    job.render = s.scene.render;
    job.render.shading = o.choice(opt::kShading, job.render.shading, kShadings);
    job.render.reflection = o.choice(opt::kReflection, job.render.reflection, kReflections);
    job.render.interpolation =
        o.choice(opt::kInterpolation, job.render.interpolation, kInterpolations);
    job.render.spp = o.integer(opt::kRenderSpp, job.render.spp);
    job.render.msaa = o.integer(opt::kMsaa, job.render.msaa);
    if (o.has("msaa") && (job.render.msaa & (job.render.msaa - 1)))
        o.fail("msaa", "expected 1, 2, 4, 8 or 16, got " + std::to_string(job.render.msaa));
    if (o.has("size")) sizeArgument(o.object("size"), job.width, job.height);
    job.threads = o.integer(opt::kThreads, 0);
    job.backend = o.choice(opt::kGlBackend, raster::Backend::OSMesa, raster::kBackends);
    job.aovs = o.flag("aovs", true);
    return job;
}

std::shared_ptr<PyFrame> render(std::shared_ptr<const PyScene> scene, py::kwargs kwargs) {
    Options o("render", kwargs);
    pipeline::RenderJob job = renderJob(*scene, o);
    const py::object progress = o.object("progress");
    o.finish();
    job.progress = progressOf(progress);
    auto f = std::make_shared<PyFrame>();
    {
        py::gil_scoped_release release;
        pipeline::RenderOutput out = pipeline::renderFrame(scene->scene, job);
        f->frame = std::move(out.frame);
        f->timings = timingsJson(job, out);
    }
    f->label = "frame";
    f->source = scene;
    f->settings = job.render;
    f->renderer = toString(job.renderer);
    return f;
}

template <typename E, std::size_t N>
std::vector<E> choices(Options& o, const std::string& name, std::vector<E> fallback,
                       const E (&values)[N]) {
    const py::object list = o.object(name);
    if (list.is_none()) return fallback;
    if (py::isinstance<py::str>(list)) o.fail(name, "expected a list of names");
    std::vector<E> out;
    for (const py::handle& v : list)
        out.push_back(enumArgument("run: " + name, py::str(v).cast<std::string>(), values));
    if (out.empty()) o.fail(name, "no values");
    return out;
}

// run(): RunOptions from `shadediff run`'s options; run.json and the rest
// written into `dir`.
void runJob(std::shared_ptr<const PyScene> scene, const std::string& dir,
            const std::string& commandLine, py::kwargs kwargs) {
    Options o("run", kwargs);
    pipeline::RunOptions options;
    options.dir = dir;
    if (o.has("size")) sizeArgument(o.object("size"), options.width, options.height);
    options.threshold = o.number(opt::kRunThreshold, options.threshold);
    options.threads = o.integer(opt::kThreads, 0);
    options.backend = o.choice(opt::kGlBackend, raster::Backend::OSMesa, raster::kBackends);
    options.modes = choices(o, "modes", options.modes, pipeline::kRasterModes);
    options.msaa = o.integer(opt::kMsaa, 0);
    options.referenceSpp = o.integer(opt::kRunSpp, options.referenceSpp);
    options.failTwin = o.number(opt::kFailTwin, options.failTwin);
    std::vector<std::string> bounds;
    const py::object failReference = o.object(opt::kFailReference);
    if (py::isinstance<py::float_>(failReference) || py::isinstance<py::int_>(failReference))
        bounds.push_back(std::to_string(failReference.cast<double>()));
    else if (py::isinstance<py::str>(failReference))
        bounds.push_back(failReference.cast<std::string>());
    else if (!failReference.is_none())
        for (const py::handle& b : failReference) bounds.push_back(py::str(b));
    options.failReference = pipeline::parseModeBounds(bounds, options.modes, "fail_reference");
    options.silhouetteDepth = o.number(opt::kSilhouetteDepth, options.silhouetteDepth);
    options.flip = o.flag(opt::kRunFlip);
    const py::object progress = o.object("progress");
    o.finish();
    options.progress = progressOf(progress);
    py::gil_scoped_release release;
    const pipeline::RunResult r = pipeline::run(scene->scene, options);
    report::writeRunReport(r, dir, commandLine);
}

// vary={key: [values]} as sweep's --vary KEY=V1,V2,... (pipeline/sweep_axes.h
// checks them); a size is "WxH" or (w, h).
pipeline::SweepAxes sweepAxes(Options& o) {
    pipeline::SweepAxes axes;
    const py::object vary = o.object(opt::kVary);
    if (vary.is_none()) return axes;
    if (!py::isinstance<py::dict>(vary))
        o.fail("vary",
               "expected a dict {key: [values]} (keys: renderer, shading, reflection, "
               "tessellation, msaa, spp, size)");
    std::vector<std::string> args;
    for (const auto& [k, values] : vary.cast<py::dict>()) {
        std::string arg = std::string(py::str(k)) + "=";
        py::list list = py::isinstance<py::str>(values) || !py::hasattr(values, "__iter__")
                            ? py::list(py::make_tuple(values))
                            : py::list(py::reinterpret_borrow<py::object>(values));
        for (std::size_t i = 0; i < list.size(); ++i) {
            const py::handle v = list[i];
            std::string text = py::str(v);
            if (py::isinstance<py::tuple>(v) || py::isinstance<py::list>(v)) {
                int w = 0, h = 0;
                sizeArgument(py::reinterpret_borrow<py::object>(v), w, h);
                text = std::to_string(w) + "x" + std::to_string(h);
            }
            arg += (i ? "," : "") + text;
        }
        args.push_back(arg);
    }
    pipeline::addSweepAxes(axes, args);
    return axes;
}

// sweep(): SweepOptions from `shadediff sweep`'s options; sweep.json and the
// rest written into `dir`. Returns whether a target was asked for and met.
void sweepJob(std::shared_ptr<const PyScene> scene, const std::string& dir,
              const std::string& commandLine, py::kwargs kwargs) {
    Options o("sweep", kwargs);
    pipeline::SweepOptions options;
    options.dir = dir;
    options.axes = sweepAxes(o);
    if (o.has("size")) sizeArgument(o.object("size"), options.width, options.height);
    options.repeat = o.integer(opt::kRepeat, options.repeat);
    options.referenceSpp = o.integer(opt::kReferenceSpp, options.referenceSpp);
    options.referenceTessellation = o.number(opt::kReferenceTessellation, 0);
    options.threshold = o.number(opt::kSweepThreshold, options.threshold);
    options.silhouetteDepth = o.number(opt::kSilhouetteDepth, options.silhouetteDepth);
    options.backend = o.choice(opt::kGlBackend, raster::Backend::OSMesa, raster::kBackends);
    options.threads = o.integer(opt::kThreads, 0);
    if (o.has(opt::kTargetError)) options.targetError = o.number(opt::kTargetError, 0);
    options.targetMetric =
        o.choice(opt::kTargetMetric, options.targetMetric, pipeline::kSweepMetrics);
    options.flip = o.flag(opt::kSweepFlip);
    const py::object progress = o.object("progress");
    o.finish();
    options.progress = progressOf(progress);
    py::gil_scoped_release release;
    const pipeline::SweepResult r = pipeline::sweep(scene->scene, options);
    report::writeSweepReport(r, dir, commandLine);
}

std::shared_ptr<PyFrame> probeFrame(Frame&& frame, const std::string& label) {
    auto f = std::make_shared<PyFrame>();
    f->frame = std::move(frame);
    f->label = label;
    return f;
}

// validate(): the user's shader against the model; validate.json's document
// and each probe's images as Frames ({probe: {"reference", "yours",
// "explained"}}), and with `dir` every file `validate -o DIR` writes.
py::tuple validateJob(std::shared_ptr<const PyScene> scene, const std::string& commandLine,
                      py::kwargs kwargs) {
    Options o("validate", kwargs);
    pipeline::ValidateOptions options;
    const std::string fragment = o.text(opt::kFragment, "");
    const std::string vertex = o.text(opt::kVertex, "");
    options.shader.fragment = o.has("fragment_source") ? o.text("fragment_source", "")
                              : fragment.empty()       ? ""
                                                       : readTextFile(fragment);
    options.shader.fragmentFile = fragment.empty() ? "<fragment_source>" : fragment;
    options.shader.vertex = o.has("vertex_source") ? o.text("vertex_source", "")
                            : vertex.empty()       ? ""
                                                   : readTextFile(vertex);
    if (!options.shader.vertex.empty())
        options.shader.vertexFile = vertex.empty() ? "<vertex_source>" : vertex;
    if (options.shader.fragment.empty())
        usage("validate: give fragment=PATH or fragment_source=TEXT (the fragment stage)");
    options.reflection =
        o.choice(opt::kValidateReflection, scene->scene.render.reflection, kReflections);
    if (options.reflection != Reflection::Phong && options.reflection != Reflection::BlinnPhong)
        throw Error(ExitCode::Usage, std::string("validate: the reflection is ") +
                                         toString(options.reflection) +
                                         "; the shader interface has phong and blinn-phong");
    options.twoSided = scene->scene.render.twoSided;
    options.probeSize = o.integer(opt::kProbeSize, options.probeSize);
    options.backend = o.choice(opt::kGlBackend, raster::Backend::OSMesa, raster::kBackends);
    const std::string dir = o.text(opt::kValidateOutput, "");
    const py::object progress = o.object("progress");
    o.finish();
    options.progress = progressOf(progress);
    pipeline::ValidateResult r;
    std::string json;
    {
        py::gil_scoped_release release;
        r = pipeline::validate(scene->scene, options);
        if (!dir.empty()) report::writeValidateReport(r, dir, commandLine);
        json = report::validateJson(r, commandLine, !dir.empty());
    }
    py::dict images;
    for (pipeline::ProbeResult& p : r.probes) {
        py::dict probe;
        probe["reference"] = probeFrame(std::move(p.reference), p.name + "-reference");
        probe["yours"] = probeFrame(std::move(p.test), p.name + "-yours");
        probe["explained"] = p.explained.pixelCount()
                                 ? py::cast(probeFrame(std::move(p.explained), p.name))
                                 : py::none();
        images[p.name.c_str()] = probe;
    }
    return py::make_tuple(json, images);
}

// stability(): stability --json's document, as text.
std::string stabilityJob(std::shared_ptr<const PyScene> scene, const std::string& backend) {
    const raster::Backend b = enumArgument("stability: backend", backend, raster::kBackends);
    py::gil_scoped_release release;
    return pipeline::stabilityJson(pipeline::stability(scene ? &scene->scene : nullptr, b)).dump();
}

}  // namespace

void bindJobs(py::module_& m) {
    m.def("render", &render, py::arg("scene"));
    m.def("run", &runJob, py::arg("scene"), py::arg("dir"), py::arg("command_line"));
    m.def("sweep", &sweepJob, py::arg("scene"), py::arg("dir"), py::arg("command_line"));
    m.def("validate", &validateJob, py::arg("scene"), py::arg("command_line"));
    m.def("stability", &stabilityJob, py::arg("scene").none(true), py::arg("backend"));
}

}  // namespace shadediff::python
