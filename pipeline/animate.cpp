#include "pipeline/animate.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "compare/flip.h"
#include "compare/images.h"
#include "pipeline/run.h"
#include "src/load/scene_loader.h"
#include "src/scene/frame_info.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;

// Most frames an animation may have: frameStem's four digits.
constexpr int kMaxFrames = 10000;

std::string number(double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.9g", v);
    return s;
}

std::string field(const std::optional<double>& v) { return v ? number(*v) : std::string(); }

std::string shortNumber(const std::optional<double>& v) {
    if (!v) return "no pixels";
    char s[32];
    std::snprintf(s, sizeof s, "%.4g", *v);
    return s;
}

// A whole number or a decimal, all of `s`; nullopt otherwise.
std::optional<double> parseNumber(const std::string& s) {
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(s, &used);
    } catch (const std::exception&) {
        return std::nullopt;
    }
    if (used != s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::size_t materialIndex(const Scene& scene, const std::string& name) {
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
        if (scene.materials[i].name == name) return i;
    return scene.materials.size();
}

// `p` turned by `radians` about the line through `centre` along unit `axis`.
glm::vec3 turned(const glm::vec3& p, const glm::vec3& centre, const glm::vec3& axis,
                 double radians) {
    const glm::dmat4 m = glm::rotate(glm::dmat4(1.0), radians, glm::dvec3(axis));
    return glm::vec3(glm::dvec3(centre) + glm::dvec3(m * glm::dvec4(glm::dvec3(p - centre), 0.0)));
}

glm::vec3 orbitCentre(const Scene& base, Orbit orbit) {
    if (orbit == Orbit::Camera) return base.camera.target;
    const Bounds b = bounds(base);
    return b.empty() ? glm::vec3(0.0f) : 0.5f * (b.min + b.max);
}

double orbitDegrees(int frame, int frames) { return 360.0 * frame / frames; }

void checkOptions(const Scene& scene, const AnimateOptions& o) {
    if (o.frames < 1 || o.frames > kMaxFrames)
        throw Error(ExitCode::Usage, "animate: --frames " + std::to_string(o.frames) +
                                         ": expected 1 to " + std::to_string(kMaxFrames));
    if (o.shardCount < 1 || o.shardIndex < 1 || o.shardIndex > o.shardCount)
        throw Error(ExitCode::Usage, "animate: shard " + std::to_string(o.shardIndex) + "/" +
                                         std::to_string(o.shardCount) +
                                         ": expected I/N with 1 <= I <= N");
    if (o.modes.empty()) throw Error(ExitCode::Usage, "animate: --modes names no mode");
    for (Shading m : o.modes)
        if (m == Shading::Exact)
            throw Error(ExitCode::Usage,
                        "animate: --modes: \"exact\" is the reference, not a raster mode");
    if (o.orbit == Orbit::Light && (o.light < 0 || std::size_t(o.light) >= scene.lights.size()))
        throw Error(
            ExitCode::Usage,
            "animate: --light " + std::to_string(o.light) + ": the scene has " +
                std::to_string(scene.lights.size()) + " light(s)" +
                (scene.lights.empty() ? "" : ", 0 to " + std::to_string(scene.lights.size() - 1)));
    if (!(o.heatmapScale > 0) || !std::isfinite(o.heatmapScale))
        throw Error(ExitCode::Usage, "animate: --heatmap-scale must be a number > 0");
}

// What the frame picture says of frame k besides the figures.
std::vector<std::string> frameCaption(const Scene& scene, const AnimateOptions& o, int frame) {
    std::vector<std::string> lines = {scene.name + ": frame " + std::to_string(frame) + " of " +
                                      std::to_string(o.frames)};
    char s[96];
    if (o.orbit != Orbit::None) {
        const std::string what =
            o.orbit == Orbit::Camera ? "camera" : "light " + std::to_string(o.light);
        std::snprintf(s, sizeof s, "%s turned %.1f°", what.c_str(), orbitDegrees(frame, o.frames));
        lines.push_back(s);
    }
    for (const Ramp& r : o.ramps) {
        const std::string name = r.text.substr(0, r.text.find('='));
        std::snprintf(s, sizeof s, "%s = %.4g", name.c_str(), r.at(frame, o.frames));
        lines.push_back(s);
    }
    return lines;
}

struct RenderedFrame {
    Frame reference;
    RenderJob referenceJob;
    std::vector<RenderOutput> rasters;
    std::vector<RenderJob> rasterJobs;
};

RenderedFrame renderAll(const Scene& s, const AnimateOptions& o) {
    RenderedFrame f;
    RenderJob base;
    base.render = s.render;
    base.width = o.width > 0 ? o.width : s.image.width;
    base.height = o.height > 0 ? o.height : s.image.height;
    base.threads = o.threads;
    base.backend = o.backend;
    for (Shading m : o.modes) {
        RenderJob job = base;
        job.renderer = Renderer::Raster;
        job.render.shading = m;
        f.rasters.push_back(renderFrame(s, job));
        f.rasterJobs.push_back(job);
    }
    // The reference at the GL's own sample positions (shading error).
    f.referenceJob = base;
    f.referenceJob.renderer = Renderer::Raytrace;
    f.referenceJob.render.shading = Shading::Exact;
    f.referenceJob.samplePositions = f.rasters[0].samplePositions;
    f.reference = renderFrame(s, f.referenceJob).frame;
    return f;
}

}  // namespace

