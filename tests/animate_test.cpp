// Animations: --ramp parsed with errors naming the parameter, the orbit's
// geometry (radius and height kept, 360 degrees over the frames), shards
// that partition the frames, figures.csv rows both ways; the video files
// (H.264/MP4, VP9/WebM, GIF) decoded back with FFmpeg with the frame count
// and size (odd sizes padded); and the CLI end to end: shards give the same
// bytes per frame as one run, `animate encode` assembles them and names a
// missing frame, the page shows the video.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pipeline/animate.h"
#include "report/animate_report.h"
#include "report/video.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "tests/shell.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using pipeline::AnimateOptions;
using pipeline::FrameFigures;
using pipeline::Orbit;
using pipeline::Ramp;
using testing::readBytes;
using testing::TempDir;
using testing_support::shell;

Scene teapot() { return loadScene("builtin:teapot.json"); }

std::string rampError(const std::string& text) {
    const Scene scene = teapot();
    try {
        pipeline::parseRamp(text, scene);
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Usage) << text;
        return e.what();
    }
    return "no error";
}

TEST(Animate, RampsParseAndErrorsNameTheParameter) {
    const Scene scene = teapot();
    const Ramp t = pipeline::parseRamp("tessellation=1:8", scene);
    EXPECT_EQ(t.param, Ramp::Param::Tessellation);
    EXPECT_DOUBLE_EQ(t.at(0, 8), 1.0);
    EXPECT_DOUBLE_EQ(t.at(7, 8), 8.0);
    EXPECT_DOUBLE_EQ(t.at(0, 1), 1.0);
    const std::string material = scene.materials.back().name;
    const Ramp ns = pipeline::parseRamp("material." + material + ".ns=8:128", scene);
    EXPECT_EQ(ns.param, Ramp::Param::MaterialNs);
    EXPECT_EQ(ns.material, material);
    const Ramp li = pipeline::parseRamp("light.0.intensity=0.5:2", scene);
    EXPECT_EQ(li.light, 0);

    EXPECT_NE(rampError("tessellation").find("expected PARAM=FROM:TO"), std::string::npos);
    EXPECT_NE(rampError("tessellation=0:4").find("out of range for tessellation"),
              std::string::npos);
    EXPECT_NE(rampError("material.glas.ns=1:2").find("unknown material \"glas\""),
              std::string::npos);
    EXPECT_NE(rampError("material." + material + ".roughness=0:2").find("out of range"),
              std::string::npos);
    EXPECT_NE(rampError("light.9.intensity=1:2").find("light \"9\""), std::string::npos);
    EXPECT_NE(rampError("fov=1:2").find("unknown parameter \"fov\""), std::string::npos);
    EXPECT_NE(rampError("tessellation=1:nan").find("finite numbers"), std::string::npos);
}

// Distance from the axis through `c` along unit `u`, and height along it.
std::pair<double, double> cylindrical(glm::vec3 p, glm::vec3 c, glm::vec3 u) {
    const glm::dvec3 d = glm::dvec3(p - c);
    const double h = glm::dot(d, glm::dvec3(u));
    return {glm::length(d - h * glm::dvec3(u)), h};
}

TEST(Animate, TheOrbitKeepsRadiusAndHeightAndTurnsAQuarterInAQuarter) {
    const Scene base = teapot();
    ASSERT_FALSE(base.lights.empty());
    AnimateOptions o;
    o.frames = 8;
    o.orbit = Orbit::Light;
    auto load = [](double) -> Scene { throw std::logic_error("no tessellation ramp"); };
    const glm::vec3 u = glm::normalize(base.camera.up);
    const Bounds b = bounds(base);
    const glm::vec3 c = 0.5f * (b.min + b.max);
    const glm::vec3 p0 = base.lights[0].position;
    EXPECT_EQ(pipeline::sceneAtFrame(base, o, 0, load).lights[0].position, p0);
    const glm::vec3 p2 = pipeline::sceneAtFrame(base, o, 2, load).lights[0].position;
    const auto [r0, h0] = cylindrical(p0, c, u);
    const auto [r2, h2] = cylindrical(p2, c, u);
    EXPECT_NEAR(r2, r0, 1e-5 * r0);
    EXPECT_NEAR(h2, h0, 1e-5 * std::max(1.0, std::abs(h0)));
    // Frame 2 of 8 is 90 degrees on: perpendicular to frame 0 about the axis.
    const glm::dvec3 d0 = glm::dvec3(p0 - c) - h0 * glm::dvec3(u);
    const glm::dvec3 d2 = glm::dvec3(p2 - c) - h2 * glm::dvec3(u);
    EXPECT_NEAR(glm::dot(d0, d2), 0.0, 1e-5 * r0 * r0);
    // Counter-clockwise seen from up: (d0 x d2) points along up.
    EXPECT_GT(glm::dot(glm::cross(d0, d2), glm::dvec3(u)), 0.0);

    o.orbit = Orbit::Camera;
    const Scene cam = pipeline::sceneAtFrame(base, o, 3, load);
    EXPECT_NEAR(glm::distance(cam.camera.position, cam.camera.target),
                glm::distance(base.camera.position, base.camera.target), 1e-4);
    EXPECT_NE(cam.camera.position, base.camera.position);
    EXPECT_EQ(cam.lights[0].position, base.lights[0].position);
}

