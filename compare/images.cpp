// Heatmap, side-by-side and attribution pictures.
//
// The colour maps are OIIO's (ImageBufAlgo::color_map, which returns linear
// values for its named maps: they are sRGB-encoded), sampled into
// 1024-entry tables at build time (compare/colormaps.h). Applying a table is
// fused with computing each pixel's error, straight into 8-bit: no float
// error image is ever allocated (on a 4096 x 4096 frame that would be 64 MB
// for the error plus 192 MB for color_map's float RGB result, and
// first-touching memory is what a large comparison spends most of its time
// on). Text is compare/text.h's (FreeType, as OIIO draws it). The heatmap
// and the attribution map need no OIIO call; the side-by-side's scaling
// (ImageBufAlgo::resize) and the other output formats do.
#include "compare/images.h"

#include "compare/colormaps.h"
#include "compare/text.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "src/image/imageio.h"
#include "src/image/png.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/memory.h"
#include "src/util/parallel.h"

namespace shadediff::compare {

const char* toString(Colormap m) {
    switch (m) {
        case Colormap::Magma:
            return "magma";
        case Colormap::Viridis:
            return "viridis";
        case Colormap::Turbo:
            return "turbo";
    }
    return "?";
}

namespace {

using Colour = RgbImage::Colour;

constexpr int kLutSize = kColormapSize;
using Lut = ColormapTable;

constexpr float kTextColour[3] = {0.92f, 0.92f, 0.92f};
constexpr std::uint8_t kHeatmapBackground = 24;      // grey level around the heatmap
constexpr std::uint8_t kAttributionBackground = 48;  // lighter: the "none" swatch is black
constexpr int kMinHeatmapWidth = 320;
constexpr int kMinFont = 8;           // pixels: text shrinks to this before it wraps
constexpr int kMinCaptionWidth = 16;  // a side-by-side caption's least width, pixels
constexpr int kMinAttributionWidth = 420;
constexpr int kPngCompressionLevel = 1;

Error drawError(const std::string& what, const std::string& reason) {
    return Error(ExitCode::RenderFailure, "compare: cannot draw " + what + ": " + reason);
}

const Lut& lutFor(const HeatmapOptions& o) {
    if (o.signedMap) return kCoolWarmTable;
    switch (o.colormap) {
        case Colormap::Viridis:
            return kViridisTable;
        case Colormap::Turbo:
            return kTurboTable;
        case Colormap::Magma:
            break;
    }
    return kMagmaTable;
}

int lutIndex(double t) {
    if (!(t > 0.0)) return 0;
    if (t >= 1.0) return kLutSize - 1;
    return int(std::lround(t * (kLutSize - 1)));
}

// The smallest 1, 2 or 5 times a power of ten that is >= v (v > 0).
double niceCeil(double v) {
    const double p = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= v * (1.0 - 1e-12)) return m * p;
    return 10.0 * p;
}

RgbImage blank(int width, int height, std::uint8_t grey) {
    RgbImage image;
    image.width = width;
    image.height = height;
    const std::size_t bytes = std::size_t(width) * height * 3;
    image.pixels.reserve(bytes);
    adviseHugePages(image.pixels.data(), bytes);
    image.pixels.assign(bytes, grey);
    return image;
}

// Fills [x0, x1) x [y0, y1), clipped to the image.
void fillRect(RgbImage& image, int x0, int y0, int x1, int y1, Colour c) {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0);
    x1 = std::min(x1, image.width), y1 = std::min(y1, image.height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            std::copy(c.begin(), c.end(), &image.pixels[(std::size_t(y) * image.width + x) * 3]);
}

// The largest font size <= fontSize (down to 8 px) at which every line fits
// in maxWidth pixels. A line's width grows about in proportion to the size,
// so the search starts at the proportional guess and steps from there (a
// few measurements per line instead of one per size tried).
int fittingFont(const std::vector<std::string>& lines, int fontSize, int maxWidth) {
    int size = fontSize;
    for (const std::string& line : lines) {
        if (size <= kMinFont) break;
        const int width = text::width(line, size);
        if (width <= maxWidth) continue;
        const int bound = size;  // does not fit
        size = std::clamp(int(double(size) * maxWidth / width), kMinFont, bound - 1);
        while (size > kMinFont && text::width(line, size) > maxWidth) --size;
        while (size + 1 < bound && text::width(line, size + 1) <= maxWidth) ++size;
    }
    return size;
}

// A text fitted to maxWidth pixels: one line at the largest size <=
// fontSize (down to kMinFont) where it fits; where none does, wrapped
// (text::wrap) at kMinFont.
struct Fitted {
    int size = 0;
    std::vector<std::string> lines;
    // Pixels the lines but the first take below it (baseline to baseline).
    int extraHeight() const {
        return lines.size() > 1 ? int(lines.size() - 1) * (size + (size + 3) / 4) : 0;
    }
};
Fitted fitText(const std::string& s, int fontSize, int maxWidth) {
    const int size = fittingFont({s}, fontSize, maxWidth);
    if (text::width(s, size) <= maxWidth) return {size, {s}};
    return {size, text::wrap(s, size, maxWidth)};
}

// Draws fitted lines, the first with its top at y (baseline at 0.8 of the
// size, so lines drawn at the same y align whatever their letters), and
// keeps each line's ink in image.texts. align: the ink starts at x (-1),
// is centred on x (0) or ends at x (1), inside the maxWidth columns it was
// fitted to.
void drawLines(RgbImage& image, int x, int y, const Fitted& t, int maxWidth, int align) {
    const int slotX0 = align < 0 ? x : align == 0 ? x - maxWidth / 2 : x - maxWidth;
    const int pitch = t.size + (t.size + 3) / 4;
    for (std::size_t k = 0; k < t.lines.size(); ++k) {
        const text::Extent ink = text::extent(t.lines[k], t.size);
        if (ink.empty()) continue;
        const int pen = align < 0    ? x - ink.x0
                        : align == 0 ? x - ink.width() / 2 - ink.x0
                                     : x - ink.x1;
        const text::Extent e =
            text::draw(image, pen, y + int(k) * pitch + int(std::lround(0.8 * t.size)), t.lines[k],
                       t.size, kTextColour, text::Align::Left);
        image.texts.push_back({t.lines[k], e.x0, e.y0, e.x1, e.y1, slotX0, slotX0 + maxWidth});
    }
}

// Draws `line` with its top at y, shrinking the font until it fits in
// maxWidth, wrapping it where even kMinFont does not fit.
void drawText(RgbImage& image, int x, int y, const std::string& line, int fontSize, int maxWidth,
              int align = -1) {
    drawLines(image, x, y, fitText(line, fontSize, maxWidth), maxWidth, align);
}

std::string formatValue(double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.3g", v);
    return s;
}

const char* channelName(int c) {
    static const char* names[4] = {"R", "G", "B", "A"};
    return c >= 0 && c < 4 ? names[c] : "?";
}

std::string channelList(int channels) { return channels == 3 ? "R G B" : "R G B A"; }

// The bar, its ticks and labels and a caption, in a box at (x, y) of the given width:
// bar `font` high, ticks, labels, caption. Returns the height used.
int drawScaleBar(RgbImage& image, int x, int y, int width, int font, int margin,
                 const HeatmapOptions& options, double scale, const std::string& caption) {
    const Lut& lut = lutFor(options);
    const int barHeight = font;
    for (int i = 0; i < width; ++i) {
        const double t = width > 1 ? double(i) / double(width - 1) : 0.0;
        const Colour c = lut[lutIndex(t)];
        fillRect(image, x + i, y, x + i + 1, y + barHeight, c);
    }
    const int tick = std::max(2, font / 4);
    const Colour tickColour = {235, 235, 235};
    const int labelsTop = y + barHeight + tick + 2;
    // Each label's columns: ticks are d apart, the end labels run inwards
    // from their ticks and the others are centred, so 2d/3 keeps them apart.
    const int labelWidth = std::max(1, 2 * (width - 1) / 12);
    for (int k = 0; k <= 4; ++k) {
        const double t = k / 4.0;
        const int tx = x + int(std::lround(t * (width - 1)));
        fillRect(image, std::max(x, tx - 0), y + barHeight, std::min(x + width, tx + 1),
                 y + barHeight + tick, tickColour);
        const double value = options.signedMap ? (2.0 * t - 1.0) * scale : t * scale;
        std::string label = formatValue(value);
        if (options.signedMap && value > 0) label = "+" + label;
        const int align = k == 0 ? -1 : k == 4 ? 1 : 0;
        drawText(image, k == 4 ? tx + 1 : tx, labelsTop, label, font, labelWidth, align);
    }
    const int captionTop = labelsTop + font + margin / 2;
    drawText(image, x, captionTop, caption, font, width);
    return captionTop + font - y;
}

std::string heatmapCaption(const CompareResult& r, const HeatmapOptions& o) {
    std::string s = o.signedMap ? "Y(test) - Y(ref), linear: blue darker, red brighter"
                                : "max over " + channelList(r.channels) +
                                      " of |test - ref|, linear, " + toString(o.colormap);
    if (r.nonFinite.either > 0) s += "; cyan: not finite";
    return s;
}

// The colour-mapped error, width x height, no bar.
RgbImage renderErrorPixels(const Frame& ref, const Frame& test, const CompareResult& result,
                           const HeatmapOptions& options, double scale, int canvasWidth,
                           int canvasHeight) {
    if (ref.width != result.width || ref.height != result.height || test.width != ref.width ||
        test.height != ref.height || ref.rgba.size() != ref.pixelCount() ||
        test.rgba.size() != test.pixelCount())
        throw Error(ExitCode::BadInput, "compare: the frames do not match the comparison result");
    RgbImage image = blank(canvasWidth, canvasHeight, kHeatmapBackground);
    const Lut& lut = lutFor(options);
    const int channels = result.channels;
    const bool signedMap = options.signedMap;
    const double toIndex = (kLutSize - 1) / scale;
    const int width = ref.width;
    const int chunks = parallel::chunkCount(ref.height);
    parallel::forEachChunk(
        chunks, parallel::workerCount(options.threads, chunks), [&](int chunk, int) {
            const int y1 = std::min(ref.height, (chunk + 1) * parallel::kChunkRows);
            for (int y = chunk * parallel::kChunkRows; y < y1; ++y) {
                std::uint8_t* out = &image.pixels[std::size_t(y) * canvasWidth * 3];
                const glm::vec4* a = &ref.rgba[std::size_t(y) * width];
                const glm::vec4* b = &test.rgba[std::size_t(y) * width];
                const std::uint8_t* mask =
                    options.mask.empty() ? nullptr : &options.mask[std::size_t(y) * width];
                for (int x = 0; x < width; ++x, out += 3) {
                    if (mask && !mask[x]) {
                        std::copy(kMaskedColour.begin(), kMaskedColour.end(), out);
                        continue;
                    }
                    bool finite = true;
                    float e = 0.0f;
                    for (int c = 0; c < channels; ++c) {
                        finite = finite && std::isfinite(a[x][c]) && std::isfinite(b[x][c]);
                        e = std::max(e, std::abs(a[x][c] - b[x][c]));
                    }
                    if (!finite) {
                        std::copy(kNonFiniteColour.begin(), kNonFiniteColour.end(), out);
                        continue;
                    }
                    double t;
                    if (signedMap)
                        t = 0.5 * (kLutSize - 1) +
                            0.5 * toIndex * (luminance(b[x]) - luminance(a[x]));
                    else
                        t = toIndex * e;
                    const int i = t <= 0.0                    ? 0
                                  : t >= double(kLutSize - 1) ? kLutSize - 1
                                                              : int(t + 0.5);
                    std::copy(lut[i].begin(), lut[i].end(), out);
                }
            }
        });
    return image;
}

struct OutputFormat {
    const char* extension;
    const char* oiioFormat;
};
constexpr OutputFormat kImageFormats[] = {{".png", "png"},  {".jpg", "jpeg"},  {".jpeg", "jpeg"},
                                          {".tif", "tiff"}, {".tiff", "tiff"}, {".bmp", "bmp"}};

const OutputFormat& imageFormat(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const OutputFormat& f : kImageFormats)
        if (ext == f.extension) return f;
    throw Error(ExitCode::Usage,  // what was asked for does not exist: usage (64)
                "cannot write " + path + ": " +
                    (ext.empty() ? std::string("no file extension")
                                 : "unknown image format \"" +
                                       std::filesystem::path(path).extension().string() + "\"") +
                    " (use .png)");
}