const char* toString(Orbit o) {
    switch (o) {
        case Orbit::Light:
            return "light";
        case Orbit::Camera:
            return "camera";
        case Orbit::None:
            break;
    }
    return "none";
}

double Ramp::at(int frame, int frames) const {
    return frames > 1 ? from + (to - from) * double(frame) / double(frames - 1) : from;
}

Ramp parseRamp(const std::string& text, const Scene& scene) {
    auto bad = [&](const std::string& why) {
        return Error(ExitCode::Usage, "--ramp \"" + text + "\": " + why);
    };
    const std::size_t eq = text.find('=');
    const std::size_t colon = text.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos)
        throw bad("expected PARAM=FROM:TO, e.g. tessellation=1:8");
    Ramp r;
    r.text = text;
    const std::string param = text.substr(0, eq);
    const std::optional<double> from = parseNumber(text.substr(eq + 1, colon - eq - 1));
    const std::optional<double> to = parseNumber(text.substr(colon + 1));
    if (!from || !to) throw bad("FROM and TO must be finite numbers");
    r.from = *from;
    r.to = *to;
    double lo = 0, hi = INFINITY;
    bool openLow = false;
    if (param == "tessellation") {
        r.param = Ramp::Param::Tessellation;
        openLow = true;
    } else if (param.rfind("material.", 0) == 0) {
        const std::size_t dot = param.rfind('.');
        const std::string what = param.substr(dot + 1);
        r.material = param.substr(9, dot > 9 ? dot - 9 : 0);
        if (what == "ns")
            r.param = Ramp::Param::MaterialNs;
        else if (what == "roughness")
            r.param = Ramp::Param::MaterialRoughness, hi = 1;
        else
            throw bad("a material's parameter is ns or roughness, not \"" + what + "\"");
        if (materialIndex(scene, r.material) == scene.materials.size()) {
            std::string known;
            for (const Material& m : scene.materials)
                known += (known.empty() ? "\"" : ", \"") + m.name + "\"";
            throw bad("unknown material \"" + r.material + "\" (known: " + known + ")");
        }
    } else if (param.rfind("light.", 0) == 0 && param.size() > 16 &&
               param.substr(param.size() - 10) == ".intensity") {
        r.param = Ramp::Param::LightIntensity;
        const std::optional<double> index = parseNumber(param.substr(6, param.size() - 16));
        if (!index || *index < 0 || *index != std::floor(*index) ||
            *index >= double(scene.lights.size()))
            throw bad("light \"" + param.substr(6, param.size() - 16) + "\": the scene has " +
                      std::to_string(scene.lights.size()) + " light(s), numbered from 0");
        r.light = int(*index);
    } else {
        throw bad("unknown parameter \"" + param +
                  "\" (known: tessellation, material.NAME.ns, material.NAME.roughness, "
                  "light.I.intensity)");
    }
    for (double v : {r.from, r.to})
        if (v < lo || (openLow && v <= lo) || v > hi)
            throw bad(number(v) + " is out of range for " + param + " (" +
                      (openLow ? "> " : ">= ") + number(lo) +
                      (std::isfinite(hi) ? ", <= " + number(hi) : std::string()) + ")");
    return r;
}

