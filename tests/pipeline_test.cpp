// pipeline/ in process: the render dispatch, the main job's result as plain
// data (what the report is generated from), its progress, and the options
// every job derives from a scene.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "pipeline/render.h"
#include "pipeline/run.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(Pipeline, EnumNamesRoundTripAndUnknownNamesAreRefused) {
    for (Shading s : kShadings) EXPECT_EQ(parseEnum(toString(s), kShadings), s);
    for (Reflection r : kReflections) EXPECT_EQ(parseEnum(toString(r), kReflections), r);
    for (Renderer r : kRenderers) EXPECT_EQ(parseEnum(toString(r), kRenderers), r);
    for (raster::Backend b : raster::kBackends)
        EXPECT_EQ(parseEnum(toString(b), raster::kBackends), b);
    EXPECT_FALSE(parseEnum("toon", kShadings));
    EXPECT_FALSE(parseEnum("Phong", kShadings));  // names are lower case, exactly
    EXPECT_EQ(enumNames(kShadings), "flat, gouraud, phong, exact");
}

TEST(Pipeline, CompareOptionsCarryEveryObjectsNameMaterialAndTransparency) {
    const Scene scene = loadScene("builtin:earth.json");
    const compare::CompareOptions o = compareOptionsFor(scene, 0.02, 1);
    EXPECT_EQ(o.warnThreshold, 0.02);
    EXPECT_EQ(o.failThreshold, 0.02);
    EXPECT_EQ(o.channels, 3);
    ASSERT_EQ(o.objectNames.size(), scene.objects.size());
    ASSERT_EQ(o.transparentObjects.size(), scene.objects.size());
    bool anyTransparent = false;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        EXPECT_EQ(o.objectNames[i], scene.objects[i].name);
        anyTransparent |= o.transparentObjects[i];
    }
    EXPECT_TRUE(anyTransparent);  // the earth scene's globe has d < 1
}

TEST(Pipeline, RenderFrameDispatchesToEitherRendererAtTheSamePositions) {
    const Scene scene = loadScene("builtin:sphere-point.json");
    RenderJob job;
    job.width = 24;
    job.height = 16;
    job.render.spp = 4;
    const RenderOutput ray = renderFrame(scene, job);
    EXPECT_EQ(ray.frame.width, 24);
    EXPECT_EQ(ray.samplePositions.size(), 4u);
    EXPECT_GT(ray.timings.rays, 0u);
    job.renderer = Renderer::Raster;
    job.render.msaa = 4;
    try {
        const RenderOutput gl = renderFrame(scene, job);
        EXPECT_EQ(gl.frame.height, 16);
        EXPECT_EQ(int(gl.samplePositions.size()), gl.timings.raster.samples);
    } catch (const Error& e) {
        if (std::string(e.what()).find("cannot create") == std::string::npos) throw;
        GTEST_SKIP() << e.what();
    }
}

TEST(Pipeline, RunReturnsEveryModeAndItsProgressEndsAtExactlyOne) {
    const fs::path dir =
        fs::temp_directory_path() / ("shadediff_pipeline_" + std::to_string(getpid()));
    fs::remove_all(dir);
    RunOptions o;
    o.dir = dir.string();
    o.width = 40;
    o.height = 30;
    o.modes = {Shading::Gouraud, Shading::Phong};
    std::vector<double> progress;
    o.progress = [&](double f) { progress.push_back(f); };
    RunResult r;
    try {
        r = run(loadScene("builtin:gouraud-highlight.json"), o);
    } catch (const Error& e) {
        if (std::string(e.what()).find("cannot create") == std::string::npos) throw;
        GTEST_SKIP() << e.what();
    }
    ASSERT_EQ(r.modes.size(), 2u);
    EXPECT_EQ(r.modes[0].mode, Shading::Gouraud);
    EXPECT_EQ(r.width, 40);
    EXPECT_EQ(r.modes[1].vsReference.stem, "phong-vs-reference");
    EXPECT_EQ(r.modes[1].vsTwin.result.width, 40);
    EXPECT_TRUE(fs::exists(dir / r.modes[1].raster.exr));
    EXPECT_TRUE(fs::exists(dir / r.modes[1].vsTwin.files.heatmap));
    // The run's own steps; the report is the caller's last one.
    ASSERT_EQ(int(progress.size()), runProgressSteps(o) - 1);
    for (std::size_t i = 1; i < progress.size(); ++i) EXPECT_GT(progress[i], progress[i - 1]);
    EXPECT_DOUBLE_EQ(progress.back() + 1.0 / runProgressSteps(o), 1.0);
    // Shading error against the exact render at the same positions, pixel
    // error against the supersampled one, both named.
    EXPECT_EQ(r.referencePositions, "pixel centres");
    EXPECT_EQ(r.referenceSpp, 1);
    EXPECT_EQ(r.pixelReferenceSpp, 16);
    EXPECT_EQ(r.modes[1].vsPixelReference.stem, "phong-vs-supersampled");
    EXPECT_GT(r.modes[1].vsPixelReference.result.rmsError, 0.0);
    // Where the time went: every part measured, the calling thread's parts
    // (rasters, reference, twins, waiting) inside the total.
    const RunTimings& t = r.timings;
    for (double part : {t.rasters, t.reference, t.pixelReference, t.twins, t.compares, t.writes})
        EXPECT_GT(part, 0.0);
    EXPECT_LE(t.rasters + t.reference + t.twins + t.waiting, t.total);
    // The gate: the twins agree to float noise, far under the default bound.
    EXPECT_FALSE(r.failed);
    EXPECT_LT(r.modes[1].twinInteriorMax, kDefaultFailTwin / 10);

    // A sweep of another scene in the folder is not shown; one of this scene is.
    writeFileAtomically((dir / "sweep.json").string(),
                        R"({"scene": {"fingerprint": "0000000000000000"}})");
    writeFileAtomically((dir / "sweep.svg").string(), "<svg/>");
    o.modes = {Shading::Phong};
    o.progress = nullptr;
    const Scene scene = loadScene("builtin:gouraud-highlight.json");
    EXPECT_EQ(run(scene, o).sweepPlot, "");
    writeFileAtomically(
        (dir / "sweep.json").string(),
        R"({"scene": {"fingerprint": ")" + fingerprintText(fingerprint(scene)) + R"("}})");
    EXPECT_EQ(run(scene, o).sweepPlot, "sweep.svg");
    fs::remove_all(dir);
}

// Interior twin agreement over every built-in scene and mode at one sample
// per pixel, the measurement behind kDefaultFailTwin (measured 2026-12-15 on
// llvmpipe at 120x90: at most 5.5e-5, cornell-box phong).
TEST(Pipeline, EveryBuiltinSceneAgreesWithItsTwinsUnderTheDefaultGate) {
    const fs::path dir = fs::temp_directory_path() / ("shadediff_gate_" + std::to_string(getpid()));
    RunOptions o;
    o.dir = dir.string();
    o.width = 64;
    o.height = 48;
    o.referenceSpp = 1;
    for (const BuiltinScene& b : builtinScenes()) {
        RunResult r;
        try {
            r = run(loadScene(b.path), o);
        } catch (const Error& e) {
            if (std::string(e.what()).find("cannot create") == std::string::npos) throw;
            GTEST_SKIP() << e.what();
        }
        for (const ModeRun& m : r.modes)
            EXPECT_LE(m.twinInteriorMax, kDefaultFailTwin / 5) << b.name << " " << toString(m.mode);
        EXPECT_FALSE(r.failed) << b.name;
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace shadediff::pipeline
