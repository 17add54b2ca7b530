#include "report/animate_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <kainjow/mustache.hpp>

#include "report/appendf.h"
#include "report/page.h"
#include "report/run_report.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff {
namespace report {
namespace {

namespace fs = std::filesystem;
using kainjow::mustache::data;
using pipeline::AnimationSpec;
using pipeline::FrameFigures;

std::string motion(const AnimationSpec& s) {
    std::string m;
    if (s.orbit == pipeline::Orbit::Light)
        m = "light " + std::to_string(s.light) + " turned 360 degrees about the scene's centre";
    else if (s.orbit == pipeline::Orbit::Camera)
        m = "the camera turned 360 degrees about its target";
    for (const std::string& r : s.ramps) m += (m.empty() ? "ramped: " : "; ramped: ") + r;
    return m.empty() ? "nothing moves" : m;
}

// The mode's colour in the plot, so that its RMSE and max lines match.
std::string modeColour(Shading m) {
    switch (m) {
        case Shading::Flat:
            return "#1f77b4";
        case Shading::Gouraud:
            return "#d62728";
        case Shading::Phong:
            return "#2ca02c";
        case Shading::Exact:
            break;
    }
    return "#7f7f7f";
}

double xOf(const AnimationSpec& s, int frame) {
    return s.orbit == pipeline::Orbit::None ? double(frame) : 360.0 * frame / s.frames;
}

std::string figure(const std::optional<double>& v) { return v ? formatNumber(*v) : "no pixels"; }

}  // namespace

GatheredAnimation gatherAnimation(const std::vector<std::string>& dirs) {
    if (dirs.empty()) throw Error(ExitCode::Usage, "animate encode: no folder given");
    GatheredAnimation g;
    std::vector<AnimationSpec> specs;
    for (const std::string& dir : dirs) {
        const std::string json = (fs::path(dir) / "animation.json").string();
        if (!fileExists(json))
            throw Error(ExitCode::BadInput, "animate encode: " + dir +
                                                " holds no animation.json (not an animate folder)");
        specs.push_back(pipeline::readAnimationSpec(json));
        if (!pipeline::sameAnimation(specs.front(), specs.back()))
            throw Error(ExitCode::BadInput, "animate encode: " + dirs.front() + " and " + dir +
                                                " hold different animations (their animation.json "
                                                "differ)");
    }
    g.spec = specs.front();
    g.dirs = dirs;
    std::vector<int> missing;
    for (int k = 0; k < g.spec.frames; ++k) {
        std::string found;
        for (const std::string& dir : dirs) {
            const std::string stem = (fs::path(dir) / "frames" / pipeline::frameStem(k)).string();
            if (fileExists(stem + ".csv") && fileExists(stem + ".png")) {
                found = stem;
                break;
            }
        }
        if (found.empty()) {
            missing.push_back(k);
            continue;
        }
        g.pictures.push_back(found + ".png");
        const std::vector<FrameFigures> rows =
            pipeline::parseFiguresRows(readTextFile(found + ".csv"), found + ".csv");
        for (const FrameFigures& f : rows)
            if (f.frame != k)
                throw Error(ExitCode::BadInput, found + ".csv: holds frame " +
                                                    std::to_string(f.frame) + ", not frame " +
                                                    std::to_string(k));
        g.figures.insert(g.figures.end(), rows.begin(), rows.end());
    }
    if (!missing.empty()) {
        std::string list, where;
        for (std::size_t i = 0; i < missing.size() && i < 20; ++i)
            list += (i ? ", " : "") + std::to_string(missing[i]);
        if (missing.size() > 20) list += ", ...";
        for (const std::string& d : dirs) where += (where.empty() ? "" : ", ") + d;
        throw Error(ExitCode::BadInput, "animate encode: " + std::to_string(missing.size()) +
                                            " of " + std::to_string(g.spec.frames) +
                                            " frames missing: " + list + " (looked in " + where +
                                            ")");
    }
    return g;
}

plot::Plot animationPlot(const GatheredAnimation& a) {
    const AnimationSpec& s = a.spec;
    plot::Plot p;
    p.title = s.sceneName + ": interior shading error against the " +
              (s.orbit == pipeline::Orbit::None ? "frame" : std::string("orbit"));
    p.xLabel = s.orbit == pipeline::Orbit::None
                   ? "frame"
                   : (s.orbit == pipeline::Orbit::Light ? "light " + std::to_string(s.light)
                                                        : std::string("camera")) +
                         " turned (degrees)";
    p.yLabel = "shading error against the exact reference, interior (linear)";
    p.logX = p.logY = false;
    for (Shading m : s.modes) {
        plot::Series rmse, max;
        rmse.name = std::string(toString(m)) + ": interior RMSE";
        max.name = std::string(toString(m)) + ": interior max";
        rmse.connect = max.connect = true;
        rmse.markers = max.markers = s.frames <= 24;
        max.dashed = true;
        rmse.color = max.color = modeColour(m);
        for (const FrameFigures& f : a.figures) {
            if (f.mode != m) continue;
            if (f.interiorRmse) rmse.points.push_back({xOf(s, f.frame), *f.interiorRmse, ""});
            if (f.interiorMax) max.points.push_back({xOf(s, f.frame), *f.interiorMax, ""});
        }
        p.series.push_back(std::move(rmse));
        p.series.push_back(std::move(max));
    }
    p.notes.push_back(motion(s));
    return p;
}

VideoOptions videoOptionsFor(const GatheredAnimation& g, std::optional<VideoFormat> format,
                             std::optional<int> fps) {
    VideoOptions video;
    video.fps = fps.value_or(g.spec.fps);
    if (format)
        video.format = *format;
    else if (const auto f = parseEnum(g.spec.video, kVideoFormats))
        video.format = *f;
    return video;
}

std::string animationText(const GatheredAnimation& g, const VideoOptions& video,
                          const AnimationFiles& files) {
    std::string text;
    appendf(text, "video: %s (%d frames at %d fps)\n", fs::absolute(files.video).c_str(),
            g.spec.frames, video.fps);
    appendf(text, "figures: %s\n", fs::absolute(files.csv).c_str());
    appendf(text, "report: %s\n", fs::absolute(files.page).c_str());
    return text;
}

std::string animateFramesText(const pipeline::AnimateOptions& o) {
    const std::size_t mine = pipeline::shardFrames(o.frames, o.shardIndex, o.shardCount).size();
    std::string text;
    appendf(text, "frames: %zu of %d in %s (shard %d/%d)\n", mine, o.frames,
            fs::absolute(fs::path(o.dir) / "frames").c_str(), o.shardIndex, o.shardCount);
    if (o.shardCount > 1)
        appendf(text, "once every shard is done: shadediff animate encode %s\n", o.dir.c_str());
    return text;
}

AnimationFiles writeAnimation(const GatheredAnimation& a, const std::string& dir,
                              const VideoOptions& video, const std::string& commandLine,
                              const std::function<void(double)>& progress) {
    const AnimationSpec& s = a.spec;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw Error(ExitCode::BadInput,
                    "animate encode: cannot create the output folder " + dir + ": " + ec.message());
    AnimationFiles files;
    files.csv = dir + "/figures.csv";
    files.plot = dir + "/figures.svg";
    files.video = dir + "/animation." + toString(video.format);
    files.page = dir + "/index.html";

    std::unique_ptr<VideoWriter> writer;
    for (std::size_t i = 0; i < a.pictures.size(); ++i) {
        const compare::RgbImage picture = readPng(a.pictures[i]);
        if (!writer)
            writer =
                std::make_unique<VideoWriter>(files.video, picture.width, picture.height, video);
        writer->add(picture);
        if (progress) progress(double(i + 1) / double(a.pictures.size()));
    }
    writer->finish();
    writeFileAtomically(
        files.csv, std::string(pipeline::kFiguresHeader) + "\n" + pipeline::figuresRows(a.figures));
    plot::writePlot(animationPlot(a), dir + "/figures");

    data view;
    data scene;
    scene.set("name", s.sceneName);
    scene.set("file", s.sceneFile);
    view.set("scene", scene);
    view.set("frames", std::to_string(s.frames));
    view.set("width", std::to_string(s.width));
    view.set("height", std::to_string(s.height));
    view.set("fps", std::to_string(video.fps));
    view.set("motion", motion(s));
    view.set("heatmapScale", formatNumber(s.heatmapScale));
    view.set("command", commandLine);
    view.set("video", fs::path(files.video).filename().string());
    view.set("isGif", video.format == VideoFormat::Gif);
    view.set("codec", video.format == VideoFormat::Mp4    ? "H.264 in MP4"
                      : video.format == VideoFormat::Webm ? "VP9 in WebM"
                                                          : "GIF");
    view.set("flip", s.flip);
    std::string frameDirs;
    for (const std::string& d : a.dirs)
        frameDirs += (frameDirs.empty() ? "" : ", ") +
                     (fs::relative(fs::absolute(d) / "frames", fs::absolute(dir))).generic_string();
    view.set("frameDirs", frameDirs);
    data modes = data::type::list;
    for (Shading m : s.modes) {
        std::optional<double> worst, meanRmse, meanAll, meanFlip, lo, hi;
        int worstFrame = -1, nRmse = 0, nAll = 0, nFlip = 0;
        double sumRmse = 0, sumAll = 0, sumFlip = 0;
        for (const FrameFigures& f : a.figures) {
            if (f.mode != m) continue;
            if (f.interiorMax && (!worst || *f.interiorMax > *worst))
                worst = f.interiorMax, worstFrame = f.frame;
            if (f.interiorRmse) {
                sumRmse += *f.interiorRmse, ++nRmse;
                lo = std::min(lo.value_or(INFINITY), *f.interiorRmse);
                hi = std::max(hi.value_or(-INFINITY), *f.interiorRmse);
            }
            if (f.rmse) sumAll += *f.rmse, ++nAll;
            if (f.flipMean) sumFlip += *f.flipMean, ++nFlip;
        }
        if (nRmse) meanRmse = sumRmse / nRmse;
        if (nAll) meanAll = sumAll / nAll;
        if (nFlip) meanFlip = sumFlip / nFlip;
        data row;
        row.set("mode", toString(m));
        row.set("maxInterior", figure(worst));
        row.set("maxFrame", worstFrame >= 0 ? std::to_string(worstFrame) : "");
        row.set("meanInteriorRmse", figure(meanRmse));
        row.set("rangeInteriorRmse",
                lo ? formatNumber(*lo) + " to " + formatNumber(*hi) : "no pixels");
        row.set("meanRmse", figure(meanAll));
        row.set("meanFlip", figure(meanFlip));
        modes.push_back(row);
    }
    view.set("modes", modes);
    writeFileAtomically(files.page,
                        renderPage("animate.html.mustache", view, "animate: page template"));
    return files;
}

}  // namespace report
}  // namespace shadediff
