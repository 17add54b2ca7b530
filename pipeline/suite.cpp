#include "pipeline/suite.h"
#include "pipeline/comparison.h"
#include "pipeline/shard.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <set>
#include <thread>

#include "compare/coverage.h"
#include "compare/images.h"
#include "compare/json.h"
#include "src/load/scene_loader.h"
#include "src/scene/frame_info.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;

std::string format(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

// Frames and scenes made once per suite and shared by the cases that need
// them (references of the same scene, size, model and sample positions);
// the first case to ask renders, the others wait for it.
template <typename T>
class OnceCache {
public:
    // The value of `key`, made by `make` (which returns it and its cost in
    // seconds) the first time; `seconds` is that cost for the maker, 0 for
    // everyone else.
    template <typename Make>
    std::shared_ptr<const T> get(const std::string& key, Make make, double& seconds) {
        std::promise<std::shared_ptr<const T>> promise;
        std::shared_future<std::shared_ptr<const T>> future;
        bool maker = false;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = entries_.find(key);
            if (it == entries_.end()) {
                future = promise.get_future().share();
                entries_.emplace(key, future);
                order_.push_back(key);
                // Bounded: the oldest goes (cases sharing a reference are
                // mostly neighbours in the manifest); its users keep their copy.
                if (order_.size() > capacity_) {
                    entries_.erase(order_.front());
                    order_.pop_front();
                }
                maker = true;
            } else {
                future = it->second;
            }
        }
        seconds = 0;
        if (maker) {
            try {
                const Clock::time_point t = Clock::now();
                promise.set_value(std::make_shared<const T>(make()));
                seconds = secondsSince(t);
            } catch (...) {
                promise.set_exception(std::current_exception());
            }
        }
        return future.get();
    }

    explicit OnceCache(std::size_t capacity) : capacity_(capacity) {}

private:
    std::size_t capacity_;
    std::mutex mutex_;
    std::map<std::string, std::shared_future<std::shared_ptr<const T>>> entries_;
    std::deque<std::string> order_;  // keys, oldest first
};

std::string positionsKey(const std::vector<glm::vec2>& positions) {
    std::string k;
    for (const glm::vec2& p : positions) k += format("%.9g,", p.x) + format("%.9g;", p.y);
    return k;
}

struct Shared {
    const SuiteOptions& options;
    int threads = 1;
    OnceCache<Scene> scenes{std::numeric_limits<std::size_t>::max()};
    OnceCache<Frame> references{64};  // 64 frames of 256x256 with AOVs: ~200 MiB
};

// The figures of the case's mask, and its verdict.
void judge(const SuiteCase& c, const compare::CompareResult& r, CaseResult& out) {
    CaseFigures& f = out.figures;
    const bool interior = c.mask == SuiteMask::Interior && r.hasIds;
    const compare::SetStats& in = r.regions[int(compare::Region::Interior)];
    f.allMax = r.max.value;
    f.allRms = r.rmsError;
    f.psnr = r.psnr;
    f.interiorMax = r.hasIds && in.finite ? in.maxError : std::nan("");
    if (interior) {
        f.pixels = in.pixels;
        f.over = in.overFail;
        f.max = in.maxError;
        f.rms = in.rmsError;
        f.mean = in.meanError;
        f.maxX = in.maxX;
        f.maxY = in.maxY;
    } else {
        f.pixels = r.pixels;
        f.over = r.overFail.count + r.nonFinite.mismatched;
        f.max = r.max.value;
        f.rms = r.rmsError;
        f.mean = r.meanError;
        f.maxX = r.max.x;
        f.maxY = r.max.y;
    }
    f.percentOver = f.pixels ? 100.0 * double(f.over) / double(f.pixels) : 0;
    if (f.pixels == 0) {
        // A bound over no pixels passes anything: the case tests nothing.
        out.status = CaseStatus::Error;
        out.errorCode = int(ExitCode::BadInput);
        out.message = "the interior mask has no pixels at " + std::to_string(r.width) + "x" +
                      std::to_string(r.height) +
                      " (every pixel of an object lies on a silhouette or a coverage difference): "
                      "use \"mask\": \"all\" or a larger size";
        return;
    }
    const bool fails = double(f.over) > c.failPercent / 100.0 * double(f.pixels);
    out.status = fails ? CaseStatus::Fail : CaseStatus::Pass;
    const std::string what = std::string(interior ? "interior" : "all-pixel") + " " +
                             (c.against == Against::Golden ? "image" : toString(c.metric)) +
                             " error against " + out.referenceKind;
    out.message = what + ": max " + format("%.4g", f.max) + " at (" + std::to_string(f.maxX) +
                  ", " + std::to_string(f.maxY) + "), rms " + format("%.4g", f.rms) + "; " +
                  std::to_string(f.over) + " of " + std::to_string(f.pixels) + " pixels (" +
                  format("%.3g", f.percentOver) + "%) over " + format("%g", c.fail) + ", allowed " +
                  format("%g", c.failPercent) + "%";
}