std::vector<int> shardFrames(int frames, int index, int count) {
    std::vector<int> out;
    for (int k = index - 1; k < frames; k += count) out.push_back(k);
    return out;
}

std::string frameStem(int frame) {
    char s[32];
    std::snprintf(s, sizeof s, "frame-%04d", frame);
    return s;
}

Scene sceneAtFrame(const Scene& base, const AnimateOptions& o, int frame,
                   const std::function<Scene(double)>& load) {
    Scene s = base;
    for (const Ramp& r : o.ramps)
        if (r.param == Ramp::Param::Tessellation) s = load(r.at(frame, o.frames));
    for (const Ramp& r : o.ramps) {
        const float v = float(r.at(frame, o.frames));
        switch (r.param) {
            case Ramp::Param::Tessellation:
                break;
            case Ramp::Param::MaterialNs:
                s.materials[materialIndex(s, r.material)].ns = v;
                break;
            case Ramp::Param::MaterialRoughness:
                s.materials[materialIndex(s, r.material)].roughness = v;
                break;
            case Ramp::Param::LightIntensity:
                s.lights[std::size_t(r.light)].diffuse =
                    base.lights[std::size_t(r.light)].diffuse * v;
                s.lights[std::size_t(r.light)].specular =
                    base.lights[std::size_t(r.light)].specular * v;
                break;
        }
    }
    if (o.orbit == Orbit::None) return s;
    const glm::vec3 axis = glm::normalize(base.camera.up);
    const glm::vec3 centre = orbitCentre(base, o.orbit);
    const double radians = orbitDegrees(frame, o.frames) * std::numbers::pi / 180.0;
    if (o.orbit == Orbit::Camera) {
        s.camera.position = turned(base.camera.position, centre, axis, radians);
        return s;
    }
    if (o.light < 0 || std::size_t(o.light) >= s.lights.size())
        throw Error(ExitCode::Usage,
                    "animate: --light " + std::to_string(o.light) + " is not a light of the scene");
    Light& l = s.lights[std::size_t(o.light)];
    const Light& l0 = base.lights[std::size_t(o.light)];
    l.position = turned(l0.position, centre, axis, radians);
    l.direction = glm::normalize(turned(l0.direction, glm::vec3(0.0f), axis, radians));
    return s;
}

std::string figuresRows(const std::vector<FrameFigures>& figures) {
    std::string out;
    for (const FrameFigures& f : figures)
        out += std::to_string(f.frame) + "," + toString(f.mode) + "," + field(f.interiorMax) + "," +
               field(f.interiorRmse) + "," + field(f.rmse) + "," + field(f.flipMean) + "\n";
    return out;
}

std::vector<FrameFigures> parseFiguresRows(const std::string& text, const std::string& file) {
    std::vector<FrameFigures> out;
    std::size_t start = 0;
    for (int line = 1; start < text.size(); ++line) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string row = text.substr(start, end - start);
        start = end + 1;
        if (row.empty() || (line == 1 && row == kFiguresHeader)) continue;
        std::vector<std::string> cells(1);
        for (char c : row) {
            if (c == ',')
                cells.emplace_back();
            else
                cells.back().push_back(c);
        }
        auto bad = [&](const std::string& why) {
            return Error(ExitCode::BadInput, file + ":" + std::to_string(line) + ": " + why);
        };
        if (cells.size() != 6) throw bad("expected 6 fields (" + std::string(kFiguresHeader) + ")");
        FrameFigures f;
        const std::optional<double> frame = parseNumber(cells[0]);
        if (!frame || *frame < 0 || *frame >= kMaxFrames || *frame != std::floor(*frame))
            throw bad("frame \"" + cells[0] + "\" is not a frame number");
        f.frame = int(*frame);
        const std::optional<Shading> mode = parseEnum(cells[1], kShadings);
        if (!mode) throw bad("unknown mode \"" + cells[1] + "\"");
        f.mode = *mode;
        std::optional<double>* values[] = {&f.interiorMax, &f.interiorRmse, &f.rmse, &f.flipMean};
        for (int i = 0; i < 4; ++i) {
            if (cells[std::size_t(i) + 2].empty()) continue;
            *values[i] = parseNumber(cells[std::size_t(i) + 2]);
            if (!*values[i]) throw bad("\"" + cells[std::size_t(i) + 2] + "\" is not a number");
        }
        out.push_back(f);
    }
    return out;
}