std::string fileName(const std::string& label) {
    const std::string name = std::filesystem::path(label).filename().string();
    return name.empty() ? label : name;
}

// `pixels` (w x h, `channels`; float32 or uint8 as `floats`) scaled to nw x
// nh by OIIO's resize (the image I/O module), same type.
std::vector<unsigned char> resized(const void* pixels, bool floats, int w, int h, int channels,
                                   int nw, int nh, int threads, const std::string& what) {
    std::vector<unsigned char> out;
    const std::string why =
        imageio::backend().resize(pixels, floats, w, h, channels, nw, nh, threads, out);
    if (!why.empty()) throw drawError(what, why);
    return out;
}

// A frame's colour, scaled to width x height (OIIO resize when smaller),
// sRGB-encoded, into `canvas` at (x0, y0).
void pasteFrame(RgbImage& canvas, int x0, int y0, const Frame& frame, int width, int height,
                int threads) {
    std::vector<unsigned char> scaled;
    const float* shown = &frame.rgba[0][0];
    if (width != frame.width || height != frame.height) {
        scaled =
            resized(shown, true, frame.width, frame.height, 4, width, height, threads, "a panel");
        shown = reinterpret_cast<const float*>(scaled.data());
    }
    for (int y = 0; y < height; ++y) {
        const float* row = shown + std::size_t(y) * width * 4;
        std::uint8_t* out = &canvas.pixels[(std::size_t(y0 + y) * canvas.width + x0) * 3];
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c) *out++ = srgbByte(row[std::size_t(x) * 4 + c]);
    }
}

}  // namespace

