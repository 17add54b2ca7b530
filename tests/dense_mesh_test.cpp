// Regions at the densities users bring (compare/regions.h): a scanned mesh
// (the Stanford bunny, 69k triangles) and built-in surfaces tessellated until
// their triangles are smaller than a pixel. The interior must survive, carry
// the shading error, and converge as the shading model says it does.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "compare/regions.h"
#include "pipeline/render.h"
#include "pipeline/run.h"
#include "pipeline/sweep.h"
#include "report/run_report.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"

namespace {

namespace fs = std::filesystem;
using namespace shadediff;
using compare::Cause;
using compare::Region;

bool noGl(const Error& e) {
    return std::string(e.what()).find("cannot create") != std::string::npos;
}

class DenseMesh : public testing::Test {
protected:
    void SetUp() override {
        const auto* info = testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("shadediff_dense_" + std::string(info->name()) + "_" + std::to_string(getpid()));
        fs::remove_all(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

// The bunny at 512x384 (about 65k of its pixels on the bunny, 1 triangle a
// pixel): triangle adjacency made every pixel an edge; by surface most of the
// bunny is interior, the shading error is measured there per mode, and
// Gouraud's lost highlights are interpolation, not geometry.
TEST_F(DenseMesh, TheBunnyHasAnInteriorAndGouraudLossIsInterpolation) {
    pipeline::RunOptions o;
    o.dir = dir_.string();
    o.width = 512;
    o.height = 384;
    pipeline::RunResult r;
    try {
        r = pipeline::run(loadScene(std::string(SHADEDIFF_MODELS_DIR) + "/stanford-bunny.obj"), o);
    } catch (const Error& e) {
        if (noGl(e)) GTEST_SKIP() << e.what();
        throw;
    }
    ASSERT_EQ(r.modes.size(), 3u);
    for (const pipeline::ModeRun& m : r.modes) {
        const compare::CompareResult& c = m.vsReference.result;
        ASSERT_TRUE(c.hasIds);
        ASSERT_FALSE(c.objects.empty());
        ASSERT_EQ(c.objects[0].objectId, 0u);
        const std::uint64_t bunny = c.objects[0].stats.pixels;
        const compare::SetStats& in = c.regions[int(Region::Interior)];
        // Measured: 60,595 of 64,737 bunny pixels interior (93.6%) in every mode.
        EXPECT_GE(double(in.pixels), 0.6 * double(bunny)) << toString(m.mode);
        EXPECT_GT(in.finite, 0u);
        if (m.mode != Shading::Phong) {
            EXPECT_GT(in.maxError, 0.1) << toString(m.mode);
        }
        // The twin gate is decided over a real interior, and passes.
        ASSERT_TRUE(m.twinInteriorMax.has_value()) << toString(m.mode);
        EXPECT_LE(*m.twinInteriorMax, pipeline::kDefaultFailTwin) << toString(m.mode);
        EXPECT_TRUE(m.gateError.empty()) << m.gateError;
        if (m.mode == Shading::Gouraud) {
            // Measured: 8,915 interpolation against 610 geometry (93.6%).
            const double interpolation = double(c.causes[int(Cause::Interpolation)]);
            const double geometry = double(c.causes[int(Cause::Geometry)]);
            EXPECT_GE(interpolation, 0.9 * (interpolation + geometry));
        }
    }
    EXPECT_FALSE(r.failed);
}

// Phong on the exact teapot and sphere at tessellations whose triangles are
// smaller than a pixel: the interior stays most of the object, and its
// shading error falls at about second order while it is above 1e-5.
struct Convergence {
    const char* scene;
    int width, height;
    std::vector<double> tessellations;
};

TEST_F(DenseMesh, PhongInteriorConvergesAtSubPixelTriangles) {
    for (const Convergence& s : {Convergence{"teapot", 480, 360, {4, 8, 16}},
                                 Convergence{"sphere-point", 256, 256, {4, 8, 16, 32}}}) {
        SCOPED_TRACE(s.scene);
        std::vector<double> rmse;
        for (double t : s.tessellations) {
            LoadOptions lo;
            lo.tessellation = t;
            const Scene scene = loadScene(std::string("builtin:") + s.scene + ".json", lo);
            pipeline::RenderJob job;
            job.renderer = pipeline::Renderer::Raster;
            job.render = scene.render;
            job.render.shading = Shading::Phong;
            job.render.msaa = 1;
            job.width = s.width;
            job.height = s.height;
            pipeline::RenderOutput raster;
            try {
                raster = pipeline::renderFrame(scene, job);
            } catch (const Error& e) {
                if (noGl(e)) GTEST_SKIP() << e.what();
                throw;
            }
            pipeline::RenderJob ref = job;
            ref.renderer = pipeline::Renderer::Raytrace;
            ref.render.shading = Shading::Exact;
            ref.samplePositions = raster.samplePositions;
            const Frame exact = pipeline::renderFrame(scene, ref).frame;
            std::uint64_t object = 0;
            for (std::uint32_t id : exact.objectId) object += id != kNoHit;
            compare::CompareOptions co;
            co.channels = 3;
            const compare::CompareResult c = compare::compareFrames(exact, raster.frame, co);
            const compare::SetStats& in = c.regions[int(Region::Interior)];
            EXPECT_GE(double(in.pixels), 0.8 * double(object)) << "t=" << t;
            rmse.push_back(in.rmsError);
        }
        // Measured: interior 97% of the object in every case; teapot 1.5e-3, 1.0e-4,
        // 2.6e-5 at t = 4, 8, 16 (local slopes -3.8, -2.0); sphere 1.4e-4, 3.4e-5,
        // 8.5e-6, 2.1e-6 at t = 4..32 (-2.0 each).
        for (std::size_t k = 1; k < rmse.size(); ++k) {
            if (!(rmse[k - 1] > 1e-5)) break;
            const double slope = std::log(rmse[k] / rmse[k - 1]) /
                                 std::log(s.tessellations[k] / s.tessellations[k - 1]);
            EXPECT_LE(slope, -1.6) << "t=" << s.tessellations[k - 1] << ".." << s.tessellations[k]
                                   << ": " << rmse[k - 1] << " -> " << rmse[k];
        }
    }
}

// The default sweep of the teapot (tessellation 1..16): phong's interior
// shading error converges at second order once the teapot occluding itself
// (handle, spout and lid over the body) is silhouette, not interior.
TEST_F(DenseMesh, TheDefaultTeapotSweepReadsPhongsSecondOrder) {
    pipeline::SweepOptions o;
    o.dir = dir_.string();
    o.repeat = 1;
    o.referenceSpp = 1;
    o.axes.shading = {Shading::Phong};
    o.axes.tessellation = pipeline::defaultSweepAxes().tessellation;
    pipeline::SweepResult r;
    try {
        r = pipeline::sweep(loadScene("builtin:teapot.json"), o);
    } catch (const Error& e) {
        if (noGl(e)) GTEST_SKIP() << e.what();
        throw;
    }
    ASSERT_EQ(r.series.size(), 1u);
    // Measured: -2.08 (the triangle-adjacency interior read -0.64).
    EXPECT_EQ(r.series[0].interiorFit.points, 5);
    EXPECT_GE(r.series[0].interiorFit.slope, -2.4);
    EXPECT_LE(r.series[0].interiorFit.slope, -1.6);
}

}  // namespace

namespace {

// The other end: an image so small that no pixel is interior. The gate
// cannot be decided over no pixels, so the run fails and says why; the
// summary prints "-" for the interior figures, never 0.
TEST_F(DenseMesh, AGateOverNoInteriorPixelsFailsAndSaysSo) {
    pipeline::RunOptions o;
    o.dir = dir_.string();
    o.width = 3;
    o.height = 2;
    o.modes = {Shading::Flat};
    pipeline::RunResult r;
    try {
        r = pipeline::run(loadScene("builtin:sphere-point.json"), o);
    } catch (const Error& e) {
        if (noGl(e)) GTEST_SKIP() << e.what();
        throw;
    }
    ASSERT_EQ(r.modes.size(), 1u);
    const pipeline::ModeRun& m = r.modes[0];
    EXPECT_EQ(m.vsTwin.result.regions[int(Region::Interior)].pixels, 0u);
    EXPECT_FALSE(m.twinInteriorMax.has_value());
    EXPECT_NE(m.gateError.find("flat-vs-twin has no interior pixels at 3x2"), std::string::npos)
        << m.gateError;
    EXPECT_TRUE(r.failed);
    const std::string summary = report::runSummary(r);
    EXPECT_NE(summary.find("FAIL"), std::string::npos) << summary;
    EXPECT_EQ(summary.find(" 0 "), std::string::npos) << summary;
}

}  // namespace