// An object one frame draws and the other misses (compare/coverage.h) fails
// the case whatever its mask: the interior leaves such pixels out, so a
// reference that draws nothing would otherwise pass (or leave an empty
// interior, which says less).
void missedObjects(const Frame& ref, const Frame& test, const compare::CompareOptions& copt,
                   CaseResult& out) {
    std::string gaps;
    for (const compare::CoverageGap& g : compare::coverageGaps(ref, test, copt.objectNames))
        gaps += (gaps.empty() ? "" : "; ") + compare::describeGap(g, "the reference", "the test");
    if (gaps.empty()) return;
    out.message = out.status == CaseStatus::Error ? gaps : gaps + "; " + out.message;
    out.status = CaseStatus::Fail;
    out.errorCode = 0;
}

// The case's "flip" rule: HDR-FLIP (the frames are linear float) of the
// test against the reference, its figures over the mask judge() used.
void judgeFlip(const SuiteCase& c, const Frame& ref, const Frame& test,
               const compare::CompareResult& r, const compare::CompareOptions& copt, int threads,
               CaseResult& out) {
    std::vector<std::uint8_t> mask;
    if (c.mask == SuiteMask::Interior && r.hasIds) {
        const std::vector<compare::Region> regions =
            compare::classifyRegions(ref, test, copt.regions, threads, copt.transparentObjects);
        mask.resize(regions.size());
        for (std::size_t i = 0; i < regions.size(); ++i)
            mask[i] = regions[i] == compare::Region::Interior;
    }
    compare::FlipOptions f;
    f.hdr = true;
    f.threads = threads;
    f.mask = mask;
    const compare::FlipResult flip = compare::flipFrames(ref, test, f);
    const compare::FlipVerdict v = compare::applyFlipRule(flip, c.flipRule, mask);
    CaseFigures& fig = out.figures;
    fig.flipMean = flip.stats.mean;
    fig.flipMax = flip.stats.max;
    fig.flipPercentile = v.percentileValue;
    out.message += "; FLIP mean " + format("%.4g", fig.flipMean);
    if (c.flipRule.failMean == c.flipRule.failMean)
        out.message += " (bound " + format("%g", c.flipRule.failMean) + ")";
    if (c.flipRule.percentile == c.flipRule.percentile)
        out.message += ", weighted p" + format("%g", c.flipRule.percentile) + " " +
                       format("%.4g", fig.flipPercentile) + " (bound " +
                       format("%g", c.flipRule.percentileThreshold) + ")";
    if (v.failed) out.status = CaseStatus::Fail;
}

