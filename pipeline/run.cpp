#include "pipeline/run.h"
#include "pipeline/comparison.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

#include <tbb/task_group.h>

#include <nlohmann/json.hpp>

#include "compare/coverage.h"
#include "compare/flip.h"
#include "compare/images.h"
#include "compare/regions.h"

#include "src/image/frame.h"
#include "src/scene/camera.h"
#include "src/scene/frame_info.h"
#include "src/util/clock.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;

// Seconds summed from several threads (RunTimings' parts).
class Accumulated {
public:
    void add(double& part, double seconds) {
        std::lock_guard<std::mutex> lock(mutex_);
        part += seconds;
    }

private:
    std::mutex mutex_;
};

// The EXR carries what made it (describeFrame: renderer, mode, camera, ids'
// names and Cryptomatte layers); the PNG is for eyes.
void writeImages(const Scene& scene, const RenderJob& job, const Frame& frame,
                 const std::string& dir, const RunImage& image) {
    writeFrame(frame, dir + "/" + image.exr,
               describeFrame(scene, job.render, toString(job.renderer), frame));
    writeFrame(frame, dir + "/" + image.png);
}

RunImage imageNames(const std::string& stem) { return {stem + ".png", stem + ".exr"}; }

// Work that mostly waits: every file written ends in two fsyncs
// (writeOutput's contract: ~6.5 ms each on this project's VM, 90 of them in
// `run teapot`, 0.58 s in all, measured with strace), which would hold a TBB
// worker idle. Each write runs on a thread of its own, so the fsyncs overlap
// one another and the cores stay with the renders. wait() rethrows the first
// failure once every write has ended; the destructor waits too (a future of
// std::async does).
class Writers {
public:
    template <typename F>
    void run(F&& write) {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_.push_back(std::async(std::launch::async, std::forward<F>(write)));
    }
    // Call when nothing can start more writes.
    void wait() {
        std::exception_ptr failure;
        for (;;) {
            std::future<void> next;
            {
                std::lock_guard<std::mutex> lock(mutex_);
                if (pending_.empty()) break;
                next = std::move(pending_.back());
                pending_.pop_back();
            }
            try {
                next.get();
            } catch (...) {
                if (!failure) failure = std::current_exception();
            }
        }
        if (failure) std::rethrow_exception(failure);
    }

private:
    std::mutex mutex_;
    std::vector<std::future<void>> pending_;
};

// Compares, and renders the heatmap and the attribution map of the
// comparison (in `compareSeconds`), which `writers` write.
RunComparison compareForRun(const Frame& ref, const Frame& test,
                            const compare::CompareOptions& options, const std::string& dir,
                            const std::string& stem, double& compareSeconds, Writers& writers,
                            const std::function<void(double)>& wrote) {
    const Clock::time_point t = Clock::now();
    RunComparison c;
    c.stem = stem;
    c.result = compare::compareFrames(ref, test, options);
    ComparisonFiles files;
    files.dir = dir;
    files.heatmap = stem + "-heatmap.png";
    files.attribution = stem + "-attribution.png";
    ComparisonOutputs outputs = renderComparisonFiles(ref, test, c.result, options, files);
    c.files = outputs.files;
    compareSeconds = secondsSince(t);
    for (ComparisonWrite& w : outputs.writes)
        writers.run([&wrote, write = std::move(w.write)] {
            const Clock::time_point start = Clock::now();
            write();
            wrote(secondsSince(start));
        });
    return c;
}

}  // namespace

std::vector<std::pair<Shading, double>> parseModeBounds(const std::vector<std::string>& args,
                                                        const std::vector<Shading>& modes,
                                                        const std::string& option) {
    std::vector<std::pair<Shading, double>> out;
    for (const std::string& a : args) {
        const std::size_t eq = a.find('=');
        const std::string value = eq == std::string::npos ? a : a.substr(eq + 1);
        std::size_t used = 0;
        double t = -1;
        try {
            t = std::stod(value, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != value.size() || !(t >= 0))
            throw Error(ExitCode::Usage,
                        option + ": expected T or MODE=T with T >= 0, got \"" + a + "\"");
        if (eq == std::string::npos) {
            for (Shading m : modes) out.emplace_back(m, t);
            continue;
        }
        const auto mode = parseEnum(a.substr(0, eq), kShadings);
        if (!mode || *mode == Shading::Exact)
            throw Error(ExitCode::Usage, option + ": \"" + a.substr(0, eq) +
                                             "\" is not one of flat, gouraud, phong");
        out.emplace_back(*mode, t);
    }
    return out;
}

bool modeFails(const ModeRun& e) {
    return e.twinFails || e.referenceFails || !e.gateError.empty() || !e.coverageGaps.empty();
}

int runProgressSteps(const RunOptions& options) {
    return 3 + (options.flip ? 6 : 5) * int(options.modes.size());
}

std::string fingerprintText(std::uint64_t f) {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(f));
    return b;
}