TEST(Animate, RampsChangeTheSceneOfEachFrame) {
    const Scene base = teapot();
    AnimateOptions o;
    o.frames = 5;
    o.orbit = Orbit::None;
    const std::string material = base.materials.back().name;
    o.ramps = {pipeline::parseRamp("material." + material + ".ns=8:128", base),
               pipeline::parseRamp("light.0.intensity=0:2", base),
               pipeline::parseRamp("tessellation=1:3", base)};
    std::vector<double> loaded;
    auto load = [&](double t) {
        loaded.push_back(t);
        LoadOptions lo;
        lo.tessellation = t;
        return loadScene(base.file, lo);
    };
    const Scene s = pipeline::sceneAtFrame(base, o, 4, load);
    EXPECT_FLOAT_EQ(s.materials.back().ns, 128.0f);
    EXPECT_EQ(s.lights[0].diffuse, base.lights[0].diffuse * 2.0f);
    ASSERT_EQ(loaded.size(), 1u);
    EXPECT_DOUBLE_EQ(loaded[0], 3.0);
    EXPECT_GT(s.triangleCount(), base.triangleCount());
}

TEST(Animate, ShardsPartitionTheFrames) {
    std::vector<int> all;
    for (int i = 1; i <= 3; ++i)
        for (int k : pipeline::shardFrames(10, i, 3)) {
            EXPECT_EQ(k % 3, i - 1);
            all.push_back(k);
        }
    std::sort(all.begin(), all.end());
    ASSERT_EQ(all.size(), 10u);
    for (int k = 0; k < 10; ++k) EXPECT_EQ(all[std::size_t(k)], k);
}

TEST(Animate, FiguresRowsRoundTripAndLeaveNoPixelsEmpty) {
    FrameFigures a{3, Shading::Gouraud, 0.25, 0.0125, 0.03, std::nullopt};
    FrameFigures b{3, Shading::Phong, std::nullopt, std::nullopt, 0.001, 0.5};
    const std::string text = pipeline::figuresRows({a, b});
    EXPECT_EQ(text, "3,gouraud,0.25,0.0125,0.03,\n3,phong,,,0.001,0.5\n");
    const std::vector<FrameFigures> back =
        pipeline::parseFiguresRows(std::string(pipeline::kFiguresHeader) + "\n" + text, "f.csv");
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].interiorMax, a.interiorMax);
    EXPECT_FALSE(back[0].flipMean);
    EXPECT_FALSE(back[1].interiorMax);
    EXPECT_EQ(back[1].flipMean, b.flipMean);
    try {
        pipeline::parseFiguresRows("3,gouraud,x,,,\n", "f.csv");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "f.csv:1: \"x\" is not a number");
    }
}

// A picture whose colour says its index, so a decoded frame can be told apart.
compare::RgbImage picture(int w, int h, int index) {
    compare::RgbImage p;
    p.width = w;
    p.height = h;
    p.pixels.assign(std::size_t(w) * h * 3, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* px = &p.pixels[(std::size_t(y) * w + x) * 3];
            px[0] = std::uint8_t(40 * index);
            px[1] = std::uint8_t(255 * x / w);
            px[2] = std::uint8_t(255 * y / h);
        }
    return p;
}