// The golden of a case for --update: written when new or different, with
// what changed; `test` is the render.
void updateGolden(const SuiteCase& c, const Scene& scene, const RenderJob& job, const Frame& test,
                  CaseUpdate& u) {
    std::error_code ec;
    if (fs::is_regular_file(c.golden, ec)) {
        const Frame old = readFrame(c.golden);
        if (old.width == test.width && old.height == test.height) {
            compare::CompareOptions o;
            o.warnThreshold = o.failThreshold = 0;
            o.channels = 3;  // RGB: the EXR's alpha is coverage, the render's 1
            o.threads = job.threads;
            const compare::CompareResult r = compare::compareFrames(old, test, o);
            u.max = r.max.value;
            u.rms = r.rmsError;
            u.differing = r.overFail.count + r.nonFinite.mismatched;
            if (u.differing == 0) {
                u.action = "unchanged";
                return;
            }
        } else {
            u.max = std::numeric_limits<double>::infinity();
        }
        u.action = "changed";
    } else {
        u.action = "created";
    }
    fs::create_directories(fs::path(c.golden).parent_path(), ec);
    writeFrame(test, c.golden, describeFrame(scene, job.render, toString(job.renderer), test));
}

CaseResult runCase(const SuiteCase& c, Shared& shared) {
    const Clock::time_point start = Clock::now();
    const SuiteOptions& options = shared.options;
    CaseResult out;
    out.spec = c;
    out.threads = shared.threads;
    const std::shared_ptr<const Scene> scene = shared.scenes.get(
        c.sceneFile, [&] { return loadScene(c.sceneFile, withEnvironmentLimits()); },
        out.timings.sceneSeconds);

    RenderJob job;
    job.renderer = c.renderer;
    job.render = scene->render;
    job.render.shading = c.shading;
    if (c.reflectionSet) job.render.reflection = c.reflection;
    if (c.msaa > 0) job.render.msaa = c.msaa;
    if (c.spp > 0) job.render.spp = c.spp;
    job.width = c.width > 0 ? c.width : scene->image.width;
    job.height = c.height > 0 ? c.height : scene->image.height;
    job.threads = shared.threads;
    job.backend = options.backend;
    const RenderOutput test = renderFrame(*scene, job);
    out.timings.setupSeconds = test.timings.setupSeconds;
    out.timings.contextSeconds = test.timings.raster.contextSeconds;
    out.timings.renderSeconds = test.timings.renderSeconds;

    std::shared_ptr<const Frame> reference;
    if (c.against == Against::Golden) {
        if (options.update) updateGolden(c, *scene, job, test.frame, out.update);
        std::error_code ec;
        if (!fs::is_regular_file(c.golden, ec))
            throw Error(ExitCode::BadInput,
                        "no golden " + c.golden + " (shadediff suite --update writes it)");
        const Clock::time_point t = Clock::now();
        reference = std::make_shared<const Frame>(readFrame(c.golden));
        out.timings.referenceSeconds = secondsSince(t);
        out.referenceKind = "golden " + c.golden;
    } else {
        RenderJob ref = job;
        ref.renderer = Renderer::Raytrace;
        ref.render.shading = c.against == Against::Twin ? c.shading : Shading::Exact;
        if (c.metric == SuiteMetric::Pixel) {
            ref.render.spp = options.referenceSpp;
            ref.samplePositions.clear();
            out.referenceKind =
                "exact, " + std::to_string(options.referenceSpp) + " stratified samples per pixel";
        } else {
            ref.samplePositions = test.samplePositions;
            const std::string at =
                test.samplePositions.size() == 1
                    ? "pixel centres"
                    : std::to_string(test.samplePositions.size()) + " samples per pixel";
            out.referenceKind = std::string(c.against == Against::Twin ? "twin" : "exact") +
                                " at the render's " + at;
        }
        const std::string key = c.sceneFile + "|" + toString(ref.render.shading) + "|" +
                                toString(ref.render.reflection) + "|" + std::to_string(ref.width) +
                                "x" + std::to_string(ref.height) + "|" +
                                std::to_string(ref.render.spp) + "|" +
                                positionsKey(ref.samplePositions);
        reference = shared.references.get(
            key, [&] { return renderFrame(*scene, ref).frame; }, out.timings.referenceSeconds);
    }

    const Clock::time_point t = Clock::now();
    compare::CompareOptions copt = compareOptionsFor(*scene, c.fail, shared.threads);
    // A twin or a golden renders the same mesh: centres on other triangles are tie-breaks.
    copt.regions.twin = c.against != Against::Exact;
    copt.referenceLabel = out.referenceKind;
    copt.testLabel = c.name;
    const compare::CompareResult r = compare::compareFrames(*reference, test.frame, copt);
    judge(c, r, out);
    missedObjects(*reference, test.frame, copt, out);
    if (c.flipRule.any() && out.status != CaseStatus::Error)
        judgeFlip(c, *reference, test.frame, r, copt, shared.threads, out);
    out.timings.compareSeconds = secondsSince(t);
    const Clock::time_point written = Clock::now();

    if (out.status == CaseStatus::Pass && !options.passingImages) {
        out.timings.totalSeconds = secondsSince(start);
        return out;
    }
    const std::string rel = "cases/" + c.name;
    const fs::path folder = fs::path(options.dir) / rel;
    std::error_code ec;
    fs::create_directories(folder, ec);
    out.test = rel + "/test.png";
    out.reference = rel + "/reference.png";
    out.heatmap = rel + "/heatmap.png";
    out.json = rel + "/compare.json";
    writeFrame(test.frame, (fs::path(options.dir) / out.test).string());
    writeFrame(*reference, (fs::path(options.dir) / out.reference).string());
    ComparisonFiles files;
    files.dir = folder.string();
    files.heatmap = "heatmap.png";
    files.json = "compare.json";
    files.heat.threads = shared.threads;
    writeComparisonFiles(renderComparisonFiles(*reference, test.frame, r, copt, files));
    out.timings.writeSeconds = secondsSince(written);
    out.timings.totalSeconds = secondsSince(start);
    return out;
}

}  // namespace

