// The EXR layout (docs/exr.md) as another tool sees it: read back with OIIO's
// ImageInput as a foreign reader would, with oiiotool and idiff as
// subprocesses, and with shadediff's own readFrame. The Cryptomatte ids are
// checked against the MurmurHash3 values printed in the Cryptomatte
// specification's own manifest example ("bunny" -> 13851a76,
// "bunny_porcelain_mat" -> b24b26d4).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "raytrace/raytracer.h"
#include "src/image/cryptomatte.h"
#include "src/image/frame.h"
#include "src/load/scene_loader.h"
#include "src/scene/camera.h"
#include "src/scene/frame_info.h"
#include "tests/shell.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using testing_support::shell;

constexpr float kInf = std::numeric_limits<float>::infinity();

class ExrDir {
public:
    ExrDir() {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() / ("shadediff-exr-test-" + std::to_string(::getpid()) +
                                             "-" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~ExrDir() {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    fs::path path_;
};

// Two spheres against the background, named as in the Cryptomatte
// specification's example; 24 x 16 so that the aspect ratio matters.
const char* kSceneText = R"({
  "version": 1,
  "name": "exr-test",
  "image": {"width": 24, "height": 16},
  "camera": {"position": [0, 0, 6], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40},
  "lights": [{"type": "directional", "direction": [0, 0, -1]}],
  "materials": {
    "bunny_porcelain_mat": {"kd": [0.9, 0.9, 0.9]},
    "default": {"kd": [0.2, 0.4, 0.8]}
  },
  "objects": [
    {"type": "sphere", "name": "bunny", "center": [-1.2, 0, 0], "radius": 0.8,
     "material": "bunny_porcelain_mat"},
    {"type": "sphere", "name": "default", "center": [1.2, 0, 0], "radius": 0.8,
     "material": "default"}
  ]
})";

struct Rendered {
    Scene scene;
    Frame frame;
    FrameInfo info;
};

Rendered renderTestScene() {
    Rendered r;
    r.scene = loadSceneFromText("exr-test.json", kSceneText);
    raytrace::Options options;
    options.render = r.scene.render;
    r.frame = raytrace::render(r.scene, options);
    r.info = describeFrame(r.scene, r.scene.render, "raytrace", r.frame);
    return r;
}

std::uint32_t bitsOf(float f) { return std::bit_cast<std::uint32_t>(f); }

TEST(Cryptomatte, HashesMatchTheSpecificationsExample) {
    EXPECT_EQ(cryptomatte::hashName("bunny"), 0x13851a76u);
    EXPECT_EQ(cryptomatte::hashName("default"), 0x42c9679fu);
    EXPECT_EQ(cryptomatte::hashName("bunny_porcelain_mat"), 0xb24b26d4u);
    EXPECT_EQ(cryptomatte::hexBits(cryptomatte::idOf("bunny")), "13851a76");
    // uint32_to_float32 clamps the exponent to [1, 254]: no denormal, inf, NaN.
    EXPECT_EQ(bitsOf(cryptomatte::idFromHash(0x00000001u)), 0x00800001u);
    EXPECT_EQ(bitsOf(cryptomatte::idFromHash(0xFF800000u)), 0xFF000000u);
    EXPECT_EQ(bitsOf(cryptomatte::idFromHash(0x7FFFFFFFu)), 0x7F7FFFFFu);
    EXPECT_EQ(bitsOf(cryptomatte::idFromHash(0x3F800000u)), 0x3F800000u);  // unchanged
    const nlohmann::json m = nlohmann::json::parse(cryptomatte::manifest({"bunny", "default"}));
    EXPECT_EQ(m, (nlohmann::json{{"bunny", "13851a76"}, {"default", "42c9679f"}}));
}

// What any EXR reader gets: channel names and types, attributes, alpha as
// coverage, the finite background depth, the Cryptomatte layers.
TEST(Exr, ForeignReaderSeesChannelsAttributesCoverageAndCryptomatte) {
    ExrDir dir;
    const Rendered r = renderTestScene();
    const std::string path = dir.file("render.exr");
    writeFrame(r.frame, path, r.info);

    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec spec = in->spec();
    const std::vector<std::string> expected = {"R",
                                               "G",
                                               "B",
                                               "A",
                                               "Z",
                                               "N.X",
                                               "N.Y",
                                               "N.Z",
                                               "id.object",
                                               "id.primitive",
                                               "id.material",
                                               "CryptoObject00.R",
                                               "CryptoObject00.G",
                                               "CryptoObject00.B",
                                               "CryptoObject00.A",
                                               "CryptoMaterial00.R",
                                               "CryptoMaterial00.G",
                                               "CryptoMaterial00.B",
                                               "CryptoMaterial00.A"};
    std::vector<std::string> names = spec.channelnames;
    std::sort(names.begin(), names.end());
    std::vector<std::string> sorted = expected;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(names, sorted);
    for (int c = 0; c < spec.nchannels; ++c) {
        const bool id = spec.channelnames[c].rfind("id.", 0) == 0;
        EXPECT_EQ(spec.channelformat(c), id ? OIIO::TypeUInt32 : OIIO::TypeFloat)
            << spec.channelnames[c];
    }

    EXPECT_TRUE(std::regex_match(std::string(spec.get_string_attribute("Software")),
                                 std::regex("shadediff [0-9]+\\.[0-9]+\\.[0-9]+")))
        << spec.get_string_attribute("Software");
    EXPECT_EQ(spec.get_string_attribute("shadediff/renderer"), "raytrace");
    EXPECT_EQ(spec.get_string_attribute("shadediff/shading"), "phong");
    EXPECT_EQ(spec.get_string_attribute("shadediff/reflection"), "blinn-phong");
    EXPECT_EQ(spec.get_string_attribute("shadediff/scene"), "exr-test");
    EXPECT_TRUE(
        std::regex_match(std::string(spec.get_string_attribute("shadediff/sceneFingerprint")),
                         std::regex("[0-9a-f]{16}")));
    EXPECT_EQ(spec.get_float_attribute("shadediff/backgroundDepth"), 1e10f);

    // Cryptomatte metadata, keyed by the first 7 hex digits of the layer's hash.
    for (const auto& [type, key, known] :
         {std::tuple{"CryptoObject", "3ae39a5", std::string("\"bunny\":\"13851a76\"")},
          std::tuple{"CryptoMaterial", "be359d6",
                     std::string("\"bunny_porcelain_mat\":\"b24b26d4\"")}}) {
        const std::string prefix = std::string("cryptomatte/") + key + "/";
        EXPECT_EQ(spec.get_string_attribute(prefix + "name"), type);
        EXPECT_EQ(spec.get_string_attribute(prefix + "hash"), "MurmurHash3_32");
        EXPECT_EQ(spec.get_string_attribute(prefix + "conversion"), "uint32_to_float32");
        const std::string manifest(spec.get_string_attribute(prefix + "manifest"));
        EXPECT_NE(manifest.find(known), std::string::npos) << manifest;
    }

    // Pixels, every channel as float (the ids' exact values are read below).
    std::vector<float> px(spec.image_pixels() * spec.nchannels);
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, px.data()));
    auto at = [&](std::size_t i, const char* name) {
        return px[i * spec.nchannels + spec.channelindex(name)];
    };
    std::size_t hits[2] = {0, 0}, background = 0;
    for (std::size_t i = 0; i < r.frame.pixelCount(); ++i) {
        const std::uint32_t object = r.frame.objectId[i];
        if (object == kNoHit) {
            ++background;
            EXPECT_EQ(at(i, "A"), 0.0f) << i;
            EXPECT_EQ(at(i, "Z"), 1e10f) << i;
            EXPECT_EQ(at(i, "CryptoObject00.R"), 0.0f);
            EXPECT_EQ(at(i, "CryptoObject00.G"), 0.0f);
            continue;
        }
        ASSERT_LT(object, 2u);
        ++hits[object];
        EXPECT_EQ(at(i, "A"), 1.0f) << i;
        EXPECT_TRUE(std::isfinite(at(i, "Z")) && at(i, "Z") > 0.0f && at(i, "Z") < 10.0f);
        // Rank 0: the object's id with full coverage; rank 1 empty.
        const char* objectName = object == 0 ? "bunny" : "default";
        EXPECT_EQ(bitsOf(at(i, "CryptoObject00.R")), cryptomatte::hashName(objectName));
        EXPECT_EQ(at(i, "CryptoObject00.G"), 1.0f);
        EXPECT_EQ(at(i, "CryptoObject00.B"), 0.0f);
        EXPECT_EQ(at(i, "CryptoObject00.A"), 0.0f);
        const char* materialName = object == 0 ? "bunny_porcelain_mat" : "default";
        EXPECT_EQ(bitsOf(at(i, "CryptoMaterial00.R")), cryptomatte::hashName(materialName));
        EXPECT_EQ(at(i, "CryptoMaterial00.G"), 1.0f);
    }
    EXPECT_GT(hits[0], 10u);
    EXPECT_GT(hits[1], 10u);
    EXPECT_GT(background, 100u);
    // The spec's known value, straight from the pixel: "bunny" is 0x13851a76.
    for (std::size_t i = 0; i < r.frame.pixelCount(); ++i)
        if (r.frame.objectId[i] == 0) {
            EXPECT_EQ(bitsOf(at(i, "CryptoObject00.R")), 0x13851a76u);
            EXPECT_EQ(bitsOf(at(i, "CryptoMaterial00.R")), 0xb24b26d4u);
            break;
        }

    // The exact ids, in their own type.
    std::vector<std::uint32_t> materialIds(spec.image_pixels());
    const int mat = spec.channelindex("id.material");
    ASSERT_TRUE(in->read_image(0, 0, mat, mat + 1, OIIO::TypeUInt32, materialIds.data()));
    for (std::size_t i = 0; i < r.frame.pixelCount(); ++i) {
        const std::uint32_t object = r.frame.objectId[i];
        const std::uint32_t want =
            object == kNoHit ? kNoHit : r.scene.objects[object].mesh.materials[0];
        EXPECT_EQ(materialIds[i], want) << i;
    }
}

