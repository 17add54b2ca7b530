// compare/text.h and compare/colormaps.h against what they stand in for:
// OIIO's ImageBufAlgo::text_size / render_text and color_map, called here.
// The pictures must be the same bytes with either.
#include "compare/text.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "compare/colormap_sampling.h"
#include "compare/colormaps.h"
#include "src/util/error.h"

namespace shadediff::compare {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

constexpr float kColour[3] = {0.92f, 0.92f, 0.4f};

// A background that is not flat, so a wrong blend or offset shows.
RgbImage noise(int w, int h, unsigned seed) {
    RgbImage image;
    image.width = w;
    image.height = h;
    image.pixels.resize(std::size_t(w) * h * 3);
    std::mt19937 rng(seed);
    for (std::uint8_t& p : image.pixels) p = std::uint8_t(rng() & 0xFF);
    return image;
}

const std::vector<std::string> kLines = {
    "none: no difference   41233 px (23.9%)",        "0",       "+1.5e-05",
    "max over R G B of |test - ref|, linear, magma", "Wj|gyq_",
};

TEST(Text, WidthIsOiiosTextSizeWidth) {
    for (const std::string& line : kLines)
        for (int size : {8, 9, 12, 17, 24, 48}) {
            const OIIO::ROI r = IBA::text_size(line, size, "DejaVuSans");
            ASSERT_TRUE(r.defined());
            EXPECT_EQ(text::width(line, size), r.width()) << line << " at " << size;
        }
    EXPECT_EQ(text::width("", 12), 0);
}

TEST(Text, DrawIsOiiosRenderTextByteForByte) {
    const std::pair<text::Align, IBA::TextAlignX> aligns[] = {
        {text::Align::Left, IBA::TextAlignX::Left},
        {text::Align::Centre, IBA::TextAlignX::Center},
        {text::Align::Right, IBA::TextAlignX::Right}};
    unsigned seed = 1;
    for (const std::string& line : kLines)
        for (int size : {8, 13, 24})
            for (const auto& [ours, theirs] : aligns)
                // Inside, and hanging off the left, right, top and bottom edges.
                for (const auto& [x, y] :
                     {std::pair{160, 40}, std::pair{-7, 30}, std::pair{300, 60}, std::pair{120, 3},
                      std::pair{90, 79}}) {
                    RgbImage a = noise(320, 80, seed++);
                    RgbImage b = a;
                    text::draw(a, x, y, line, size, kColour, ours);
                    OIIO::ImageBuf buf(OIIO::ImageSpec(b.width, b.height, 3, OIIO::TypeUInt8),
                                       b.pixels.data());
                    ASSERT_TRUE(IBA::render_text(buf, x, y, line, size, "DejaVuSans", kColour,
                                                 theirs, IBA::TextAlignY::Baseline));
                    EXPECT_TRUE(a.pixels == b.pixels)
                        << line << " at " << size << ", (" << x << ", " << y << ")";
                }
}

// OIIO 2.4's UTF-8 decoder (Strutil::utf8_to_unicode) makes U+00E9 (e
// acute) ')' and U+20AC (euro) ','; text.h decodes UTF-8 as it is.
TEST(Text, Utf8IsDecodedAsUtf8) {
    EXPECT_NEAR(text::width("\xc3\xa9", 24), text::width("e", 24), 1);  // the same advance
    EXPECT_NE(text::width("t\xc3\xa9t\xc3\xa9", 24), text::width("t)t)", 24));
    EXPECT_NEAR(text::width("\xe2\x82\xac", 24), text::width("0", 24), 3);  // a digit's width
}

TEST(Text, ABrokenUtf8ByteIsDrawnAsAReplacementGlyph) {
    EXPECT_EQ(text::width("a\xff"
                          "b",
                          12),
              text::width("a\xef\xbf\xbd"
                          "b",
                          12));
    EXPECT_EQ(text::width("\xc3", 12), text::width("\xef\xbf\xbd", 12));  // cut short
}

TEST(Colormaps, TheBuiltTablesAreOiiosColourMapsNow) {
    const std::pair<const ColormapTable*, const char*> maps[] = {{&kMagmaTable, "magma"},
                                                                 {&kViridisTable, "viridis"},
                                                                 {&kTurboTable, "turbo"},
                                                                 {&kCoolWarmTable, nullptr}};
    for (const auto& [table, name] : maps) {
        const std::optional<ColormapTable> now = colormap_sampling::sample(name);
        ASSERT_TRUE(now.has_value()) << (name ? name : "cool-warm");
        EXPECT_TRUE(*now == *table) << (name ? name : "cool-warm");
    }
    // The cool-warm map's ends are its first and last knots.
    EXPECT_EQ(kCoolWarmTable[0], (std::array<std::uint8_t, 3>{59, 76, 192}));
    EXPECT_EQ(kCoolWarmTable[kColormapSize - 1], (std::array<std::uint8_t, 3>{180, 4, 38}));
}

}  // namespace
}  // namespace shadediff::compare
