// Framing and the light rig (src/scene/framing.h): the framed scene, ray traced,
// shows the whole model inside the stated margin (object-id AOV), covers
// what its bounding and inscribed spheres say it must, keeps depth in
// [near, far], and the rig's key light leaves a visible highlight.
#include "src/scene/framing.h"

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raytrace/raytracer.h"
#include "src/load/scene_loader.h"
#include "src/scene/camera.h"
#include "tests/model_fixtures.h"

namespace shadediff {
namespace {

using fixtures::TempDir;

constexpr double kPi = 3.14159265358979323846;

Frame rayTrace(const Scene& scene) {
    raytrace::Options options;
    options.render = scene.render;
    options.threads = 2;
    return raytrace::render(scene, options);
}

struct View {
    const char* name;
    std::string objects;  // the scene's "objects" array
    int width, height;
    std::string up = "[0, 1, 0]";
    // The radius of a sphere around the same centre inside every object
    // (world units): the coverage lower bound; 0 = none stated.
    double inscribed = 0.0;
    bool sphere = false;  // a tessellated sphere: coverage near the bounding disc
};

// The box of model_fixtures.h (-1, 0.5, -2)..(3, 2, 1): inscribed radius 0.75.
const std::string kBox = R"([{"type": "mesh", "file": "box.ply"}])";

std::vector<View> views() {
    return {
        {"box_square", kBox, 128, 128, "[0, 1, 0]", 0.75},
        {"box_wide", kBox, 160, 90, "[0, 1, 0]", 0.75},
        {"box_tall", kBox, 90, 160, "[0, 1, 0]", 0.75},
        {"box_z_up", kBox, 128, 128, "[0, 0, 1]", 0.75},
        {"box_tiny_far_away",
         R"([{"type": "mesh", "file": "box.ply", "transform": {"scale": 0.001, "translate": [1000, -50, 20]}}])",
         128, 128, "[0, 1, 0]", 0.00075},
        {"box_huge",
         R"([{"type": "mesh", "file": "box.ply", "transform": {"scale": 1000, "rotate_deg": [0, 30, 0]}}])",
         128, 128, "[0, 1, 0]", 750.0},
        {"sphere",
         R"([{"type": "sphere", "center": [0, 3, 0], "radius": 2, "segments": 96, "rings": 48}])",
         128, 128, "[0, 1, 0]", 0.0, true},
        {"two_objects",
         R"([{"type": "mesh", "file": "box.ply"}, {"type": "teapot", "tessellation": 2, "transform": {"translate": [6, 0, 0]}}])",
         160, 90},
    };
}

void PrintTo(const View& v, std::ostream* os) { *os << v.name; }

class Framing : public ::testing::TestWithParam<View> {};

TEST_P(Framing, TheWholeModelInsideTheMargin) {
    const View& v = GetParam();
    TempDir dir;
    dir.write("box.ply", fixtures::plyAscii());
    const std::string path = dir.write(
        "scene.json", R"({"image": {"width": )" + std::to_string(v.width) + R"(, "height": )" +
                          std::to_string(v.height) + R"(}, "camera": {"frame": "all", "up": )" +
                          v.up + R"(}, "lights": "rig", "objects": )" + v.objects + "}");
    const Scene scene = loadScene(path);
    const Frame frame = rayTrace(scene);
    ASSERT_TRUE(frame.hasIds());

    const Camera& c = scene.camera;
    const double aspect = double(v.width) / v.height;
    const double tanHalf = std::tan(c.fovYDeg * kPi / 360.0);
    // The bounding sphere's image: a circle of radius rho (image plane at
    // distance 1), rho = (1 - margin) x the smaller half extent.
    const double rho = (1.0 - kFrameMargin) * tanHalf * std::min(1.0, aspect);
    std::size_t covered = 0;
    double worstRectangle = 0.0;  // largest |ndc| over the limit, per axis
    for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) {
            if (frame.objectId[frame.index(x, y)] == kNoHit) continue;
            ++covered;
            const double nx = 2.0 * (x + 0.5) / frame.width - 1.0;
            const double ny = 1.0 - 2.0 * (y + 0.5) / frame.height;
            const double px = nx * tanHalf * aspect, py = ny * tanHalf;
            EXPECT_LE(px * px + py * py, rho * rho * (1.0 + 1e-4)) << "pixel " << x << ", " << y;
            // The margin as a user sees it: within the central 90% of the
            // half-height and half-width (of the limiting extent).
            worstRectangle = std::max(
                {worstRectangle, std::fabs(px) / (tanHalf * aspect), std::fabs(py) / tanHalf});
            const float depth = frame.depth[frame.index(x, y)];
            EXPECT_GE(depth, c.near);
            EXPECT_LE(depth, c.far);
        }
    EXPECT_LE(worstRectangle, 1.0 - kFrameMargin + 1e-6);
    // At 45 degrees the sphere sits at 2.86 radii: far / near = 3.87 / 1.85.
    EXPECT_LT(c.far / c.near, 2.2f);