double heatmapScale(const CompareResult& r, const HeatmapOptions& o) {
    if (o.scale > 0) return o.scale;
    const double p = o.signedMap ? r.luminanceErrorPercentiles.p999 : r.pixelErrorPercentiles.p999;
    const double m = o.signedMap ? r.maxLuminanceError : r.max.value;
    const double v = p > 0 ? p : m;
    return v > 0 && std::isfinite(v) ? niceCeil(v) : 1.0;
}

Colour heatmapColour(const HeatmapOptions& options, double t) {
    return lutFor(options)[lutIndex(t)];
}

HeatmapLayout heatmapLayout(int width, int height) {
    HeatmapLayout l;
    l.width = std::max(width, kMinHeatmapWidth);
    l.fontSize = std::clamp(l.width / 50, 12, 48);
    const int margin = std::max(6, l.fontSize / 2);
    l.barX = margin;
    l.barY = height + margin;
    l.barWidth = l.width - 2 * margin;
    l.barHeight = l.fontSize;
    const int tick = std::max(2, l.fontSize / 4);
    const int labelsTop = l.barY + l.barHeight + tick + 2;
    const int captionTop = labelsTop + l.fontSize + margin / 2;
    l.height = captionTop + l.fontSize + margin;
    return l;
}

RgbImage renderHeatmap(const Frame& ref, const Frame& test, const CompareResult& result,
                       const HeatmapOptions& options) {
    const HeatmapLayout l = heatmapLayout(ref.width, ref.height);
    const double scale = heatmapScale(result, options);
    RgbImage image = renderErrorPixels(ref, test, result, options, scale, l.width, l.height);
    const int margin = std::max(6, l.fontSize / 2);
    drawScaleBar(image, l.barX, l.barY, l.barWidth, l.fontSize, margin, options, scale,
                 heatmapCaption(result, options));
    return image;
}