std::string animationSpecJson(const AnimationSpec& s) {
    nlohmann::ordered_json j;
    j["schema"] = "shadediff-animation/1";
    j["scene"] = {{"name", s.sceneName},
                  {"file", s.sceneFile},
                  {"fingerprint", fingerprintText(s.fingerprint)}};
    j["frames"] = s.frames;
    j["width"] = s.width;
    j["height"] = s.height;
    j["orbit"] = toString(s.orbit);
    j["light"] = s.light;
    j["modes"] = nlohmann::json::array();
    for (Shading m : s.modes) j["modes"].push_back(toString(m));
    j["ramps"] = s.ramps;
    j["heatmap_scale"] = s.heatmapScale;
    j["flip"] = s.flip;
    j["exr"] = s.exr;
    j["fps"] = s.fps;
    j["video"] = s.video;
    return j.dump(2) + "\n";
}

AnimationSpec readAnimationSpec(const std::string& path) {
    AnimationSpec s;
    try {
        const nlohmann::json j = nlohmann::json::parse(readTextFile(path));
        if (j.at("schema") != "shadediff-animation/1")
            throw std::runtime_error("schema is not shadediff-animation/1");
        s.sceneName = j.at("scene").at("name");
        s.sceneFile = j.at("scene").at("file");
        s.fingerprint =
            std::stoull(j.at("scene").at("fingerprint").get<std::string>(), nullptr, 16);
        s.frames = j.at("frames");
        s.width = j.at("width");
        s.height = j.at("height");
        const std::optional<Orbit> orbit = parseEnum(j.at("orbit").get<std::string>(), kOrbits);
        if (!orbit) throw std::runtime_error("unknown orbit");
        s.orbit = *orbit;
        s.light = j.at("light");
        for (const auto& m : j.at("modes")) {
            const std::optional<Shading> mode = parseEnum(m.get<std::string>(), kShadings);
            if (!mode) throw std::runtime_error("unknown mode " + m.dump());
            s.modes.push_back(*mode);
        }
        s.ramps = j.at("ramps").get<std::vector<std::string>>();
        s.heatmapScale = j.at("heatmap_scale");
        s.flip = j.at("flip");
        s.exr = j.at("exr");
        s.fps = j.at("fps");
        s.video = j.at("video");
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(ExitCode::BadInput,
                    path + ": not an animation's animation.json (" + e.what() + ")");
    }
    if (s.frames < 1 || s.frames > kMaxFrames || s.modes.empty())
        throw Error(ExitCode::BadInput, path + ": not an animation's animation.json (frames " +
                                            std::to_string(s.frames) + ", " +
                                            std::to_string(s.modes.size()) + " modes)");
    return s;
}

bool sameAnimation(const AnimationSpec& a, const AnimationSpec& b) {
    return a.fingerprint == b.fingerprint && a.frames == b.frames && a.width == b.width &&
           a.height == b.height && a.orbit == b.orbit && a.light == b.light && a.modes == b.modes &&
           a.ramps == b.ramps && a.heatmapScale == b.heatmapScale && a.flip == b.flip &&
           a.exr == b.exr;
}