// The standard camera attributes, applied as Imath does (row vector times a
// row-major matrix, then the w divide), reproduce the renderer's projection.
TEST(Exr, WorldToNdcAndWorldToCameraReproduceTheView) {
    ExrDir dir;
    const Rendered r = renderTestScene();
    const std::string path = dir.file("camera.exr");
    writeFrame(r.frame, path, r.info);
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ParamValue* toNdc = in->spec().find_attribute("worldToNDC", OIIO::TypeMatrix44);
    const OIIO::ParamValue* toCamera =
        in->spec().find_attribute("worldtocamera", OIIO::TypeMatrix44);
    ASSERT_TRUE(toNdc && toCamera);
    auto rowTimes = [](const OIIO::ParamValue* m, const glm::vec3& p) {
        const float* a = static_cast<const float*>(m->data());  // a[row * 4 + column]
        glm::vec4 out(0.0f);
        const float v[4] = {p.x, p.y, p.z, 1.0f};
        for (int col = 0; col < 4; ++col)
            for (int row = 0; row < 4; ++row) out[col] += v[row] * a[row * 4 + col];
        return out;
    };
    const CameraModel camera = makeCameraModel(r.scene.camera, r.frame.width, r.frame.height);
    for (const glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(-1.2f, 0.3f, 0.5f),
                              glm::vec3(1.5f, -0.7f, -2.0f), glm::vec3(0.2f, 1.0f, 3.0f)}) {
        const glm::vec4 ndc = rowTimes(toNdc, p);
        const glm::vec2 pixel = camera.project(p);  // continuous pixel coordinates
        EXPECT_NEAR(ndc.x / ndc.w, pixel.x / r.frame.width, 1e-5f);
        EXPECT_NEAR(ndc.y / ndc.w, pixel.y / r.frame.height, 1e-5f);
        const glm::vec4 c = rowTimes(toCamera, p);
        EXPECT_NEAR(c.z, camera.viewDepth(p), 1e-4f) << "+z looks forward";
        EXPECT_NEAR(c.w, 1.0f, 1e-6f);
    }
    // The target projects to the image centre; +x in camera space is right.
    const glm::vec4 centre = rowTimes(toNdc, r.scene.camera.target);
    EXPECT_NEAR(centre.x / centre.w, 0.5f, 1e-6f);
    EXPECT_NEAR(centre.y / centre.w, 0.5f, 1e-6f);
    EXPECT_GT(rowTimes(toCamera, glm::vec3(1, 0, 0)).x, rowTimes(toCamera, glm::vec3(0)).x);
    EXPECT_GT(rowTimes(toCamera, glm::vec3(0, 1, 0)).y, rowTimes(toCamera, glm::vec3(0)).y);
}