RgbImage renderErrorMap(const Frame& ref, const Frame& test, const CompareResult& result,
                        const HeatmapOptions& options) {
    return renderErrorPixels(ref, test, result, options, heatmapScale(result, options), ref.width,
                             ref.height);
}

RgbImage renderScaleBar(const CompareResult& result, const HeatmapOptions& options, int width) {
    // The layout of a heatmap `width` wide, less the map above the bar.
    const HeatmapLayout l = heatmapLayout(width, 0);
    RgbImage image = blank(l.width, l.height, kHeatmapBackground);
    const int margin = std::max(6, l.fontSize / 2);
    drawScaleBar(image, l.barX, l.barY, l.barWidth, l.fontSize, margin, options,
                 heatmapScale(result, options), heatmapCaption(result, options));
    return image;
}

RgbImage renderSideBySide(const Frame& ref, const Frame& test, const CompareResult& result,
                          const HeatmapOptions& options, const SideBySideOptions& layout) {
    const int w = ref.width, h = ref.height;
    const int pw = std::max(1, std::min(w, std::max(16, layout.maxPanelWidth)));
    const int ph = std::max(1, int(std::lround(double(h) * pw / std::max(1, w))));
    // Each panel's column: the panel, or a caption's least width.
    const int slot = std::max(pw, kMinCaptionWidth);
    const int font = std::clamp(pw / 40, 12, 32);
    const int margin = std::max(8, font / 2);
    const int heatX = 3 * margin + 2 * slot;
    // The scale bar as wide as a heatmap's, whose labels fit (heatmapLayout).
    const int barWidth = std::max(pw, heatmapLayout(0, 0).barWidth);
    const int canvasW = std::max(3 * slot + 4 * margin, heatX + barWidth + margin);

    const std::string refName = result.referenceLabel.empty()
                                    ? "reference"
                                    : "reference: " + fileName(result.referenceLabel);
    const std::string testName =
        result.testLabel.empty() ? "test" : "test: " + fileName(result.testLabel);
    const Fitted captions[3] = {
        fitText(refName, font, slot), fitText(testName, font, slot),
        fitText(options.signedMap ? "heatmap: luminance error" : "heatmap: pixel error", font,
                slot)};
    int captionsExtra = 0;
    for (const Fitted& c : captions) captionsExtra = std::max(captionsExtra, c.extraHeight());
    char summary[512];
    std::snprintf(summary, sizeof summary,
                  "mean %.4g   RMS %.4g   PSNR %.4g dB   max %.4g at (%d, %d) %s   "
                  "over fail %.3g: %.3g%%   %s",
                  result.meanError, result.rmsError, result.psnr, result.max.value, result.max.x,
                  result.max.y, channelName(result.max.channel), result.overFail.threshold,
                  result.overFail.percent, toString(result.verdict));
    const Fitted summaryLines = fitText(summary, font, canvasW - 2 * margin);

    const int captionTop = margin;
    const int panelsTop = captionTop + font + captionsExtra + margin / 2;
    const int barTop = panelsTop + ph + margin;
    const int tick = std::max(2, font / 4);
    const int barBlock = font + tick + 2 + font + margin / 2 + font;  // as drawScaleBar
    const int summaryTop = barTop + barBlock + margin;
    const int canvasH = summaryTop + font + summaryLines.extraHeight() + margin;
    RgbImage canvas = blank(canvasW, canvasH, kHeatmapBackground);

    pasteFrame(canvas, margin, panelsTop, ref, pw, ph, options.threads);
    pasteFrame(canvas, 2 * margin + slot, panelsTop, test, pw, ph, options.threads);

    const double scale = heatmapScale(result, options);
    RgbImage heat = renderErrorPixels(ref, test, result, options, scale, w, h);
    std::vector<unsigned char> heatShown = heat.pixels;
    if (pw != w || ph != h)
        heatShown = resized(heat.pixels.data(), false, w, h, 3, pw, ph, options.threads,
                            "the heatmap panel");
    for (int y = 0; y < ph; ++y)
        std::copy_n(&heatShown[std::size_t(y) * pw * 3], std::size_t(pw) * 3,
                    &canvas.pixels[(std::size_t(panelsTop + y) * canvas.width + heatX) * 3]);

    for (int k = 0; k < 3; ++k)
        drawLines(canvas, margin + k * (slot + margin), captionTop, captions[k], slot, -1);
    drawScaleBar(canvas, heatX, barTop, barWidth, font, margin, options, scale,
                 heatmapCaption(result, options));
    drawLines(canvas, margin, summaryTop, summaryLines, canvasW - 2 * margin, -1);
    return canvas;
}