TEST(Animate, VideosDecodeWithTheirFrameCountAndOddSizesPadded) {
    TempDir dir("animate");
    struct Case {
        report::VideoFormat format;
        const char* codec;
        const char* pixelFormat;
        int width, height;  // as decoded
    };
    const Case cases[] = {{report::VideoFormat::Mp4, "h264", "yuv420p", 34, 18},
                          {report::VideoFormat::Webm, "vp9", "yuv420p", 34, 18},
                          {report::VideoFormat::Gif, "gif", "", 33, 17}};
    for (const Case& c : cases) {
        const std::string path = dir.file(std::string("v.") + report::toString(c.format));
        report::VideoWriter w(path, 33, 17, {c.format, 12});
        for (int k = 0; k < 5; ++k) w.add(picture(33, 17, k));
        EXPECT_THROW(w.add(picture(32, 17, 0)), Error);
        w.finish();
        const report::VideoInfo info = report::probeVideo(path);
        EXPECT_EQ(info.codec, c.codec) << path;
        EXPECT_EQ(info.frames, 5) << path;
        EXPECT_EQ(info.width, c.width) << path;
        EXPECT_EQ(info.height, c.height) << path;
        if (*c.pixelFormat) {
            EXPECT_EQ(info.pixelFormat, c.pixelFormat) << path;
        }
        if (c.format != report::VideoFormat::Gif) {
            EXPECT_NEAR(info.fps, 12.0, 1e-9) << path;
        }
    }
    // Nothing is left half-written when a video is not finished.
    {
        report::VideoWriter w(dir.file("unfinished.mp4"), 8, 8, {});
        w.add(picture(8, 8, 0));
    }
    EXPECT_FALSE(fs::exists(dir.file("unfinished.mp4")));
    EXPECT_THROW(report::VideoWriter(dir.file("x.mp4"), 8, 8, {report::VideoFormat::Mp4, 0}),
                 Error);
    EXPECT_THROW(report::probeVideo(dir.write("not.mp4", "no video")), Error);
    EXPECT_THROW(report::readPng(dir.write("not.png", "no picture")), Error);
}