const char* toString(CaseStatus s) {
    return s == CaseStatus::Pass ? "pass" : s == CaseStatus::Fail ? "fail" : "error";
}

int shardOf(const std::string& name, int count) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bits
    for (unsigned char ch : name) h = (h ^ ch) * 1099511628211ull;
    return int(h % std::uint64_t(std::max(1, count))) + 1;
}

std::vector<SuiteCase> selectCases(const Manifest& manifest, const SuiteOptions& options,
                                   std::size_t* filtered) {
    if (options.shardCount < 1 || options.shardIndex < 1 || options.shardIndex > options.shardCount)
        throw Error(ExitCode::Usage, "--shard " + std::to_string(options.shardIndex) + "/" +
                                         std::to_string(options.shardCount) +
                                         ": expected I/N with 1 <= I <= N");
    std::regex filter;
    try {
        filter = std::regex(options.filter.empty() ? ".*" : options.filter);
    } catch (const std::regex_error& e) {
        throw Error(ExitCode::Usage,
                    "--filter \"" + options.filter + "\": not a regular expression: " + e.what());
    }
    std::vector<SuiteCase> out;
    std::size_t left = 0;
    for (const SuiteCase& c : manifest.cases) {
        if (shardOf(c.name, options.shardCount) != options.shardIndex) continue;
        if (!std::regex_search(c.name, filter)) {
            ++left;
            continue;
        }
        out.push_back(c);
    }
    if (filtered) *filtered = left;
    return out;
}