    // Coverage between the inscribed sphere's disc and the bounding one's,
    // with two pixels' worth of the outline for the rasterised edge.
    const double total = double(v.width) * v.height;
    const double discArea = kPi * rho * rho / (4.0 * tanHalf * tanHalf * aspect);  // fraction
    const double edge = 2.0 * 2.0 * kPi * rho / (2.0 * tanHalf / v.height) / total;
    const double fraction = covered / total;
    EXPECT_LE(fraction, discArea + edge);
    if (v.inscribed > 0.0) {
        const double d = glm::length(glm::dvec3(c.position) - glm::dvec3(c.target));
        const double tanIn = v.inscribed / std::sqrt(d * d - v.inscribed * v.inscribed);
        const double lower = kPi * tanIn * tanIn / (4.0 * tanHalf * tanHalf * aspect);
        EXPECT_GE(fraction, lower - edge) << "inscribed disc " << lower;
    }
    if (v.sphere) {
        EXPECT_GE(fraction, 0.97 * discArea - edge);  // 96 segments: cos(pi/96)^2 = 0.999
    }
    RecordProperty("coverage", std::to_string(fraction));
}

INSTANTIATE_TEST_SUITE_P(Views, Framing, ::testing::ValuesIn(views()),
                         [](const ::testing::TestParamInfo<View>& i) { return i.param.name; });

TEST(FramingCamera, ThreeQuarterViewAboveAndFrontRight) {
    BoundingSphere s{{1.0f, 2.0f, 3.0f}, 2.0f};
    const Camera c = frameCamera(s, {0.0f, 1.0f, 0.0f}, 45.0f, 1.0f);
    EXPECT_EQ(c.target, s.center);
    const glm::dvec3 e = glm::dvec3(c.position) - glm::dvec3(s.center);
    const double d = glm::length(e);
    EXPECT_NEAR(d, 2.0 / std::sin(std::atan(0.9 * std::tan(kPi / 8.0))), 1e-5);
    EXPECT_NEAR(e.y / d, std::sin(kFrameElevationDeg * kPi / 180.0), 1e-6);  // above
    EXPECT_NEAR(e.x, e.z, 1e-5);  // 45 degrees between front (+Z) and right (+X)
    EXPECT_GT(e.z, 0.0);
    EXPECT_NEAR(c.near, d - kFrameDepthPadding * 2.0, 1e-5);
    EXPECT_NEAR(c.far, d + kFrameDepthPadding * 2.0, 1e-5);
    // Z up: the eye is above along Z, in front along -Y.
    const Camera z = frameCamera(s, {0.0f, 0.0f, 1.0f}, 45.0f, 1.0f);
    const glm::dvec3 ez = glm::dvec3(z.position) - glm::dvec3(s.center);
    EXPECT_NEAR(ez.z / d, std::sin(kFrameElevationDeg * kPi / 180.0), 1e-6);
    EXPECT_LT(ez.y, 0.0);
    EXPECT_GT(ez.x, 0.0);
    EXPECT_EQ(z.up, glm::vec3(0.0f, 0.0f, 1.0f));
}

TEST(FramingCamera, BoundingSphereEnclosesEveryVertex) {
    Mesh m;
    m.positions = {{1e6f, 0.1f, -3.0f}, {1e6f + 1.0f, 7.0f, 2.0f}, {1e6f - 3.0f, 0.0f, 0.5f}};
    const BoundingSphere s = boundingSphere({&m});
    for (const glm::vec3& p : m.positions)
        EXPECT_LE(glm::length(glm::dvec3(p) - glm::dvec3(s.center)), double(s.radius));
    const BoundingSphere none = boundingSphere({});
    EXPECT_EQ(none.center, glm::vec3(0.0f));
    EXPECT_EQ(none.radius, 1.0f);
    Mesh point;
    point.positions = {{5.0f, 5.0f, 5.0f}};
    EXPECT_GT(boundingSphere({&point}).radius, 0.0f);
}

// Framing is computed in double and takes a model of any size up to
// kMaxFramedRadius: a triangle at 1e-8 keeps its own radius (not raised to a
// fixed floor), one at 1e20 or 3e38 is refused with its extent.
TEST(FramingCamera, AnyScaleUpToTheFloatLimit) {
    for (float scale : {1e-8f, 1.0f, 1e17f, 1e20f, 3e38f}) {
        SCOPED_TRACE(scale);
        Mesh m;
        m.positions = {{scale, 0.0f, 0.0f}, {0.0f, scale, 0.0f}, {0.0f, 0.0f, scale}};
        const BoundingSphere s = boundingSphere({&m});
        EXPECT_NEAR(s.exactRadius, double(scale) * std::sqrt(3.0) / 2.0, 1e-6 * double(scale));
        EXPECT_DOUBLE_EQ(s.extent, double(scale));
        const std::string problem = framingProblem(s);
        if (double(scale) * std::sqrt(3.0) / 2.0 > kMaxFramedRadius) {
            EXPECT_EQ(problem.rfind("model too large to frame (extent ", 0), 0u) << problem;
            continue;
        }
        EXPECT_EQ(problem, "");
        EXPECT_NEAR(s.radius, s.exactRadius, 1e-5 * s.exactRadius);
        EXPECT_EQ(framingWarning(s).empty(), scale >= 1.0f) << framingWarning(s);
        const Camera c = frameCamera(s, {0.0f, 1.0f, 0.0f}, 45.0f, 1.0f);
        const CameraModel model = makeCameraModel(c, 64, 64);
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                EXPECT_TRUE(std::isfinite(model.clipFromWorld[i][j])) << i << " " << j;
                EXPECT_TRUE(std::isfinite(model.viewFromWorld[i][j])) << i << " " << j;
            }
        EXPECT_GT(c.near, 0.0f);
        EXPECT_LT(c.near, c.far);
        for (const Light& l : lightRig(s, c)) EXPECT_TRUE(std::isfinite(l.diffuse.x));
    }
}