// The CLI end to end, small: 4 frames of 48x36, two modes.
TEST(Animate, ShardsGiveTheSameFramesAndEncodeAssemblesThem) {
    TempDir dir("animate");
    const std::string cli = std::string(SHADEDIFF_CLI) +
                            " animate teapot --frames 4 --size 48x36 --modes gouraud,phong ";
    const std::string one = dir.file("one"), shards = dir.file("shards");
    auto p = shell(cli + "-o " + one);
    ASSERT_EQ(p.code, 0) << p.out;
    EXPECT_NE(p.out.find("video: "), std::string::npos) << p.out;
    for (const char* s : {"1/3", "2/3", "3/3"}) {
        p = shell(cli + "-o " + shards + " --shard " + s);
        ASSERT_EQ(p.code, 0) << p.out;
        EXPECT_NE(p.out.find("animate encode"), std::string::npos) << p.out;
    }
    EXPECT_FALSE(fs::exists(shards + "/animation.mp4"));  // no video from a shard
    for (int k = 0; k < 4; ++k)
        for (const char* ext : {".png", ".csv"}) {
            const std::string name = "/frames/" + pipeline::frameStem(k) + ext;
            ASSERT_TRUE(fs::exists(shards + name)) << name;
            EXPECT_TRUE(readBytes(one + name) == readBytes(shards + name))
                << name << " differs between one run and its shard";
        }
    // A missing frame is named, and nothing is encoded.
    fs::rename(shards + "/frames/frame-0002.csv", dir.file("frame-0002.csv"));
    p = shell(std::string(SHADEDIFF_CLI) + " animate encode " + shards);
    EXPECT_EQ(p.code, 4) << p.out;
    EXPECT_NE(p.out.find("1 of 4 frames missing: 2"), std::string::npos) << p.out;
    EXPECT_FALSE(fs::exists(shards + "/animation.mp4"));
    fs::rename(dir.file("frame-0002.csv"), shards + "/frames/frame-0002.csv");
    p = shell(std::string(SHADEDIFF_CLI) + " animate encode " + shards + " -o " +
              dir.file("merged"));
    ASSERT_EQ(p.code, 0) << p.out;

    const std::string csv = readTextFile(dir.file("merged/figures.csv"));
    EXPECT_EQ(csv, readTextFile(one + "/figures.csv"));
    EXPECT_EQ(csv.substr(0, csv.find('\n')), pipeline::kFiguresHeader);
    const std::vector<FrameFigures> rows = pipeline::parseFiguresRows(csv, "figures.csv");
    ASSERT_EQ(rows.size(), 8u);
    for (const FrameFigures& f : rows) {
        ASSERT_TRUE(f.interiorMax && f.interiorRmse && f.rmse);
        EXPECT_GT(*f.interiorMax, 0.0);
        EXPECT_LE(*f.interiorRmse, *f.interiorMax);
        EXPECT_FALSE(f.flipMean);  // no --flip
    }
    // The light turns, so Gouraud's error changes from frame to frame.
    EXPECT_NE(rows[0].interiorMax, rows[2].interiorMax);

    const compare::RgbImage frame = report::readPng(one + "/frames/frame-0000.png");
    const report::VideoInfo info = report::probeVideo(dir.file("merged/animation.mp4"));
    EXPECT_EQ(info.codec, "h264");
    EXPECT_EQ(info.pixelFormat, "yuv420p");
    EXPECT_EQ(info.frames, 4);
    EXPECT_EQ(info.width, (frame.width + 1) / 2 * 2);
    EXPECT_EQ(info.height, (frame.height + 1) / 2 * 2);
    const std::string page = readTextFile(dir.file("merged/index.html"));
    EXPECT_NE(page.find("<video id=\"video\""), std::string::npos);
    EXPECT_NE(page.find("src=\"animation.mp4\""), std::string::npos);
    EXPECT_NE(page.find("src=\"figures.svg\""), std::string::npos);
    EXPECT_TRUE(fs::exists(dir.file("merged/figures.png")));

    // The page's video plays in a browser: headless Chromium decodes its
    // first frame at the video's size.
    if (shell("command -v chromium").code == 0) {
        dir.write("merged/check.html", R"(<!DOCTYPE html><html><body>
<iframe id="f" src="index.html" width="1200" height="800"></iframe><pre id="result">pending</pre>
<script>
document.getElementById('f').addEventListener('load', function () {
  const v = this.contentDocument.getElementById('video');
  const report = (what) => { document.getElementById('result').textContent = 'RESULT ' + what +
      ' ' + v.videoWidth + 'x' + v.videoHeight + ' error=' + (v.error ? v.error.code : 0); };
  if (v.readyState >= 2) report('loaded');
  v.addEventListener('loadeddata', () => report('loaded'));
  v.addEventListener('error', () => report('error'));
});
</script></body></html>)");
        const auto dom = shell(
            "timeout 120 chromium --headless --no-sandbox --disable-gpu --no-first-run "
            "--disable-background-networking --disable-component-update --disable-sync "
            "--allow-file-access-from-files --user-data-dir=" +
            dir.file("chromium-profile") + " --virtual-time-budget=10000 --dump-dom 'file://" +
            dir.file("merged/check.html") + "' 2>/dev/null");
        EXPECT_NE(dom.out.find("RESULT loaded " + std::to_string(info.width) + "x" +
                               std::to_string(info.height) + " error=0"),
                  std::string::npos)
            << dom.out.substr(0, 2000);
    }

    // Folders of another animation are refused.
    p = shell(std::string(SHADEDIFF_CLI) +
              " animate teapot --frames 2 --size 48x36 --modes gouraud --shard 1/2 -o " +
              dir.file("other"));
    ASSERT_EQ(p.code, 0) << p.out;
    p = shell(std::string(SHADEDIFF_CLI) + " animate encode " + shards + " " + dir.file("other"));
    EXPECT_EQ(p.code, 4) << p.out;
    EXPECT_NE(p.out.find("hold different animations"), std::string::npos) << p.out;
    // A shard into a folder of another animation would mix their frames.
    p = shell(std::string(SHADEDIFF_CLI) +
              " animate teapot --frames 2 --size 48x36 --modes gouraud --shard 2/2 -o " + shards);
    EXPECT_EQ(p.code, 4) << p.out;
    EXPECT_NE(p.out.find("holds frames of another animation"), std::string::npos) << p.out;
}

TEST(Animate, BadOptionsAreUsageErrors) {
    TempDir dir("animate");
    const std::string cli = std::string(SHADEDIFF_CLI) + " animate teapot -o " + dir.file("x");
    auto p = shell(cli + " --shard 3/2");
    EXPECT_EQ(p.code, 64) << p.out;
    p = shell(cli + " --light 7");
    EXPECT_EQ(p.code, 64) << p.out;
    EXPECT_NE(p.out.find("--light 7"), std::string::npos) << p.out;
    p = shell(cli + " --ramp nope=1:2");
    EXPECT_EQ(p.code, 64) << p.out;
    p = shell(cli + " --frames 0");
    EXPECT_EQ(p.code, 64) << p.out;
    p = shell("SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_COUNT=2 " + cli);
    EXPECT_EQ(p.code, 64) << p.out;
    EXPECT_FALSE(fs::exists(dir.file("x")));
    p = shell(std::string(SHADEDIFF_CLI) + " animate encode " + dir.path(""));
    EXPECT_EQ(p.code, 4) << p.out;
    EXPECT_NE(p.out.find("holds no animation.json"), std::string::npos) << p.out;
}

}  // namespace
}  // namespace shadediff