RgbImage frameToRgb(const Frame& frame, int threads) {
    RgbImage image = blank(frame.width, frame.height, kHeatmapBackground);
    pasteFrame(image, 0, 0, frame, frame.width, frame.height, threads);
    return image;
}

RgbImage renderPanelGrid(const std::vector<Panel>& panels, int columns) {
    if (columns < 1) throw Error(ExitCode::Usage, "a panel grid needs at least one column");
    int cellW = kMinCaptionWidth;
    for (const Panel& p : panels) cellW = std::max(cellW, p.image.width);
    const int font = std::clamp(cellW / 40, 12, 32);
    const int margin = std::max(8, font / 2);
    const int rows = (int(panels.size()) + columns - 1) / columns;
    // Each caption line fitted to the cell; a row's height is its tallest
    // caption over its tallest picture.
    std::vector<std::vector<Fitted>> captions(panels.size());
    std::vector<int> rowTop(std::size_t(rows) + 1, margin), captionH(std::size_t(rows), 0);
    for (int r = 0; r < rows; ++r) {
        int pictureH = 0;
        for (int c = 0; c < columns && r * columns + c < int(panels.size()); ++c) {
            const std::size_t i = std::size_t(r) * columns + c;
            int h = 0;
            for (const std::string& line : panels[i].caption) {
                captions[i].push_back(fitText(line, font, cellW));
                h += font + captions[i].back().extraHeight() + font / 4;
            }
            captionH[r] = std::max(captionH[r], h);
            pictureH = std::max(pictureH, panels[i].image.height);
        }
        rowTop[r + 1] =
            rowTop[r] + captionH[r] + (captionH[r] ? margin / 2 : 0) + pictureH + margin;
    }
    const int width = columns * cellW + (columns + 1) * margin;
    RgbImage canvas = blank(width, rowTop[rows], kHeatmapBackground);
    for (std::size_t i = 0; i < panels.size(); ++i) {
        const int r = int(i) / columns, c = int(i) % columns;
        const int x = margin + c * (cellW + margin);
        int y = rowTop[r];
        for (const Fitted& line : captions[i]) {
            drawLines(canvas, x, y, line, cellW, -1);
            y += line.size + line.extraHeight() + font / 4;
        }
        const RgbImage& p = panels[i].image;
        const int top = rowTop[r] + captionH[r] + (captionH[r] ? margin / 2 : 0);
        for (int py = 0; py < p.height; ++py)
            std::copy_n(&p.pixels[std::size_t(py) * p.width * 3], std::size_t(p.width) * 3,
                        &canvas.pixels[(std::size_t(top + py) * width + x) * 3]);
    }
    return canvas;
}

