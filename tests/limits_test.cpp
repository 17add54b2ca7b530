// Resource limits (issue 7): image pixels and estimated memory, checked by
// the scene loader before anything large is allocated, overridable through
// LoadOptions and the environment (docs/scene-format.md, "Limits").
#include <gtest/gtest.h>

#include <cstdlib>

#include "src/load/scene_loader.h"
#include "src/util/memory.h"

namespace shadediff {
namespace {

// The error loadSceneFromText throws for `text`, or a failure when none.
Error loadError(const std::string& text, const LoadOptions& options = {}) {
    try {
        loadSceneFromText("limits.json", text, options);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "loaded: " << text;
    return Error(ExitCode::Success, "");
}

TEST(Limits, ImagePixelsAreLimitedAndTheLimitCanBeRaised) {
    const std::string text = R"({
  "image": {"width": 20000, "height": 20000},
  "objects": []
})";
    Error e = loadError(text);
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 22);
    EXPECT_EQ(e.message(),
              "/image/width: 20000 x 20000 = 400000000 pixels is more than the limit of "
              "268435456 pixels (16384 x 16384); set SHADEDIFF_MAX_IMAGE_PIXELS to raise it");
    // Raised, the image passes the pixel limit; the memory estimate (250
    // bytes a pixel: 93 GiB) still applies, here set to 100 GiB.
    LoadOptions raised;
    raised.maxImagePixels = 400000000;
    raised.maxMemoryBytes = std::uint64_t(100) << 30;
    Scene s = loadSceneFromText("limits.json", text, raised);
    EXPECT_EQ(s.image.width, 20000);
    // Lowered: 512 x 512 by default, pointed at where the file sets the size,
    // or at the top level when it does not.
    LoadOptions lowered;
    lowered.maxImagePixels = 1000;
    e = loadError(R"({"image": {"height": 100}, "objects": []})", lowered);
    EXPECT_EQ(e.message(),
              "/image/height: 512 x 100 = 51200 pixels is more than the limit of 1000 pixels; "
              "set SHADEDIFF_MAX_IMAGE_PIXELS to raise it");
    e = loadError(R"({"objects": []})", lowered);
    EXPECT_EQ(e.message().rfind("the top level: 512 x 512 = 262144 pixels", 0), 0u) << e.message();
}

TEST(Limits, AnImageTooLargeForMemoryIsRefusedBeforeRendering) {
    LoadOptions o;
    o.maxImagePixels = std::uint64_t(1) << 40;
    o.maxMemoryBytes = std::uint64_t(1) << 30;  // 1 GiB: 4096 x 4096 needs 3.9 GiB
    Error e = loadError(R"({"image": {"width": 4096, "height": 4096}, "objects": []})", o);
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_EQ(e.message(),
              "/image/width: a 4096 x 4096 image needs about 3.91 GiB (250 bytes a pixel, either "
              "renderer), more than the limit of 1 GiB; set SHADEDIFF_MAX_MEMORY (bytes, e.g. "
              "64G) to change the limit");
}

TEST(Limits, TessellationBeyondTheMemoryLimitIsABadInputBeforeAllocating) {
    // 2 x 8192 x 4095 = 67,092,480 triangles: under the per-object cap
    // (2^26), but about 12.5 GiB at 200 bytes a triangle. With the limit at
    // 64 MiB the loader refuses it at once; the test allocates nothing large
    // and so cannot run the machine out of memory.
    LoadOptions o;
    o.maxMemoryBytes = std::uint64_t(64) << 20;
    const std::string text = R"({
  "image": {"width": 16, "height": 16},
  "objects": [
    {"type": "cube"},
    {"type": "sphere", "segments": 8192, "rings": 4096}
  ]
})";
    Error e = loadError(text, o);
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_EQ(e.where().line, 5);
    EXPECT_EQ(e.message(),
              "/objects/1: this object's 67092480 triangles would bring the scene to 67092492 "
              "triangles and about 12.5 GiB (200 bytes a triangle and 250 a pixel, either "
              "renderer), more than the limit of 64 MiB; set SHADEDIFF_MAX_MEMORY (bytes, e.g. "
              "64G) to change the limit, or lower the tessellation");
    // The tessellation knob counts: 1/64 of the segments and rings (~16,000
    // triangles, 3 MiB) fits.
    o.tessellation = 1.0 / 64;
    Scene s = loadSceneFromText("limits.json", text, o);
    EXPECT_EQ(s.objects[1].mesh.triangles.size(), 2u * 128 * 63);
    // Objects add up: each sphere alone fits in 64 MiB, the third does not.
    o.tessellation = 1;
    e = loadError(R"({
  "image": {"width": 16, "height": 16},
  "objects": [
    {"type": "sphere", "segments": 256, "rings": 256},
    {"type": "sphere", "segments": 256, "rings": 256},
    {"type": "sphere", "segments": 256, "rings": 256}
  ]
})",
                  o);
    EXPECT_EQ(e.message().rfind("/objects/2: this object's 130560 triangles would bring the "
                                "scene to 391680 triangles and about 74.8 MiB",
                                0),
              0u)
        << e.message();
}

