// readFrame's three ways of reading (straight into rgba for R G B [A]
// float files, in native-type chunks for float files with integer ids, and
// the general one) must give the same frames.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "src/image/frame.h"
#include "src/util/error.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;

std::string tempPath(const std::string& name) {
    return (fs::temp_directory_path() /
            ("shadediff-frame-read-" + std::to_string(::getpid()) + "-" + name))
        .string();
}

// Writes a 3x2 EXR with the given channels (float or uint32: OpenEXR has no
// int32); `value(c, i)` gives channel c of pixel i.
template <typename Value>
void writeExr(const std::string& path, const std::vector<std::string>& names,
              const std::vector<OIIO::TypeDesc>& formats, Value value) {
    const int w = 3, h = 2, nch = int(names.size());
    OIIO::ImageSpec spec(w, h, nch, OIIO::TypeFloat);
    spec.channelnames = names;
    spec.channelformats = formats;
    std::vector<unsigned char> data;
    for (int i = 0; i < w * h; ++i)
        for (int c = 0; c < nch; ++c) {
            unsigned char bytes[4];
            if (formats[c] == OIIO::TypeUInt32) {
                const std::uint32_t v = std::uint32_t(value(c, i));
                std::memcpy(bytes, &v, 4);
            } else {
                const float v = float(value(c, i));
                std::memcpy(bytes, &v, 4);
            }
            data.insert(data.end(), bytes, bytes + formats[c].size());
        }
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, spec)) << out->geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeUnknown, data.data())) << out->geterror();
    ASSERT_TRUE(out->close());
}

TEST(FrameRead, FloatChannelsWithUint32IdsInAnyOrder) {
    const std::string path = tempPath("uint32.exr");
    const std::vector<std::string> names = {"id.primitive", "Z", "B", "G", "R", "A", "id.object"};
    const std::vector<OIIO::TypeDesc> formats = {OIIO::TypeUInt32, OIIO::TypeFloat, OIIO::TypeFloat,
                                                 OIIO::TypeFloat,  OIIO::TypeFloat, OIIO::TypeFloat,
                                                 OIIO::TypeUInt32};
    writeExr(path, names, formats, [](int c, int i) -> double {
        if (c == 0) return i == 5 ? 4294967295.0 : 4294967294.0 - i;  // 2^32 - 1: no hit
        if (c == 6) return i;
        return 0.125 * c + i;
    });
    const Frame f = readFrame(path);
    fs::remove(path);
    ASSERT_EQ(f.width, 3);
    ASSERT_TRUE(f.hasIds());
    ASSERT_TRUE(f.hasDepth());
    EXPECT_FALSE(f.hasNormal());
    for (int i = 0; i < 6; ++i) {
        EXPECT_EQ(f.rgba[i],
                  glm::vec4(0.125f * 4 + i, 0.125f * 3 + i, 0.125f * 2 + i, 0.125f * 5 + i))
            << i;
        EXPECT_EQ(f.depth[i], 0.125f + i);
        EXPECT_EQ(f.objectId[i], std::uint32_t(i));
        EXPECT_EQ(f.primitiveId[i], i == 5 ? kNoHit : 4294967294u - std::uint32_t(i));
    }
}

TEST(FrameRead, HalfFloatFilesTakeTheGeneralPath) {
    const std::string path = tempPath("half.exr");
    std::vector<float> values;
    for (int i = 0; i < 6; ++i)
        for (int c = 0; c < 4; ++c) values.push_back(0.25f * c + 0.5f * i);
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, OIIO::ImageSpec(3, 2, 4, OIIO::TypeHalf)));
    ASSERT_TRUE(out->write_image(OIIO::TypeFloat, values.data()));  // converted to half
    ASSERT_TRUE(out->close());
    const Frame f = readFrame(path);
    fs::remove(path);
    for (int i = 0; i < 6; ++i)
        EXPECT_EQ(f.rgba[i],
                  glm::vec4(0.5f * i, 0.25f + 0.5f * i, 0.5f + 0.5f * i, 0.75f + 0.5f * i));
    EXPECT_FALSE(f.hasIds());
}

TEST(FrameRead, RgbFloatFilesGetAlphaOne) {
    const std::string path = tempPath("rgb.exr");
    writeExr(path, {"R", "G", "B"}, std::vector<OIIO::TypeDesc>(3, OIIO::TypeFloat),
             [](int c, int i) { return -2.0 + c + 10.0 * i; });
    const Frame f = readFrame(path);
    fs::remove(path);
    for (int i = 0; i < 6; ++i)
        EXPECT_EQ(f.rgba[i], glm::vec4(-2.0f + 10 * i, -1.0f + 10 * i, 10.0f * i, 1.0f));
}

}  // namespace
}  // namespace shadediff

// fuzz/fuzz_image found that OIIO's PNG reader leaks when libpng's read comes
// up short (a chunk longer than the file); readFrame answers such a file
// before OIIO opens it. The input is the fuzzer's, as it found it.
TEST(FrameRead, PngWithAChunkPastTheEndIsTruncatedNotLeaked) {
    const std::string path = std::string(SHADEDIFF_SOURCE_DIR) +
                             "/tests/fuzz-regressions/image/png-truncated-chunk-oiio-leak.png";
    try {
        shadediff::readFrame(path);
        FAIL() << "read a truncated PNG";
    } catch (const shadediff::Error& e) {
        EXPECT_EQ(e.code(), shadediff::ExitCode::BadInput);
        EXPECT_NE(std::string(e.what()).find("cannot read " + path + ": truncated PNG: chunk"),
                  std::string::npos)
            << e.what();
    }
}