Colour causeColour(Cause c) {
    // Paul Tol's "bright" qualitative scheme (colour-blind safe), black for
    // no difference, and the heatmap's cyan for non-finite.
    switch (c) {
        case Cause::None:
            return {0, 0, 0};
        case Cause::Quantization:
            return {68, 119, 170};
        case Cause::Geometry:
            return {238, 102, 119};
        case Cause::Interpolation:
            return {204, 187, 68};
        case Cause::Other:
            return {187, 187, 187};
        case Cause::NonFinite:
            return kNonFiniteColour;
        case Cause::Transparency:
            return {170, 51, 119};
    }
    return {255, 255, 255};
}

RgbImage renderAttributionMap(const Frame& ref, const Frame& test, const CompareResult& result,
                              const CompareOptions& options) {
    const std::vector<Cause> causes = attributePixels(ref, test, options);
    const int w = ref.width, h = ref.height;
    const int canvasW = std::max(w, kMinAttributionWidth);
    const int font = std::clamp(canvasW / 50, 12, 48);
    const int margin = std::max(6, font / 2);
    const int rowHeight = font + margin / 2;
    const int rows = kCauseCount + (result.hasIds ? 0 : 1);
    const int legendTop = h + margin;
    const int canvasH = legendTop + rows * rowHeight + margin;
    RgbImage canvas = blank(canvasW, canvasH, kAttributionBackground);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Colour c = causeColour(causes[std::size_t(y) * w + x]);
            std::copy(c.begin(), c.end(), &canvas.pixels[(std::size_t(y) * canvasW + x) * 3]);
        }
    static const char* descriptions[kCauseCount] = {
        "none: no difference",
        "quantization: under half an 8-bit sRGB step",
        "geometry: coverage or silhouette (object boundary, depth jump)",
        "interpolation: interior shading (Gouraud, flat, normals)",
        "other: differing background, or no ids",
        "non-finite: NaN or Inf in either image",
        "transparency: under a transparent surface (blending order)",
    };
    std::vector<std::string> lines;
    for (int k = 0; k < kCauseCount; ++k) {
        char line[256];
        const double pct = result.pixels ? 100.0 * double(result.causes[k]) / result.pixels : 0.0;
        std::snprintf(line, sizeof line, "%s   %llu px (%.3g%%)", descriptions[k],
                      static_cast<unsigned long long>(result.causes[k]), pct);
        lines.push_back(line);
    }
    const int textFont = fittingFont(lines, font, canvasW - 3 * margin - font);
    for (int k = 0; k < kCauseCount; ++k) {
        const int y = legendTop + k * rowHeight;
        fillRect(canvas, margin, y, margin + font, y + font, causeColour(Cause(k)));
        drawText(canvas, margin + font + margin, y + (font - textFont) / 2, lines[k], textFont,
                 canvasW - 3 * margin - font);
    }
    if (!result.hasIds)
        drawText(canvas, margin, legendTop + kCauseCount * rowHeight,
                 "no object/primitive ids in both images: causes limited to none, "
                 "quantization, other",
                 font, canvasW - 2 * margin);
    return canvas;
}