TEST(Limits, AnObjIsCheckedFromItsFaceCountBeforeItIsParsed) {
    // The Cornell box OBJ: 36 triangles at 400 bytes each (an OBJ also holds
    // its text and tinyobjloader's arrays while loading) is 14,400 bytes.
    LoadOptions o;
    o.maxMemoryBytes = 10000;
    Error e = loadError(
        R"({"image": {"width": 1, "height": 1},
  "objects": [{"type": "mesh", "file": "builtin:models/cornell-box.obj"}]})",
        o);
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_NE(e.message().find("/objects/0/file: this object's "), std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("(400 bytes a triangle"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("more than the limit of 9.77 KiB"), std::string::npos)
        << e.message();
}

TEST(Limits, TheDefaultMemoryLimitIsWhatTheMachineHasAvailable) {
    const std::uint64_t available = availableMemoryBytes();
    EXPECT_GT(available, std::uint64_t(16) << 20) << "MemAvailable under 16 MiB?";
    // The largest image the schema admits, 2^20 x 2^20 pixels (250 TiB at 250
    // bytes a pixel), with the pixel limit out of the way: refused by the
    // default memory limit before anything is allocated.
    LoadOptions o;
    o.maxImagePixels = std::uint64_t(1) << 40;
    Error e = loadError(R"({"image": {"width": 1048576, "height": 1048576}, "objects": []})", o);
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_EQ(e.message().rfind("/image/width: a 1048576 x 1048576 image needs about 250 TiB", 0),
              0u)
        << e.message();
    EXPECT_NE(e.message().find("more than the memory available, "), std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("set SHADEDIFF_MAX_MEMORY (bytes, e.g. 64G) to allow more"),
              std::string::npos);
}

TEST(Limits, TheEnvironmentOverridesTheDefaults) {
    ::unsetenv("SHADEDIFF_MAX_IMAGE_PIXELS");
    ::unsetenv("SHADEDIFF_MAX_MEMORY");
    LoadOptions d = withEnvironmentLimits();
    EXPECT_EQ(d.maxImagePixels, kDefaultMaxImagePixels);
    EXPECT_EQ(d.maxMemoryBytes, 0u);
    ::setenv("SHADEDIFF_MAX_IMAGE_PIXELS", "1000000000", 1);
    ::setenv("SHADEDIFF_MAX_MEMORY", "64M", 1);
    LoadOptions base;
    base.tessellation = 2;
    LoadOptions e = withEnvironmentLimits(base);
    EXPECT_EQ(e.maxImagePixels, 1000000000u);
    EXPECT_EQ(e.maxMemoryBytes, std::uint64_t(64) << 20);
    EXPECT_EQ(e.tessellation, 2);
    for (const char* value : {"12345", "3K", "2G", "1TiB", "0"}) {
        ::setenv("SHADEDIFF_MAX_MEMORY", value, 1);
        EXPECT_NO_THROW(withEnvironmentLimits()) << value;
    }
    EXPECT_EQ(withEnvironmentLimits().maxMemoryBytes, 0u);  // "0": the memory available
    for (const char* value : {"lots", "-5", "1.5G", "64X", "99999999999999999999"}) {
        ::setenv("SHADEDIFF_MAX_MEMORY", value, 1);
        try {
            withEnvironmentLimits();
            ADD_FAILURE() << "accepted SHADEDIFF_MAX_MEMORY=" << value;
        } catch (const Error& err) {
            EXPECT_EQ(err.code(), ExitCode::Usage);
            EXPECT_EQ(err.message().rfind("SHADEDIFF_MAX_MEMORY=\"" + std::string(value) + "\"", 0),
                      0u)
                << err.message();
        }
    }
    ::setenv("SHADEDIFF_MAX_MEMORY", "1", 1);
    ::setenv("SHADEDIFF_MAX_IMAGE_PIXELS", "0", 1);
    EXPECT_THROW(withEnvironmentLimits(), Error);
    ::unsetenv("SHADEDIFF_MAX_IMAGE_PIXELS");
    ::unsetenv("SHADEDIFF_MAX_MEMORY");
}

}  // namespace
}  // namespace shadediff
