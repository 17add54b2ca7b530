// shadediff::report — an animation's frames (pipeline/animate.h, from one
// folder or several shards' folders) assembled into what people watch and
// read: figures.csv, the plot of the shading error against the frame
// (figures.svg and .png), the video (animation.mp4, .webm or .gif) and
// index.html showing both.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/animate.h"
#include "report/plot.h"
#include "report/video.h"

namespace shadediff::report {

struct GatheredAnimation {
    pipeline::AnimationSpec spec;
    std::vector<std::string> dirs;                // the folders, as given
    std::vector<std::string> pictures;            // per frame: its PNG (in one of the folders)
    std::vector<pipeline::FrameFigures> figures;  // frame by frame, each frame's modes in order
};

// Finds every frame of the animation in `dirs` (DIR/animation.json, and
// DIR/frames/frame-K.png with its .csv; a frame may be in any folder). Throws
// Error(BadInput) when a folder holds no animation.json, when two folders
// hold different animations, or when frames are missing ("animate encode:
// 3 of 72 frames missing: 5, 9, 13 (looked in DIR, ...)").
GatheredAnimation gatherAnimation(const std::vector<std::string>& dirs);

struct AnimationFiles {
    std::string csv, plot, video, page;  // paths written
};

// Writes figures.csv, figures.svg, figures.png, animation.EXT and
// index.html into `dir` (created); the pictures are read with readPng.
// `progress` gets the fraction of frames encoded. Throws as VideoWriter and
// writeOutput do.
AnimationFiles writeAnimation(const GatheredAnimation& animation, const std::string& dir,
                              const VideoOptions& video, const std::string& commandLine,
                              const std::function<void(double)>& progress = {});

// The video of `animation`: `format` and `fps` where given, else as
// animate was told (its spec).
VideoOptions videoOptionsFor(const GatheredAnimation& animation, std::optional<VideoFormat> format,
                             std::optional<int> fps);

// What animate prints once the files are written: the video (frames, fps),
// figures.csv and the page, each by its absolute path.
std::string animationText(const GatheredAnimation& animation, const VideoOptions& video,
                          const AnimationFiles& files);

// What animate prints once its frames are rendered: how many of the
// sequence's in which folder, and, for one shard of several, what to run
// once every shard is done.
std::string animateFramesText(const pipeline::AnimateOptions& o);

// The plot writeAnimation draws: per mode the interior shading error's RMSE
// (solid) and max (dashed) against the frame (degrees turned, for an orbit).
plot::Plot animationPlot(const GatheredAnimation& animation);

}  // namespace shadediff::report