AnimateResult animate(const Scene& scene, const AnimateOptions& o) {
    checkOptions(scene, o);
    AnimateResult r;
    AnimationSpec& spec = r.spec;
    spec.sceneName = scene.name;
    spec.sceneFile = scene.file;
    spec.fingerprint = fingerprint(scene);
    spec.frames = o.frames;
    spec.width = o.width > 0 ? o.width : scene.image.width;
    spec.height = o.height > 0 ? o.height : scene.image.height;
    spec.orbit = o.orbit;
    spec.light = o.orbit == Orbit::Light ? o.light : 0;
    spec.modes = o.modes;
    for (const Ramp& ramp : o.ramps) spec.ramps.push_back(ramp.text);
    spec.heatmapScale = o.heatmapScale;
    spec.flip = o.flip;
    spec.exr = o.exr;
    spec.fps = o.fps;
    spec.video = o.video;

    const std::string frames = o.dir + "/frames";
    std::error_code ec;
    fs::create_directories(frames, ec);
    if (ec || !fs::is_directory(frames))
        throw Error(ExitCode::BadInput,
                    "animate: cannot create the output folder " + frames + ": " + ec.message());
    const std::string specFile = o.dir + "/animation.json";
    if (o.shardCount > 1 && fileExists(specFile) &&
        !sameAnimation(readAnimationSpec(specFile), spec))
        throw Error(ExitCode::BadInput,
                    "animate: " + o.dir + " holds frames of another animation (its " +
                        "animation.json differs), which this shard's would mix with: give "
                        "another -o, or remove the folder");
    writeFileAtomically(specFile, animationSpecJson(spec));

    auto load = [&](double tessellation) {
        LoadOptions lo;
        lo.tessellation = tessellation;
        Scene s = loadScene(scene.file, withEnvironmentLimits(lo));
        s.warnings.clear();
        return s;
    };
    compare::HeatmapOptions heat;
    heat.scale = o.heatmapScale;
    heat.threads = o.threads;
    r.rendered = shardFrames(o.frames, o.shardIndex, o.shardCount);
    int done = 0;
    for (int k : r.rendered) {
        const Scene s = sceneAtFrame(scene, o, k, load);
        const RenderedFrame f = renderAll(s, o);
        compare::CompareOptions copt = compareOptionsFor(s, 0.01, o.threads);
        copt.regions.silhouetteDepth = o.silhouetteDepth;

        std::vector<compare::Panel> top, bottom;
        top.push_back(
            {compare::frameToRgb(f.reference, o.threads), {"reference: exact, ray traced"}});
        bottom.push_back({{}, frameCaption(scene, o, k)});
        std::vector<FrameFigures> figures;
        for (std::size_t i = 0; i < o.modes.size(); ++i) {
            const Frame& raster = f.rasters[i].frame;
            const compare::CompareResult c = compare::compareFrames(f.reference, raster, copt);
            FrameFigures ff;
            ff.frame = k;
            ff.mode = o.modes[i];
            const compare::SetStats& in = c.regions[int(compare::Region::Interior)];
            if (c.hasIds && in.finite > 0) {
                ff.interiorMax = in.maxError;
                ff.interiorRmse = in.rmsError;
            }
            if (c.pixels > c.nonFinite.either) ff.rmse = c.rmsError;
            if (o.flip) {
                compare::FlipOptions fo;
                fo.hdr = true;  // the frames are linear float
                fo.threads = o.threads;
                ff.flipMean = compare::flipFrames(f.reference, raster, fo).stats.mean;
            }
            const std::string mode = toString(o.modes[i]);
            top.push_back({compare::frameToRgb(raster, o.threads), {mode + ", rasterized"}});
            std::vector<std::string> caption = {
                mode + " - reference: interior max " + shortNumber(ff.interiorMax),
                "interior RMSE " + shortNumber(ff.interiorRmse) + ", all pixels " +
                    shortNumber(ff.rmse)};
            bottom.push_back({compare::renderErrorMap(f.reference, raster, c, heat), caption});
            if (i == 0)
                bottom[0].image =
                    compare::renderScaleBar(c, heat, std::max(f.reference.width, 320));
            figures.push_back(ff);
        }
        std::vector<compare::Panel> panels = std::move(top);
        for (compare::Panel& p : bottom) panels.push_back(std::move(p));
        const compare::RgbImage picture = compare::renderPanelGrid(panels, int(o.modes.size()) + 1);

        const std::string stem = frames + "/" + frameStem(k);
        if (o.exr) {
            writeFrame(f.reference, stem + "-reference.exr",
                       describeFrame(s, f.referenceJob.render, "raytrace", f.reference));
            for (std::size_t i = 0; i < o.modes.size(); ++i)
                writeFrame(f.rasters[i].frame, stem + "-" + toString(o.modes[i]) + ".exr",
                           describeFrame(s, f.rasterJobs[i].render, "raster", f.rasters[i].frame));
        }
        compare::writeImage(picture, stem + ".png");
        // Last: a frame is complete once its CSV is there (animate encode).
        writeFileAtomically(stem + ".csv", figuresRows(figures));
        r.figures.insert(r.figures.end(), figures.begin(), figures.end());
        if (o.progress) o.progress(++done, int(r.rendered.size()));
    }
    return r;
}

}  // namespace shadediff::pipeline