TEST(LightRig, PlacedRelativeToTheViewAndScaledToTheModel) {
    for (float radius : {0.01f, 1.0f, 100.0f}) {
        SCOPED_TRACE(radius);
        const BoundingSphere s{{3.0f, -1.0f, 2.0f}, radius};
        const Camera c = frameCamera(s, {0.0f, 1.0f, 0.0f}, 45.0f, 1.0f);
        const std::vector<Light> rig = lightRig(s, c);
        ASSERT_EQ(rig.size(), 3u);
        const glm::vec3 toEye = glm::normalize(c.position - c.target);
        const Light &key = rig[0], &fill = rig[1], &rim = rig[2];
        EXPECT_EQ(key.type, LightType::Point);
        EXPECT_NEAR(glm::length(key.position - s.center), 4.0f * radius, 1e-4f * radius);
        EXPECT_GT(glm::dot(key.position - s.center, toEye), 0.0f);  // on the camera's side
        EXPECT_EQ(key.diffuse, glm::vec3(7.0f * radius * radius));
        EXPECT_EQ(fill.type, LightType::Directional);
        EXPECT_EQ(fill.specular, glm::vec3(0.0f));         // no second highlight
        EXPECT_LT(glm::dot(fill.direction, toEye), 0.0f);  // travels away from the eye side
        EXPECT_EQ(rim.type, LightType::Spot);
        EXPECT_LT(glm::dot(rim.position - s.center, toEye), 0.0f);  // behind the model
        // Aimed at the centre, with the whole sphere inside the full cone.
        const glm::vec3 toCenter = glm::normalize(s.center - rim.position);
        EXPECT_GT(glm::dot(toCenter, rim.direction), 0.99999f);
        EXPECT_GT(rim.innerDeg, std::asin(0.25f) * 180.0f / float(kPi));
        // Directions survive the loader's normalize() bit for bit.
        EXPECT_EQ(glm::normalize(fill.direction), fill.direction);
        EXPECT_EQ(glm::normalize(rim.direction), rim.direction);
    }
}

// The key light's highlight on the default material: it adds at least 0.2
// to the brightest pixels (visible) and the brightest stays at or below 1
// (not clipped to white), at any scale of the model.
TEST(LightRig, TheKeyHighlightIsVisible) {
    for (const char* radius : {"0.01", "1", "300"}) {
        SCOPED_TRACE(radius);
        const std::string text = std::string(R"({"image": {"width": 128, "height": 128},
          "camera": {"frame": "all"}, "lights": "rig",
          "objects": [{"type": "sphere", "radius": )") +
                                 radius + R"(, "segments": 64, "rings": 32}]})";
        const Scene scene = loadSceneFromText("highlight.json", text);
        Scene matte = scene;
        matte.lights[0].specular = glm::vec3(0.0f);
        const Frame lit = rayTrace(scene), plain = rayTrace(matte);
        float brightest = 0.0f, highlight = 0.0f;
        for (std::size_t i = 0; i < lit.pixelCount(); ++i) {
            if (lit.objectId[i] == kNoHit) continue;
            brightest =
                std::max(brightest, std::max({lit.rgba[i].r, lit.rgba[i].g, lit.rgba[i].b}));
            highlight = std::max(highlight, lit.rgba[i].r - plain.rgba[i].r);
        }
        RecordProperty(std::string("brightest_") + radius, std::to_string(brightest));
        RecordProperty(std::string("highlight_") + radius, std::to_string(highlight));
        EXPECT_GE(highlight, 0.2f);
        EXPECT_LE(brightest, 1.0f);
        EXPECT_GE(brightest, 0.8f);
    }
}

}  // namespace
}  // namespace shadediff