void checkImagePath(const std::string& path) {
    imageFormat(path);
    resolveOutput(path, OutputKind::Binary);
}

void writeImage(const RgbImage& image, const std::string& path) {
    const OutputFormat& format = imageFormat(path);
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != std::size_t(image.width) * image.height * 3)
        throw Error(ExitCode::BadInput, "cannot write " + path + ": invalid image");
    if (format.oiioFormat == std::string("png")) {
        // Deflated on every core (src/image/png.h): no row filter, as heatmaps
        // and maps are large flat or smooth areas where filtering gains
        // nothing; zlib level 1: a heatmap of noise does not compress at any
        // level, and level 1 deflates it several times faster than libpng's
        // default 6, while smooth maps grow by a few percent. run writes ~26
        // of these (docs/performance.md).
        PngOptions png;
        png.level = kPngCompressionLevel;
        const std::vector<unsigned char> encoded =
            encodePng(image.pixels.data(), image.width, image.height, 3, png);
        writeOutput(path,
                    std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
                    OutputKind::Binary);
        return;
    }
    imageio::EncodeRequest r;
    r.format = format.oiioFormat;
    r.extension = format.extension;
    r.width = image.width;
    r.height = image.height;
    r.channels = 3;
    r.pixels = image.pixels.data();
    r.strings = {{"oiio:ColorSpace", "sRGB"}};
    imageio::writeEncoded(path, r);
}

}  // namespace shadediff::compare
