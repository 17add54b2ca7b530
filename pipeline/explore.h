// shadediff::pipeline — the live session behind `shadediff explore`: one
// scene, parameters a student changes (shading mode, reflection model,
// tessellation, a material's ns and roughness, a light's type and
// position), and after each change the raster image, the exact reference,
// the heatmap and the attribution map with their figures. Only what changed
// is rendered again: the reference (ray traced, exact surfaces, which no
// tessellation changes) only when the lights, materials or reflection
// model change; the rasterizer's program stays on the session's GL context
// from one change to the next. Not thread-safe: use a session from the
// thread that made it (the GL context is that thread's). Nothing printed,
// nothing written.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/render.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

// What a student can change. Fields are the scene's values at the start.
struct ExploreParams {
    Shading shading = Shading::Gouraud;  // flat, gouraud or phong (a raster mode)
    Reflection reflection = Reflection::BlinnPhong;
    double tessellation = 1.0;  // the knob of LoadOptions, in (0, kMaxExploreTessellation]
    struct MaterialEdit {
        float ns = 32.0f;        // >= 0, at most kMaxExploreNs
        float roughness = 0.3f;  // [0, 1]
    };
    std::map<std::string, MaterialEdit> materials;  // every material of the scene, by name
    struct LightEdit {
        LightType type = LightType::Point;
        glm::vec3 position{0.0f};  // world space (point and spot)
    };
    std::vector<LightEdit> lights;  // per light of the scene
};
inline constexpr double kMaxExploreTessellation = 16.0;
inline constexpr float kMaxExploreNs = 10000.0f;
// How far a light may be moved from the centre of the scene's bounds: this
// many times the bounds' diagonal (world units then).
inline constexpr float kMaxExploreLightReach = 20.0f;

// The shading error of the raster image against the exact reference at the
// same sample positions, over a set of pixels; max and rmse nullopt over no
// finite pixel.
struct ExploreFigures {
    std::optional<double> max, rmse;  // linear units
    std::uint64_t pixels = 0;         // in the set
};

struct ExploreResult {
    ExploreFigures interior, all;
    // PNG files (8-bit sRGB): the raster image, the reference, the heatmap
    // (with its scale bar) and the attribution map (with its legend).
    std::string raster, reference, heatmap, attribution;
    bool referenceRendered = false;  // false: the reference of an earlier change was kept
    struct Timings {
        double raster = 0, reference = 0, compare = 0, encode = 0, total = 0;  // milliseconds
    } timings;
};

class ExploreSession {
public:
    // `scene` as loaded at tessellation 1 (its file is reloaded at other
    // knobs); width x height pixels (0: the scene's). Throws as loadScene.
    ExploreSession(const Scene& scene, int width, int height, int threads = 0,
                   raster::Backend backend = raster::Backend::OSMesa);
    ~ExploreSession();
    ExploreSession(const ExploreSession&) = delete;
    ExploreSession& operator=(const ExploreSession&) = delete;

    const ExploreParams& params() const { return params_; }
    const Scene& scene() const { return base_; }
    int width() const { return width_; }
    int height() const { return height_; }
    // The light's reach (kMaxExploreLightReach) as a box: min and max.
    Bounds lightBounds() const;

    // Renders with `params` (validated by the caller: explore's JSON
    // parser), keeping them. Throws Error(RenderFailure) when a renderer
    // fails, Error(BadInput) when the scene cannot be loaded at the knob.
    ExploreResult render(const ExploreParams& params);

    // LDR-FLIP (compare/flip.h, at the default 67 pixels per degree) of the
    // last render's raster image against its reference, its mean over the
    // pixels the reference covers: computed on the first call after a
    // render (it costs a few times a render's comparison, so the page asks
    // for it after showing the images) and kept. Mean nullopt before any
    // render, over no covered pixel, or where a pixel is not finite.
    struct Flip {
        std::optional<double> mean;
        std::uint64_t pixels = 0;  // covered pixels counted
        double ms = 0;             // milliseconds the first call took
    };
    const Flip& flip();

private:
    Scene sceneFor(const ExploreParams& p, bool atKnob);
    Scene base_;  // tessellation 1, as loaded
    ExploreParams params_;
    int width_, height_, threads_;
    raster::Backend backend_;
    std::map<double, Scene> knobs_;  // scenes loaded at other knobs, as loaded
    std::uint64_t referenceKey_ = 0;
    bool haveReference_ = false;
    Frame reference_;
    std::string referencePng_;
    Frame raster_;              // the last render's raster image
    bool rendered_ = false;     // the last render finished: raster_ and reference_ match
    std::optional<Flip> flip_;  // of raster_ against reference_, once asked
};

// The parameters of `scene` as loaded.
ExploreParams initialParams(const Scene& scene);

// Where a light of `scene` may be moved: kMaxExploreLightReach diagonals of
// its bounds (at least 1 world unit) about their centre, as a box.
Bounds exploreLightBounds(const Scene& scene);

}  // namespace shadediff::pipeline
