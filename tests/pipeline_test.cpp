// pipeline/ in process: the render dispatch, the main job's result as plain
// data (what the report is generated from), its progress, and the options
// every job derives from a scene.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "pipeline/render.h"
#include "pipeline/run.h"
#include "src/error.h"
#include "src/scene_loader.h"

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
    fs::remove_all(dir);
}

}  // namespace
}  // namespace shadediff::pipeline