TEST(Exr, ReadFrameReadsTheInfoBackAndRestoresInfiniteDepth) {
    ExrDir dir;
    const Rendered r = renderTestScene();
    const std::string path = dir.file("back.exr");
    writeFrame(r.frame, path, r.info);
    FrameInfo back;
    const Frame g = readFrame(path, &back);
    EXPECT_EQ(back.renderer, "raytrace");
    EXPECT_EQ(back.shading, r.info.shading);
    EXPECT_EQ(back.reflection, r.info.reflection);
    EXPECT_EQ(back.sceneName, "exr-test");
    EXPECT_EQ(back.sceneFingerprint, r.info.sceneFingerprint);
    EXPECT_EQ(back.software.rfind("shadediff ", 0), 0u);
    EXPECT_TRUE(back.hasCamera);
    EXPECT_EQ(back.cameraFromWorld, r.info.cameraFromWorld);
    EXPECT_EQ(back.ndcFromWorld, r.info.ndcFromWorld);
    EXPECT_EQ(back.objectNames, (std::vector<std::string>{"bunny", "default"}));
    EXPECT_EQ(back.materialNames, r.info.materialNames);
    EXPECT_EQ(back.materialId, r.info.materialId);
    ASSERT_EQ(g.pixelCount(), r.frame.pixelCount());
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const bool hit = r.frame.objectId[i] != kNoHit;
        EXPECT_EQ(g.rgba[i].a, hit ? 1.0f : 0.0f) << "alpha is coverage";
        EXPECT_EQ(glm::vec3(g.rgba[i]), glm::vec3(r.frame.rgba[i]));
        EXPECT_EQ(g.depth[i], r.frame.depth[i]) << "background +inf again";
        EXPECT_EQ(g.objectId[i], r.frame.objectId[i]);
    }
    // A frame whose alpha already says something is written as it is.
    Frame own = r.frame;
    for (glm::vec4& p : own.rgba) p.a = 0.25f;
    writeFrame(own, path);
    FrameInfo none;
    const Frame h = readFrame(path, &none);
    for (const glm::vec4& p : h.rgba) ASSERT_EQ(p.a, 0.25f);
    EXPECT_TRUE(none.renderer.empty());
    EXPECT_FALSE(none.hasCamera);
    EXPECT_TRUE(none.materialId.empty());
    EXPECT_EQ(none.software.rfind("shadediff ", 0), 0u) << "Software is always written";
}

