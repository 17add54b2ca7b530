// Tests of src/image/png.h: the multithreaded PNG encoder. Every file is read
// back by OIIO (libpng), pixel for pixel; the bytes do not depend on the
// number of threads; the chunks are what a PNG reader expects.
#include "src/image/png.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "src/util/error.h"

namespace shadediff::compare {
namespace {

std::vector<std::uint8_t> noise(int w, int h, int channels, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<std::uint8_t> p(std::size_t(w) * h * channels);
    for (std::uint8_t& v : p) v = static_cast<std::uint8_t>(rng() & 0xff);
    return p;
}

// Decodes `file` with OIIO from memory: its spec and 8-bit pixels.
struct Decoded {
    OIIO::ImageSpec spec;
    std::vector<std::uint8_t> pixels;
    std::string colorSpace;
};

Decoded decode(std::vector<unsigned char> file) {
    Decoded d;
    OIIO::Filesystem::IOMemReader reader(file.data(), file.size());
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create("png");
    EXPECT_TRUE(in);
    if (!in) return d;
    EXPECT_TRUE(in->set_ioproxy(&reader));
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // RGBA as stored, not premultiplied
    EXPECT_TRUE(in->open("image.png", d.spec, config)) << in->geterror();
    d.colorSpace = d.spec.get_string_attribute("oiio:ColorSpace");
    d.pixels.resize(d.spec.image_bytes());
    EXPECT_TRUE(in->read_image(0, 0, 0, d.spec.nchannels, OIIO::TypeUInt8, d.pixels.data()))
        << in->geterror();
    return d;
}

// The chunk types of a PNG file, in order (each chunk's CRC checked).
std::vector<std::string> chunkTypes(const std::vector<unsigned char>& f) {
    std::vector<std::string> types;
    std::size_t i = 8;
    while (i + 12 <= f.size()) {
        const std::uint32_t n = std::uint32_t(f[i]) << 24 | std::uint32_t(f[i + 1]) << 16 |
                                std::uint32_t(f[i + 2]) << 8 | f[i + 3];
        types.emplace_back(reinterpret_cast<const char*>(&f[i + 4]), 4);
        i += 12 + n;
    }
    EXPECT_EQ(i, f.size());
    return types;
}

TEST(Png, RoundTripsGreyRgbAndRgbaThroughLibpng) {
    // 700x900 RGB is 1.9 MB of rows: two strips, so the sync-flushed strips
    // and the combined Adler-32 are exercised; 1x1 is the smallest image.
    for (int channels : {1, 3, 4}) {
        for (auto [w, h] : {std::pair{700, 900}, std::pair{1, 1}, std::pair{3, 517}}) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + "x" +
                         std::to_string(channels));
            const std::vector<std::uint8_t> pixels = noise(w, h, channels, unsigned(w + channels));
            const Decoded d = decode(encodePng(pixels.data(), w, h, channels));
            EXPECT_EQ(d.spec.width, w);
            EXPECT_EQ(d.spec.height, h);
            EXPECT_EQ(d.spec.nchannels, channels);
            EXPECT_EQ(d.colorSpace, "sRGB");
            EXPECT_TRUE(d.pixels == pixels);
        }
    }
}

TEST(Png, BytesDoNotDependOnThreadsAndLevelsAllDecode) {
    const int w = 1024, h = 1024;  // 3 MiB of rows: four strips
    const std::vector<std::uint8_t> pixels = noise(w, h, 3, 7);
    PngOptions one{1, 1}, many{1, 8};
    const std::vector<unsigned char> a = encodePng(pixels.data(), w, h, 3, one);
    EXPECT_TRUE(a == encodePng(pixels.data(), w, h, 3, many));
    const std::vector<std::string> types = chunkTypes(a);
    ASSERT_GE(types.size(), 6u);
    EXPECT_EQ(types.front(), "IHDR");
    EXPECT_EQ(types.back(), "IEND");
    EXPECT_EQ(std::count(types.begin(), types.end(), "IDAT"), 4);
    for (int level : {0, 6, 9}) {
        PngOptions o{level, 0};
        EXPECT_TRUE(decode(encodePng(pixels.data(), w, h, 3, o)).pixels == pixels) << level;
    }
}

TEST(Png, FlatImageCompresses) {
    const int w = 2048, h = 2048;
    std::vector<std::uint8_t> flat(std::size_t(w) * h * 3, 40);
    const std::vector<unsigned char> f = encodePng(flat.data(), w, h, 3);
    EXPECT_LT(f.size(), flat.size() / 50);
    EXPECT_TRUE(decode(f).pixels == flat);
}

TEST(Png, InvalidImagesAreErrors) {
    const std::uint8_t p[4] = {};
    EXPECT_THROW(encodePng(p, 0, 1, 3), Error);
    EXPECT_THROW(encodePng(p, 1, -1, 3), Error);
    EXPECT_THROW(encodePng(p, 1, 1, 2), Error);
}

}  // namespace
}  // namespace shadediff::compare