SuiteResult runSuite(const Manifest& manifest, const SuiteOptions& options) {
    const Clock::time_point start = Clock::now();
    SuiteResult result;
    result.startedAt = unixSeconds();
    result.manifest = manifest.file;
    result.description = manifest.description;
    result.fingerprint = manifest.fingerprint;
    result.dir = options.dir;
    result.shardIndex = options.shardIndex;
    result.shardCount = options.shardCount;
    result.manifestCases = manifest.cases.size();
    result.filter = options.filter;
    const std::vector<SuiteCase> cases = selectCases(manifest, options, &result.filtered);
    std::error_code ec;
    fs::create_directories(options.dir, ec);
    if (ec || !fs::is_directory(options.dir))
        throw Error(ExitCode::BadInput,
                    "suite: cannot create the output folder " + options.dir + ": " + ec.message());
    if (options.started) {
        result.finished = false;
        options.started(result);
        result.finished = true;
    }

    // The thread budget: jobs x threads <= cores.
    const int cores = options.threads > 0 ? options.threads
                                          : int(std::max(1u, std::thread::hardware_concurrency()));
    result.jobs = std::max(1, std::min(options.jobs, int(std::max<std::size_t>(1, cases.size()))));
    result.threadsPerJob = std::max(1, cores / result.jobs);
    Shared shared{options, result.threadsPerJob};

    // Every scene first: a scene that does not load is bad input for the
    // whole suite (exit 4), found before any case runs.
    std::set<std::string> loaded;
    for (const SuiteCase& c : cases) {
        double seconds = 0;
        shared.scenes.get(
            c.sceneFile, [&] { return loadScene(c.sceneFile, withEnvironmentLimits()); }, seconds);
        result.sceneSeconds += seconds;
        loaded.insert(c.sceneFile);
    }
    result.scenes = loaded.size();

    result.cases.resize(cases.size());
    std::atomic<std::size_t> next{0};
    std::size_t done = 0;
    std::mutex progressMutex;
    auto worker = [&] {
        for (std::size_t i = next++; i < cases.size(); i = next++) {
            const Clock::time_point t = Clock::now();
            CaseResult r;
            try {
                r = runCase(cases[i], shared);
            } catch (const Error& e) {
                r.spec = cases[i];
                r.status = CaseStatus::Error;
                r.errorCode = int(e.code());
                r.message = e.what();
                r.timings.totalSeconds = secondsSince(t);
            } catch (const std::exception& e) {
                r.spec = cases[i];
                r.status = CaseStatus::Error;
                r.errorCode = int(ExitCode::RenderFailure);
                r.message = std::string("internal error: ") + e.what();
                r.timings.totalSeconds = secondsSince(t);
            }
            result.cases[i] = std::move(r);
            std::lock_guard<std::mutex> lock(progressMutex);
            ++done;
            if (options.progress) options.progress(done, cases.size());
        }
    };
    std::vector<std::thread> workers;
    for (int j = 1; j < result.jobs; ++j) workers.emplace_back(worker);
    worker();
    for (std::thread& w : workers) w.join();
    result.wallSeconds = secondsSince(start);
    result.endedAt = result.startedAt + result.wallSeconds;
    result.cpuSeconds = processCpuSeconds();
    return result;
}

void shareLlvmpipeThreads(const SuiteOptions& o) {
    const int cores =
        o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    const std::string perJob = std::to_string(std::max(1, cores / std::max(1, o.jobs)));
    setenv("LP_NUM_THREADS", perJob.c_str(), 0);
}

int suiteExitCode(const SuiteResult& result) {
    bool render = false, bad = false, fail = false;
    for (const CaseResult& c : result.cases) {
        render |= c.status == CaseStatus::Error && c.errorCode == int(ExitCode::RenderFailure);
        bad |= c.status == CaseStatus::Error && c.errorCode != int(ExitCode::RenderFailure);
        fail |= c.status == CaseStatus::Fail;
    }
    fail |= !result.finished || !result.missingShards.empty();
    return render ? int(ExitCode::RenderFailure)
           : bad  ? int(ExitCode::BadInput)
           : fail ? int(ExitCode::Fail)
                  : 0;
}