namespace {

// The plots of a sweep into `dir` when its sweep.json names this scene's
// fingerprint: a sweep of another scene (or of this one before it changed)
// is not shown.
void findSweep(const std::string& dir, std::uint64_t fingerprint, RunResult& r) {
    const fs::path json = fs::path(dir) / "sweep.json";
    std::error_code ec;
    if (!fs::is_regular_file(json, ec)) return;
    try {
        const nlohmann::json j = nlohmann::json::parse(readTextFile(json.string()));
        if (j.at("scene").value("fingerprint", "") != fingerprintText(fingerprint)) return;
    } catch (const std::exception&) {
        return;  // not a sweep's JSON: nothing to show
    }
    if (fs::exists(fs::path(dir) / "sweep.svg")) r.sweepPlot = "sweep.svg";
    if (fs::exists(fs::path(dir) / "sweep-convergence.svg"))
        r.convergencePlot = "sweep-convergence.svg";
}

std::string positionsName(const std::vector<glm::vec2>& positions) {
    if (positions.size() == 1 && positions[0] == glm::vec2(0.5f)) return "pixel centres";
    return "the GL's " + std::to_string(positions.size()) + " MSAA positions";
}

// The gate's figure: the largest error over the interior, or over every
// pixel for frames without ids; nullopt over no finite pixel.
std::optional<double> interiorMax(const compare::CompareResult& c) {
    if (!c.hasIds) return c.pixels > c.nonFinite.either ? std::optional(c.max.value) : std::nullopt;
    const compare::SetStats& in = c.regions[int(compare::Region::Interior)];
    return in.finite > 0 ? std::optional(in.maxError) : std::nullopt;
}

}  // namespace