// Material per pixel from (object, primitive): in `exact` the primitive ids
// of a sphere are surface pieces (0), not triangles; the material is still
// the sphere's.
TEST(Exr, DescribeFrameGivesEachPixelItsMaterialInEveryMode) {
    const Scene scene = loadSceneFromText("exr-test.json", kSceneText);
    for (const Shading mode : {Shading::Flat, Shading::Phong, Shading::Exact}) {
        SCOPED_TRACE(toString(mode));
        raytrace::Options options;
        options.render = scene.render;
        options.render.shading = mode;
        const Frame frame = raytrace::render(scene, options);
        const FrameInfo info = describeFrame(scene, options.render, "raytrace", frame);
        EXPECT_EQ(info.shading, toString(mode));
        ASSERT_EQ(info.materialId.size(), frame.pixelCount());
        std::size_t hits = 0;
        for (std::size_t i = 0; i < frame.pixelCount(); ++i) {
            const std::uint32_t o = frame.objectId[i];
            if (o == kNoHit) {
                EXPECT_EQ(info.materialId[i], kNoHit);
                continue;
            }
            ++hits;
            EXPECT_EQ(info.materialNames.at(info.materialId[i]),
                      o == 0 ? "bunny_porcelain_mat" : "default");
        }
        EXPECT_GT(hits, 20u);
    }
}

// What the people who asked for this run: oiiotool lists the layers and
// attributes, and idiff gives finite errors where silhouettes differ (with
// +inf depth it printed "Mean error = inf").
TEST(Exr, OiiotoolAndIdiffReadIt) {
    if (shell("command -v oiiotool && command -v idiff").code != 0)
        GTEST_SKIP() << "oiiotool or idiff is not installed (scripts/setup installs them)";
    ExrDir dir;
    Rendered r = renderTestScene();
    const std::string a = dir.file("a.exr"), b = dir.file("b.exr");
    writeFrame(r.frame, a, r.info);
    // The same view with the right sphere moved: silhouettes differ.
    Scene moved = loadSceneFromText(
        "moved.json", std::regex_replace(std::string(kSceneText), std::regex("\\[1\\.2, 0, 0\\]"),
                                         "[1.5, 0.2, 0]"));
    raytrace::Options options;
    options.render = moved.render;
    const Frame other = raytrace::render(moved, options);
    writeFrame(other, b, describeFrame(moved, moved.render, "raytrace", other));

    const auto info = shell("oiiotool --info -v " + a);
    ASSERT_EQ(info.code, 0) << info.out;
    for (const char* text :
         {"CryptoObject00.R", "CryptoMaterial00.A", "id.material", "worldToCamera", "worldToNDC",
          "shadediff/renderer: \"raytrace\"", "cryptomatte/3ae39a5/name: \"CryptoObject\"",
          "shadediff/backgroundDepth: 1e+10"})
        EXPECT_NE(info.out.find(text), std::string::npos) << text << "\n" << info.out;

    const auto diff = shell("idiff " + a + " " + b);
    EXPECT_EQ(diff.code, 2) << diff.out;  // FAILURE: they differ
    EXPECT_NE(diff.out.find("Mean error = "), std::string::npos) << diff.out;
    EXPECT_EQ(diff.out.find("inf"), std::string::npos) << diff.out;
    EXPECT_EQ(diff.out.find("nan"), std::string::npos) << diff.out;
}

}  // namespace
}  // namespace shadediff