SuiteResult mergeSuites(const std::vector<SuiteResult>& shards) {
    if (shards.empty()) throw Error(ExitCode::Usage, "suite merge: no shard folders");
    // The first shard that recorded its manifest (an unstarted folder did not).
    const SuiteResult* first = &shards.front();
    for (const SuiteResult& s : shards)
        if (s.shardIndex > 0) {
            first = &s;
            break;
        }
    SuiteResult m = *first;
    m.cases.clear();
    m.shards.clear();
    m.finished = true;
    m.wallSeconds = m.cpuSeconds = 0;
    m.startedAt = m.endedAt = 0;
    m.filtered = 0;
    m.scenes = 0;
    m.sceneSeconds = 0;
    m.shardIndex = 0;
    const auto shardName = [](const SuiteResult& s) {
        return std::to_string(s.shardIndex) + "/" + std::to_string(s.shardCount);
    };
    std::map<int, std::string> byShard;       // shard index -> its folder
    std::map<std::string, std::string> seen;  // case -> the folder it came from
    std::map<int, std::string> unfinished;    // shard index -> what was found
    for (const SuiteResult& s : shards) {
        m.shards.push_back(s.dir);
        if (s.shardIndex == 0) {  // no record at all: which shard it was is unknown
            m.missingNotes.push_back(s.dir +
                                     ": no suite.json (no such folder, or its shard "
                                     "never started or was killed before it began)");
            continue;
        }
        if (s.fingerprint != m.fingerprint)
            throw Error(ExitCode::BadInput, "suite merge: " + s.dir + " ran another manifest (" +
                                                s.manifest + ") than " + first->dir + " (" +
                                                m.manifest + ") or another version of it");
        if (s.filter != m.filter)
            throw Error(ExitCode::BadInput, "suite merge: " + s.dir + " ran --filter \"" +
                                                s.filter + "\", " + first->dir + " --filter \"" +
                                                m.filter + "\": not shards of one run");
        if (s.shardCount != m.shardCount)
            throw Error(ExitCode::BadInput,
                        "suite merge: " + s.dir + " is shard " + shardName(s) + ", " + first->dir +
                            " shard " + shardName(*first) +
                            ": shards of different counts overlap (rerun a shard with --shard "
                            "I/" +
                            std::to_string(m.shardCount) + ")");
        if (const auto [it, fresh] = byShard.emplace(s.shardIndex, s.dir); !fresh)
            throw Error(ExitCode::BadInput, "suite merge: shard " + shardName(s) + " is in both " +
                                                it->second + " and " + s.dir);
        if (!s.finished) {
            unfinished[s.shardIndex] = s.dir;
            continue;
        }
        m.startedAt = m.startedAt == 0 ? s.startedAt : std::min(m.startedAt, s.startedAt);
        m.endedAt = std::max(m.endedAt, s.endedAt);
        m.cpuSeconds += s.cpuSeconds;
        m.filtered += s.filtered;
        m.scenes += s.scenes;  // loaded once per shard
        m.sceneSeconds += s.sceneSeconds;
        m.mergedShards.push_back(s.shardIndex);
        for (CaseResult c : s.cases) {
            if (const auto [it, fresh] = seen.emplace(c.spec.name, s.dir); !fresh)
                throw Error(ExitCode::BadInput, "suite merge: case \"" + c.spec.name +
                                                    "\" is in both " + it->second + " and " +
                                                    s.dir);
            for (std::string* f : {&c.test, &c.reference, &c.heatmap, &c.json})
                if (!f->empty()) *f = (fs::path(s.dir) / *f).string();
            m.cases.push_back(std::move(c));
        }
    }
    for (int i = 1; i <= m.shardCount; ++i) {
        if (std::find(m.mergedShards.begin(), m.mergedShards.end(), i) != m.mergedShards.end())
            continue;
        m.missingShards.push_back(i);
        const std::string name = "shard " + std::to_string(i) + "/" + std::to_string(m.shardCount);
        const auto u = unfinished.find(i);
        m.missingNotes.push_back(u == unfinished.end()
                                     ? name + ": not among the folders merged"
                                     : name + ": " + u->second +
                                           " started but did not finish (killed, failed or still "
                                           "running): rerun it with --shard " +
                                           std::to_string(i) + "/" + std::to_string(m.shardCount));
    }
    if (byShard.empty())
        throw Error(ExitCode::BadInput, "suite merge: no folder holds a shard's suite.json (" +
                                            m.missingNotes.front() + ")");
    std::sort(m.mergedShards.begin(), m.mergedShards.end());
    m.wallSeconds = m.endedAt > m.startedAt ? m.endedAt - m.startedAt : 0;
    std::sort(m.cases.begin(), m.cases.end(), [](const CaseResult& a, const CaseResult& b) {
        if (a.spec.order != b.spec.order) return a.spec.order < b.spec.order;
        return a.spec.line != b.spec.line ? a.spec.line < b.spec.line : a.spec.name < b.spec.name;
    });
    return m;
}

}  // namespace shadediff::pipeline