RunResult run(const Scene& scene, const RunOptions& options) {
    const Clock::time_point start = Clock::now();
    const std::string& dir = options.dir;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw Error(ExitCode::BadInput,
                    "run: cannot create the output folder " + dir + ": " + ec.message());
    // Steps finish on several threads: counted and reported one at a time,
    // so the fractions still rise step by step.
    const double steps = runProgressSteps(options);
    int step = 0;
    std::mutex progressMutex;
    auto advance = [&] {
        std::lock_guard<std::mutex> lock(progressMutex);
        if (options.progress) options.progress(++step / steps);
    };

    RunResult r;
    r.sceneName = scene.name;
    r.description = scene.description;
    r.sceneFile = scene.file;
    r.width = options.width > 0 ? options.width : scene.image.width;
    r.height = options.height > 0 ? options.height : scene.image.height;
    r.triangles = scene.triangleCount();
    r.lights = scene.lights.size();
    r.reflection = scene.render.reflection;
    r.threshold = options.threshold;
    r.fingerprint = fingerprint(scene);
    r.failTwin = options.failTwin;
    for (const Object& o : scene.objects)
        r.exactSurfaces.emplace_back(o.name, exactReferenceName(o));
    RunTimings& times = r.timings;
    Accumulated sum;

    compare::CompareOptions copt = compareOptionsFor(scene, options.threshold, options.threads);
    copt.regions.silhouetteDepth = options.silhouetteDepth;
    RenderJob base;
    base.render = scene.render;
    if (options.msaa > 0) base.render.msaa = options.msaa;
    base.width = r.width;
    base.height = r.height;
    base.threads = options.threads;
    base.backend = options.backend;

    // The work overlaps (the machine's cores are otherwise idle in the
    // single-threaded parts: encoding files, drawing maps, the GL's setup):
    // - this thread renders the raster modes (a GL context belongs to the
    //   thread that made it), the exact reference and the twins;
    // - `pixelThread` renders the supersampled reference, which needs
    //   nothing else, from the start. A thread of its own, joined here: the
    //   ray tracer keeps an Embree device per thread until the thread ends,
    //   and a TBB worker ends only at exit, after Embree's own statics;
    // - `outputs` (TBB tasks) makes each comparison as soon as its inputs
    //   exist, and `writers` (threads, as they mostly wait) writes each file.
    // Every task writes only its own slot of `r` and reads frames that stay
    // put until the thread is joined and the tasks are waited for (declared
    // after the frames, so an exception joins and waits first: a task_group
    // destroyed by an exception cancels and waits for its tasks).
    const std::size_t modes = options.modes.size();
    r.modes.resize(modes);
    std::vector<RenderOutput> rasters(modes);
    std::vector<Frame> twins(modes);
    std::vector<RenderJob> rasterJobs(modes), twinJobs(modes);
    Frame reference, pixelReference;
    RenderJob ref = base;
    ref.renderer = Renderer::Raytrace;
    ref.render.shading = Shading::Exact;
    RenderJob pixel = ref;
    pixel.render.spp = options.referenceSpp;
    r.pixelReferenceSpp = options.referenceSpp;
    r.pixelReference = imageNames("reference-supersampled");
    const std::function<void(double)> wrote = [&](double seconds) {
        sum.add(times.writes, seconds);
    };
    Writers writers;          // destroyed after `outputs`, whose tasks start writes
    tbb::task_group outputs;  // the comparisons
    // Writes `frame` as `image`; the job says what made it.
    auto write = [&](const RenderJob& job, const Frame& frame, const RunImage& image) {
        writers.run([&, job = &job, frame = &frame, image] {
            const Clock::time_point t = Clock::now();
            writeImages(scene, *job, *frame, dir, image);
            wrote(secondsSince(t));
        });
    };
    // Compares `test` with `refFrame` into `slot`, each labelled by its EXR.
    auto compareTask = [&](const Frame& refFrame, const RunImage& refImage, const Frame& test,
                           const RunImage& testImage, const std::string& stem, RunComparison& slot,
                           bool twin = false) {
        compare::CompareOptions o = copt;
        o.regions.twin = twin;
        o.referenceLabel = refImage.exr;
        o.testLabel = testImage.exr;
        outputs.run([&, a = &refFrame, b = &test, c = &slot, o, stem] {
            double compareSeconds = 0;
            *c = compareForRun(*a, *b, o, dir, stem, compareSeconds, writers, wrote);
            sum.add(times.compares, compareSeconds);
            advance();
        });
    };
    // HDR-FLIP of `test` against the exact reference into `slot`, its map
    // written beside the comparison's (STEM-flip.png).
    auto flipTask = [&](const Frame& test, const std::string& stem, std::optional<RunFlip>& slot) {
        outputs.run([&, b = &test, c = &slot, stem] {
            const Clock::time_point tf = Clock::now();
            compare::FlipOptions f;
            f.hdr = true;  // the frames are linear float
            f.threads = options.threads;
            RunFlip out;
            out.result = compare::flipFrames(reference, *b, f);
            if (reference.hasIds() && b->hasIds()) {
                const std::vector<compare::Region> regions = compare::classifyRegions(
                    reference, *b, copt.regions, options.threads, copt.transparentObjects);
                out.regions = compare::flipByRegion(out.result.map, regions);
                out.hasRegions = true;
            }
            out.map = stem + "-flip.png";
            ComparisonFiles files;
            files.dir = dir;
            files.flipMap = out.map;
            // The map is rendered here; its write needs nothing of `out`.
            ComparisonOutputs map =
                renderComparisonFiles(reference, *b, {}, copt, files, &out.result);
            out.result.map = {};
            out.result.exposureMap = {};
            *c = std::move(out);
            sum.add(times.compares, secondsSince(tf));
            writers.run([&, write = std::move(map.writes.front().write)] {
                const Clock::time_point w = Clock::now();
                write();
                wrote(secondsSince(w));
            });
            advance();
        });
    };
    std::exception_ptr pixelFailure;
    std::jthread pixelThread([&] {
        try {
            const Clock::time_point t = Clock::now();
            pixelReference = renderFrame(scene, pixel).frame;
            r.pixelReferenceSeconds = secondsSince(t);
            times.pixelReference = r.pixelReferenceSeconds;
        } catch (...) {
            pixelFailure = std::current_exception();
        }
    });

    // The raster modes first: their sample positions are the reference's.
    Clock::time_point t = Clock::now();
    for (std::size_t i = 0; i < modes; ++i) {
        RenderJob& rj = rasterJobs[i];
        rj = base;
        rj.renderer = Renderer::Raster;
        rj.render.shading = options.modes[i];
        rasters[i] = renderFrame(scene, rj);
        ModeRun& e = r.modes[i];
        e.mode = options.modes[i];
        e.rasterTimings = rasters[i].timings.raster;
        e.raster = imageNames("raster-" + std::string(toString(e.mode)));
        write(rj, rasters[i].frame, e.raster);
        advance();
    }
    times.rasters = secondsSince(t);

    // The references: exact, at those positions (shading error), and
    // supersampled (pixel error, in pixelThread).
    ref.samplePositions = rasters.empty() ? samplePattern(1) : rasters[0].samplePositions;
    t = Clock::now();
    reference = renderFrame(scene, ref).frame;
    r.referenceSeconds = secondsSince(t);
    times.reference = r.referenceSeconds;
    r.referenceSpp = int(ref.samplePositions.size());
    r.referencePositions = positionsName(ref.samplePositions);
    r.reference = imageNames("reference");
    write(ref, reference, r.reference);
    advance();

    t = Clock::now();
    for (std::size_t i = 0; i < modes; ++i) {
        ModeRun& e = r.modes[i];
        const std::string m = toString(e.mode);
        const Frame& raster = rasters[i].frame;
        if (rasters[i].samplePositions != ref.samplePositions)
            throw Error(ExitCode::RenderFailure,
                        "run: the GL sampled " + m + " at other positions than the first mode");
        compareTask(reference, r.reference, raster, e.raster, m + "-vs-reference", e.vsReference);
        if (options.flip) flipTask(raster, m + "-vs-reference", e.flip);
        // The twin: the ray tracer in the same mode, at the GL's own sample positions.
        RenderJob& tj = twinJobs[i];
        tj = ref;
        tj.render.shading = e.mode;
        const Clock::time_point tt = Clock::now();
        twins[i] = renderFrame(scene, tj).frame;
        e.twinSeconds = secondsSince(tt);
        e.twin = imageNames("twin-" + m);
        write(tj, twins[i], e.twin);
        advance();
        compareTask(twins[i], e.twin, raster, e.raster, m + "-vs-twin", e.vsTwin, true);
    }
    times.twins = secondsSince(t);

    t = Clock::now();
    pixelThread.join();
    if (pixelFailure) std::rethrow_exception(pixelFailure);
    write(pixel, pixelReference, r.pixelReference);
    advance();
    for (std::size_t i = 0; i < modes; ++i) {
        ModeRun& e = r.modes[i];
        compareTask(pixelReference, r.pixelReference, rasters[i].frame, e.raster,
                    std::string(toString(e.mode)) + "-vs-supersampled", e.vsPixelReference);
    }
    outputs.wait();
    writers.wait();
    times.waiting = secondsSince(t);

    for (std::size_t i = 0; i < modes; ++i) {
        ModeRun& e = r.modes[i];
        const Frame& raster = rasters[i].frame;
        for (const auto& [other, image] :
             {std::pair{&twins[i], &e.twin}, std::pair{&reference, &r.reference}})
            for (const compare::CoverageGap& g :
                 compare::coverageGaps(*other, raster, copt.objectNames))
                e.coverageGaps.push_back(compare::describeGap(g, image->exr, e.raster.exr));
        e.twinInteriorMax = interiorMax(e.vsTwin.result);
        e.referenceInteriorMax = interiorMax(e.vsReference.result);
        const std::string size = std::to_string(r.width) + "x" + std::to_string(r.height);
        auto undecided = [&](const RunComparison& c, const char* gate) {
            if (!e.gateError.empty()) e.gateError += "; ";
            e.gateError += c.stem + " has no interior pixels at " + size + ", so " + gate +
                           " cannot be decided (a larger --size, or a larger --silhouette-depth)";
        };
        if (!e.twinInteriorMax)
            undecided(e.vsTwin, "--fail-twin");
        else
            e.twinFails = *e.twinInteriorMax > options.failTwin;
        for (const auto& [mode, bound] : options.failReference) {
            if (mode != e.mode) continue;
            if (!e.referenceInteriorMax)
                undecided(e.vsReference, "--fail-reference");
            else if (*e.referenceInteriorMax > bound)
                e.referenceFails = true;
        }
        r.failed = r.failed || modeFails(e);
    }
    findSweep(dir, r.fingerprint, r);
    times.total = secondsSince(start);
    return r;
}

}  // namespace shadediff::pipeline
