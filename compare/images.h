// Pictures of a comparison, for eyes: the error heatmap with its scale bar,
// reference | test | heatmap side by side, and the attribution map with its
// legend. Each is rendered into plain 8-bit data first (so the report can
// place them) and written with writeImage. The colour maps are OIIO's
// ImageBufAlgo::color_map, sampled at build time (compare/colormaps.h); the
// captions are drawn as ImageBufAlgo::render_text draws them, with FreeType
// and the DejaVuSans font (Debian fonts-dejavu-core; compare/text.h).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "src/image/frame.h"

namespace shadediff::compare {

// A line of text drawn into a picture, kept for checks
// (tests/pictures_test.cpp): its ink, and the columns its layout fitted it
// to, in image pixels, [x0, x1) x [y0, y1).
struct TextBox {
    std::string text;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the ink (compare/text.h's extent)
    int slotX0 = 0, slotX1 = 0;          // the columns it was given
};

// An 8-bit RGB image, sRGB-encoded, row 0 at the top.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> pixels;  // width*height*3: R G B, row-major
    std::vector<TextBox> texts;        // every line of text drawn into it, in order

    using Colour = std::array<std::uint8_t, 3>;
    Colour at(int x, int y) const {
        const std::size_t i = (std::size_t(y) * width + x) * 3;
        return {pixels[i], pixels[i + 1], pixels[i + 2]};
    }
};

enum class Colormap { Magma, Viridis, Turbo };
const char* toString(Colormap m);  // "magma", "viridis", "turbo"

struct HeatmapOptions {
    Colormap colormap = Colormap::Magma;  // for the unsigned map
    // false: the pixel error (max channel |test - ref|) on `colormap`, 0 at the bottom.
    // true: the luminance error Y(test) - Y(ref) on a diverging blue-grey-red map
    // (Moreland's cool-warm): blue where the test is darker, red where it is brighter.
    bool signedMap = false;
    // The error at the top of the map (and -scale at the bottom of the signed
    // map), linear units; larger errors saturate. 0: automatic, see heatmapScale.
    double scale = 0;
    int threads = 0;  // 0: all cores
    // Empty, or one byte per pixel: where 0 (not compared), the heatmap
    // shows kMaskedColour.
    std::span<const std::uint8_t> mask;
};

// The scale a heatmap uses: options.scale when > 0; else the p99.9 of the
// mapped error (pixel error, or |luminance error| when signed), or the
// maximum when that is 0, rounded up to 1, 2 or 5 times a power of ten;
// 1 when the frames do not differ.
double heatmapScale(const CompareResult& result, const HeatmapOptions& options);

// The colour the heatmap gives to t in [0, 1] (0: no error; signed maps: 0.5
// is no error, 0 is -scale, 1 is +scale). Pixels that are not finite are
// kNonFiniteColour.
RgbImage::Colour heatmapColour(const HeatmapOptions& options, double t);
inline constexpr RgbImage::Colour kNonFiniteColour = {0, 255, 255};
inline constexpr RgbImage::Colour kMaskedColour = {24, 24, 24};  // the heatmap's grey

// Where renderHeatmap puts things, for a frame of `width` x `height`.
struct HeatmapLayout {
    int width = 0, height = 0;  // the whole image
    int fontSize = 0;           // pixels
    int barX = 0, barY = 0;     // top-left of the colour bar
    int barWidth = 0, barHeight = 0;
};
HeatmapLayout heatmapLayout(int width, int height);

// The heatmap of `test` against `ref`: the colour-mapped error in the
// top-left width x height pixels, then the scale bar (the colours from 0 to
// scale, with labelled ticks in linear error units) and a caption. The image
// is at least 320 pixels wide so the labels fit. `result` must be
// compareFrames' result for the same frames.
RgbImage renderHeatmap(const Frame& ref, const Frame& test, const CompareResult& result,
                       const HeatmapOptions& options);

// The colour-mapped error alone, at the frames' size (compare --heatmap):
// pixel (x, y) is the error of pixel (x, y).
RgbImage renderErrorMap(const Frame& ref, const Frame& test, const CompareResult& result,
                        const HeatmapOptions& options);

// renderHeatmap's scale bar, labels and caption alone, `width` pixels wide
// (at least 320), for renderErrorMap's picture (compare --scale-bar).
RgbImage renderScaleBar(const CompareResult& result, const HeatmapOptions& options, int width);

struct SideBySideOptions {
    int maxPanelWidth = 1024;  // panels wider than this are scaled down (OIIO resize)
};

// reference | test | heatmap with captions, the heatmap's scale bar, and a
// line of summary figures. Reference and test are shown sRGB-encoded,
// clamped to [0, 1]. The bar is as wide as the heatmap's (at least 308
// pixels, so its labels fit): the image is wider than the panels where
// they are narrower. Captions too long for their panel at 8 pixels wrap.
RgbImage renderSideBySide(const Frame& ref, const Frame& test, const CompareResult& result,
                          const HeatmapOptions& options, const SideBySideOptions& layout = {});

// One cell of renderPanelGrid: a picture and the caption above it.
struct Panel {
    RgbImage image;  // 8-bit sRGB, shown at its size; may be empty (0 x 0): the caption alone
    // Lines above the picture, each shrunk to fit the cell (down to 8 pixels), then wrapped.
    std::vector<std::string> caption;
};

// Panels in rows of `columns` (left to right, then top to bottom) on the
// heatmap's grey: each cell as wide as the widest picture (at least 16
// pixels), each row as tall as its tallest caption and picture, the pictures
// at their top-left. The font is the side by side's (cell width / 40, 12 to
// 32 pixels). The bytes depend on the panels alone. Throws Error(Usage) for
// columns < 1.
RgbImage renderPanelGrid(const std::vector<Panel>& panels, int columns);

// A frame's colour at its size, sRGB-encoded and clamped to [0, 1] (alpha
// dropped): how reference and test panels are shown.
RgbImage frameToRgb(const Frame& frame, int threads = 0);

// The colour of each cause in the attribution map.
RgbImage::Colour causeColour(Cause c);

// The cause of every pixel as a categorical colour, and below it a legend
// with each cause's colour, name, pixel count and percentage.
RgbImage renderAttributionMap(const Frame& ref, const Frame& test, const CompareResult& result,
                              const CompareOptions& options);

// Writes an image by extension: .png (recommended), .jpg, .jpeg, .tif,
// .tiff, .bmp, through writeOutput (src/util/files.h): links written through,
// FIFOs and devices written directly, regular files replaced atomically.
// Throws Error(BadInput) "cannot write PATH: reason".
void writeImage(const RgbImage& image, const std::string& path);

// Throws what writeImage would for a bad extension or a missing directory,
// before any work is done.
void checkImagePath(const std::string& path);

}  // namespace shadediff::compare
