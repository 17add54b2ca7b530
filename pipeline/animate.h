// shadediff::pipeline — a sequence of frames for a slide or a video
// (`shadediff animate`): the camera or a light turned about the scene's up
// axis, and parameters ramped over the frames; each frame the exact
// reference, every raster mode and each mode's heatmap as one picture, and
// the mode's shading error. Frames are independent, so a shard renders every
// N-th one; report/animate_report.h gathers the frames into figures.csv, the
// plot, the video and the page. Plain data in and out; progress as a
// callback; nothing printed.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compare/regions.h"
#include "pipeline/render.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

// What turns over the frames: nothing, light AnimateOptions::light about the
// centre of the scene's bounds, or the camera about its target; each about
// the camera's up axis through that centre, keeping its distance from the
// axis and its height along it, from where it is, 360 degrees over the
// frames (frame k at 360 k / frames degrees, counter-clockwise seen from up).
enum class Orbit { None, Light, Camera };
const char* toString(Orbit o);  // "none", "light", "camera"
inline constexpr Orbit kOrbits[] = {Orbit::Light, Orbit::Camera, Orbit::None};

// A parameter ramped linearly over the frames: PARAM=FROM:TO, frame k of N
// at FROM + (TO - FROM) k / (N - 1) (FROM for one frame).
struct Ramp {
    enum class Param {
        Tessellation,       // "tessellation": the scene loaded at that tessellation knob
        MaterialNs,         // "material.NAME.ns": the specular exponent, >= 0
        MaterialRoughness,  // "material.NAME.roughness": Cook-Torrance/Oren-Nayar, in [0, 1]
        LightIntensity,     // "light.I.intensity": a factor on light I's Id and Is, >= 0
    };
    Param param = Param::Tessellation;
    std::string material;  // MaterialNs, MaterialRoughness: its name
    int light = 0;         // LightIntensity: index into Scene::lights
    double from = 0, to = 0;
    std::string text;  // as given, e.g. "material.porcelain.ns=8:128"
    double at(int frame, int frames) const;
};
// Parses PARAM=FROM:TO against `scene` (its materials and lights). Throws
// Error(Usage) naming --ramp and what is wrong (an unknown parameter,
// material or light, a value out of its range).
Ramp parseRamp(const std::string& text, const Scene& scene);

struct AnimateOptions {
    std::string dir = "out/animate";  // output folder (created); frames in DIR/frames
    int frames = 72;                  // >= 1
    Orbit orbit = Orbit::Light;
    int light = 0;  // the light Orbit::Light turns: index into Scene::lights
    std::vector<Shading> modes = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    std::vector<Ramp> ramps;
    // Render the frames k with k mod shardCount == shardIndex - 1 (1-based).
    int shardIndex = 1, shardCount = 1;
    int width = 0, height = 0;  // pixels of each render; 0 = the scene's
    bool exr = false;           // also each render as EXR (DIR/frames/frame-K-reference.exr, ...)
    bool flip = false;          // HDR-FLIP of each mode against the reference: flip_mean
    int fps = 24;               // recorded for `animate encode` (AnimationSpec)
    std::string video = "mp4";
    // The error at the top of every heatmap (linear units): one scale for
    // every frame, so that colours compare across frames and shards.
    double heatmapScale = 0.25;
    double silhouetteDepth = compare::kDefaultSilhouetteDepth;  // the interior's rule
    int threads = 0;                                            // 0 = all cores
    raster::Backend backend = raster::Backend::OSMesa;
    // Called after each frame with (frames this shard finished, its frames).
    std::function<void(int, int)> progress;
};

// One mode's shading error in one frame: the raster image against the exact
// reference at the GL's own sample positions (coverage and sampling cancel
// in the interior; the all-pixel RMSE keeps silhouettes). nullopt: no finite
// pixel in the set (never 0 for a figure over no pixels).
struct FrameFigures {
    int frame = 0;
    Shading mode = Shading::Phong;
    std::optional<double> interiorMax, interiorRmse;  // interior region, linear units
    std::optional<double> rmse;                       // every pixel, linear units
    std::optional<double> flipMean;                   // AnimateOptions::flip: HDR-FLIP mean
};

// What every shard of one animation writes alike (DIR/animation.json), and
// `animate encode` checks before it gathers frames from several folders.
struct AnimationSpec {
    std::string sceneName, sceneFile;
    std::uint64_t fingerprint = 0;  // of the scene as loaded (frame 0 before any change)
    int frames = 0;
    int width = 0, height = 0;  // pixels of each render (the frame pictures are larger)
    Orbit orbit = Orbit::None;
    int light = 0;
    std::vector<Shading> modes;
    std::vector<std::string> ramps;  // Ramp::text
    double heatmapScale = 0;
    bool flip = false, exr = false;
    // What `animate encode` makes unless told otherwise (not compared
    // between folders): frames per second and the video's format name.
    int fps = 24;
    std::string video = "mp4";
};

// Two folders hold one animation when everything but the shard, the fps
// and the video format agrees.
bool sameAnimation(const AnimationSpec& a, const AnimationSpec& b);

struct AnimateResult {
    AnimationSpec spec;
    std::vector<int> rendered;          // this shard's frames, ascending
    std::vector<FrameFigures> figures;  // per rendered frame and mode, in that order
};

// The frames shard `index` of `count` renders: k in [0, frames) with
// k mod count == index - 1.
std::vector<int> shardFrames(int frames, int index, int count);

// The scene of frame k: `base` (as loaded from base.file, whose tessellation
// a Tessellation ramp changes: `load` loads it at a knob), its ramps
// applied, then the orbit. Throws Error(Usage) for a light index out of range.
Scene sceneAtFrame(const Scene& base, const AnimateOptions& options, int frame,
                   const std::function<Scene(double)>& load);

// File names in DIR/frames: "frame-0007" for frame 7 of at most 10000.
std::string frameStem(int frame);

// Renders this shard's frames into options.dir/frames: per frame
// frameStem(k).png (the picture) and frameStem(k).csv (its figures.csv rows,
// no header), EXRs with options.exr; and options.dir/animation.json. Each
// file depends on the frame alone, never on the shard. Throws Error(Usage)
// for options out of range, Error(BadInput) when the folder cannot be made
// or, for a shard of several, when it already holds another animation
// (its frames would mix with this one's), Error(RenderFailure) when a
// renderer fails.
AnimateResult animate(const Scene& scene, const AnimateOptions& options);

// figures.csv's header, and the rows of one frame's figures (empty fields
// for nullopt; %.9g).
inline constexpr const char* kFiguresHeader =
    "frame,mode,interior_max,interior_rmse,rmse,flip_mean";
std::string figuresRows(const std::vector<FrameFigures>& figures);
// figuresRows' text back (a header line, if first, is skipped); `file`
// names it in errors: Error(BadInput) "FILE:LINE: what".
std::vector<FrameFigures> parseFiguresRows(const std::string& text, const std::string& file);

// AnimationSpec as animation.json, and back. readAnimationSpec throws
// Error(BadInput) "FILE: what" for a file that is not one.
std::string animationSpecJson(const AnimationSpec& spec);
AnimationSpec readAnimationSpec(const std::string& path);

}  // namespace shadediff::pipeline
