// Heatmap, side-by-side and attribution pictures.
//
// The colour maps are OIIO's (ImageBufAlgo::color_map, which returns linear
// values for its named maps: they are sRGB-encoded here once) sampled into a
// 1024-entry table. Applying the table is fused with computing each pixel's
// error, straight into 8-bit: no float error image is ever allocated (on a
// 4096 x 4096 frame that would be 64 MB for the error plus 192 MB for
// color_map's float RGB result, and first-touching memory is what a large
// comparison spends most of its time on).
#include "compare/images.h"

#include "compare/encode.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "src/error.h"
#include "src/files.h"
#include "src/memory.h"
#include "src/parallel.h"
#include "src/png.h"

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
using OIIO::ImageBuf;
using OIIO::ImageSpec;
using OIIO::ROI;
namespace IBA = OIIO::ImageBufAlgo;

constexpr int kLutSize = 1024;
using Lut = std::array<Colour, kLutSize>;

constexpr const char* kFont = "DejaVuSans";
constexpr float kTextColour[3] = {0.92f, 0.92f, 0.92f};
constexpr std::uint8_t kHeatmapBackground = 24;      // grey level around the heatmap
constexpr std::uint8_t kAttributionBackground = 48;  // lighter: the "none" swatch is black
constexpr int kMinHeatmapWidth = 320;
constexpr int kMinAttributionWidth = 420;
constexpr int kPngCompressionLevel = 1;

// Moreland's "cool to warm" diverging map (Diverging Color Maps for
// Scientific Visualization, 2009), sRGB 8-bit, at 0, 1/8, ..., 1.
constexpr float kCoolWarm[9][3] = {{59, 76, 192},   {98, 130, 234},  {141, 176, 254},
                                   {184, 208, 249}, {221, 221, 221}, {245, 196, 173},
                                   {244, 154, 123}, {222, 96, 77},   {180, 4, 38}};

std::uint8_t toByte(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return std::uint8_t(std::lround(255.0f * v));
}

// A linear value as an sRGB-encoded byte, clamped to [0, 1] (NaN: 0).
std::uint8_t encodeByte(float linear) {
    if (!(linear > 0.0f)) return 0;
    if (linear >= 1.0f) return 255;
    return toByte(srgbEncode(linear));
}

Error drawError(const std::string& what, const std::string& reason) {
    return Error(ExitCode::RenderFailure, "compare: cannot draw " + what + ": " + reason);
}

// Samples a colour map (OIIO's by name, whose values are linear, or sRGB
// knots) at kLutSize evenly spaced points in [0, 1].
Lut sampleColormap(const char* oiioName) {
    ImageBuf ramp(ImageSpec(kLutSize, 1, 1, OIIO::TypeFloat));
    for (int i = 0; i < kLutSize; ++i) {
        const float t = float(i) / float(kLutSize - 1);
        ramp.setpixel(i, 0, &t, 1);
    }
    ImageBuf mapped;
    if (oiioName) {
        mapped = IBA::color_map(ramp, 0, oiioName);
    } else {
        std::vector<float> knots;
        for (const auto& k : kCoolWarm)
            for (float v : k) knots.push_back(v / 255.0f);
        mapped = IBA::color_map(ramp, 0, 9, 3, knots);
    }
    if (mapped.has_error() || mapped.nchannels() < 3)
        throw drawError("colour map", oiioName ? oiioName : "cool-warm");
    Lut lut;
    for (int i = 0; i < kLutSize; ++i) {
        float rgb[3];
        mapped.getpixel(i, 0, rgb, 3);
        for (int c = 0; c < 3; ++c) lut[i][c] = oiioName ? encodeByte(rgb[c]) : toByte(rgb[c]);
    }
    return lut;
}

const Lut& lutFor(const HeatmapOptions& o) {
    static const Lut magma = sampleColormap("magma");
    static const Lut viridis = sampleColormap("viridis");
    static const Lut turbo = sampleColormap("turbo");
    static const Lut coolWarm = sampleColormap(nullptr);
    if (o.signedMap) return coolWarm;
    switch (o.colormap) {
        case Colormap::Viridis:
            return viridis;
        case Colormap::Turbo:
            return turbo;
        case Colormap::Magma:
            break;
    }
    return magma;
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

ImageBuf wrap(RgbImage& image) {
    return ImageBuf(ImageSpec(image.width, image.height, 3, OIIO::TypeUInt8), image.pixels.data());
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

void fillRect(ImageBuf& buf, int x0, int y0, int x1, int y1, Colour c) {
    const float v[3] = {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
    if (x1 <= x0 || y1 <= y0) return;
    if (!IBA::fill(buf, v, ROI(x0, x1, y0, y1, 0, 1, 0, 3)))
        throw drawError("a rectangle", buf.geterror());
}

// The width of `text` in pixels at `size`.
int textWidth(const std::string& text, int size) {
    const ROI extent = IBA::text_size(text, size, kFont);
    if (!extent.defined()) throw drawError("text", "font " + std::string(kFont) + " not found");
    return extent.width();
}

// The largest font size <= fontSize (down to 8 px) at which every line fits
// in maxWidth pixels. A line's width grows about in proportion to the size,
// so the search starts at the proportional guess and steps from there (a
// few text_size calls per line instead of one per size tried).
int fittingFont(const std::vector<std::string>& lines, int fontSize, int maxWidth) {
    int size = fontSize;
    for (const std::string& text : lines) {
        if (size <= 8) break;
        const int width = textWidth(text, size);
        if (width <= maxWidth) continue;
        const int bound = size;  // does not fit
        size = std::clamp(int(double(size) * maxWidth / width), 8, bound - 1);
        while (size > 8 && textWidth(text, size) > maxWidth) --size;
        while (size + 1 < bound && textWidth(text, size + 1) <= maxWidth) ++size;
    }
    return size;
}

// Draws `text` in a line whose top is y (baseline at 0.8 of the size, so
// lines drawn at the same y align whatever their letters), shrinking the
// font until it fits in maxWidth. align: -1 left of x, 0 centred on x, 1 right of x.
void drawText(ImageBuf& buf, int x, int y, const std::string& text, int fontSize, int maxWidth,
              int align = -1) {
    const int size = fittingFont({text}, fontSize, maxWidth);
    const auto alignX = align < 0    ? IBA::TextAlignX::Left
                        : align == 0 ? IBA::TextAlignX::Center
                                     : IBA::TextAlignX::Right;
    const int baseline = y + int(std::lround(0.8 * size));
    if (!IBA::render_text(buf, x, baseline, text, size, kFont, kTextColour, alignX,
                          IBA::TextAlignY::Baseline))
        throw drawError("text \"" + text + "\"", buf.geterror());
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
int drawScaleBar(ImageBuf& buf, int x, int y, int width, int font, int margin,
                 const HeatmapOptions& options, double scale, const std::string& caption) {
    const Lut& lut = lutFor(options);
    const int barHeight = font;
    for (int i = 0; i < width; ++i) {
        const double t = width > 1 ? double(i) / double(width - 1) : 0.0;
        const Colour c = lut[lutIndex(t)];
        fillRect(buf, x + i, y, x + i + 1, y + barHeight, c);
    }
    const int tick = std::max(2, font / 4);
    const Colour tickColour = {235, 235, 235};
    const int labelsTop = y + barHeight + tick + 2;
    for (int k = 0; k <= 4; ++k) {
        const double t = k / 4.0;
        const int tx = x + int(std::lround(t * (width - 1)));
        fillRect(buf, std::max(x, tx - 0), y + barHeight, std::min(x + width, tx + 1),
                 y + barHeight + tick, tickColour);
        const double value = options.signedMap ? (2.0 * t - 1.0) * scale : t * scale;
        std::string label = formatValue(value);
        if (options.signedMap && value > 0) label = "+" + label;
        const int align = k == 0 ? -1 : k == 4 ? 1 : 0;
        drawText(buf, tx, labelsTop, label, font, width / 5, align);
    }
    const int captionTop = labelsTop + font + margin / 2;
    drawText(buf, x, captionTop, caption, font, width);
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

// A frame's colour, scaled to width x height (OIIO resize when smaller),
// sRGB-encoded, into `canvas` at (x0, y0).
void pasteFrame(RgbImage& canvas, int x0, int y0, const Frame& frame, int width, int height,
                int threads) {
    ImageBuf src(ImageSpec(frame.width, frame.height, 4, OIIO::TypeFloat),
                 const_cast<glm::vec4*>(frame.rgba.data()));
    ImageBuf scaled;
    const ImageBuf* shown = &src;
    if (width != frame.width || height != frame.height) {
        scaled = IBA::resize(src, "", 0.0f, ROI(0, width, 0, height, 0, 1, 0, 4), threads);
        if (scaled.has_error()) throw drawError("a panel", scaled.geterror());
        shown = &scaled;
    }
    std::vector<float> row(std::size_t(width) * 4);
    for (int y = 0; y < height; ++y) {
        shown->get_pixels(ROI(0, width, y, y + 1, 0, 1, 0, 4), OIIO::TypeFloat, row.data());
        std::uint8_t* out = &canvas.pixels[(std::size_t(y0 + y) * canvas.width + x0) * 3];
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c) *out++ = encodeByte(row[std::size_t(x) * 4 + c]);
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
    ImageBuf buf = wrap(image);
    const int margin = std::max(6, l.fontSize / 2);
    drawScaleBar(buf, l.barX, l.barY, l.barWidth, l.fontSize, margin, options, scale,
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
    ImageBuf buf = wrap(image);
    const int margin = std::max(6, l.fontSize / 2);
    drawScaleBar(buf, l.barX, l.barY, l.barWidth, l.fontSize, margin, options,
                 heatmapScale(result, options), heatmapCaption(result, options));
    return image;
}

RgbImage renderSideBySide(const Frame& ref, const Frame& test, const CompareResult& result,
                          const HeatmapOptions& options, const SideBySideOptions& layout) {
    const int w = ref.width, h = ref.height;
    const int pw = std::max(1, std::min(w, std::max(16, layout.maxPanelWidth)));
    const int ph = std::max(1, int(std::lround(double(h) * pw / std::max(1, w))));
    const int font = std::clamp(pw / 40, 12, 32);
    const int margin = std::max(8, font / 2);
    const int captionTop = margin;
    const int panelsTop = captionTop + font + margin / 2;
    const int barTop = panelsTop + ph + margin;
    const int tick = std::max(2, font / 4);
    const int barBlock = font + tick + 2 + font + margin / 2 + font;  // as drawScaleBar
    const int summaryTop = barTop + barBlock + margin;
    const int canvasW = 3 * pw + 4 * margin;
    const int canvasH = summaryTop + font + margin;
    RgbImage canvas = blank(canvasW, canvasH, kHeatmapBackground);

    pasteFrame(canvas, margin, panelsTop, ref, pw, ph, options.threads);
    pasteFrame(canvas, 2 * margin + pw, panelsTop, test, pw, ph, options.threads);

    const double scale = heatmapScale(result, options);
    RgbImage heat = renderErrorPixels(ref, test, result, options, scale, w, h);
    ImageBuf heatBuf = wrap(heat);
    ImageBuf heatShown;
    if (pw != w || ph != h) {
        heatShown = IBA::resize(heatBuf, "", 0.0f, ROI(0, pw, 0, ph, 0, 1, 0, 3), options.threads);
        if (heatShown.has_error()) throw drawError("the heatmap panel", heatShown.geterror());
    } else {
        heatShown.copy(heatBuf);
    }
    ImageBuf buf = wrap(canvas);
    const int heatX = 3 * margin + 2 * pw;
    if (!IBA::paste(buf, heatX, panelsTop, 0, 0, heatShown))
        throw drawError("the heatmap panel", buf.geterror());

    const std::string refName = result.referenceLabel.empty()
                                    ? "reference"
                                    : "reference: " + fileName(result.referenceLabel);
    const std::string testName =
        result.testLabel.empty() ? "test" : "test: " + fileName(result.testLabel);
    drawText(buf, margin, captionTop, refName, font, pw);
    drawText(buf, 2 * margin + pw, captionTop, testName, font, pw);
    drawText(buf, heatX, captionTop,
             options.signedMap ? "heatmap: luminance error" : "heatmap: pixel error", font, pw);
    drawScaleBar(buf, heatX, barTop, pw, font, margin, options, scale,
                 heatmapCaption(result, options));

    char summary[512];
    std::snprintf(summary, sizeof summary,
                  "mean %.4g   RMS %.4g   PSNR %.4g dB   max %.4g at (%d, %d) %s   "
                  "over fail %.3g: %.3g%%   %s",
                  result.meanError, result.rmsError, result.psnr, result.max.value, result.max.x,
                  result.max.y, channelName(result.max.channel), result.overFail.threshold,
                  result.overFail.percent, toString(result.verdict));
    drawText(buf, margin, summaryTop, summary, font, canvasW - 2 * margin);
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
    ImageBuf buf = wrap(canvas);
    static const char* descriptions[kCauseCount] = {
        "none: no difference",
        "quantization: under half an 8-bit sRGB step",
        "geometry: coverage or edge (silhouette, tessellation)",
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
        fillRect(buf, margin, y, margin + font, y + font, causeColour(Cause(k)));
        drawText(buf, margin + font + margin, y + (font - textFont) / 2, lines[k], textFont,
                 canvasW - 3 * margin - font);
    }
    if (!result.hasIds)
        drawText(buf, margin, legendTop + kCauseCount * rowHeight,
                 "no object/primitive ids in both images: causes limited to none, "
                 "quantization, other",
                 font, canvasW - 2 * margin);
    return canvas;
}

void encodeAndWrite(const std::string& path, const std::string& oiioFormat,
                    const std::string& extension, const OIIO::ImageSpec& spec, const void* pixels) {
    std::vector<unsigned char> encoded;
    std::string reason;
    {
        OIIO::Filesystem::IOVecOutput memory(encoded);  // outlives `out`
        std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(oiioFormat);
        if (!out) {
            reason = OIIO::geterror();
        } else if (!out->set_ioproxy(&memory)) {
            reason = "cannot encode in memory";
        } else if (!out->open("image" + extension, spec)) {
            reason = out->geterror();
        } else {
            bool ok = out->write_image(spec.format, pixels);
            ok = out->close() && ok;
            const std::string err = out->geterror();
            if (!ok) reason = err.empty() ? "encoding failed" : err;
        }
    }
    if (!reason.empty()) throw Error(ExitCode::BadInput, "cannot write " + path + ": " + reason);
    writeOutput(path,
                std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
                OutputKind::Binary);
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
        // Deflated on every core (src/png.h): no row filter, as heatmaps
        // and maps are large flat or smooth areas where filtering gains
        // nothing; zlib level 1: a heatmap of noise does not compress at any
        // level, and level 1 deflates it several times faster than libpng's
        // default 6, while smooth maps grow by a few percent. run writes ~26
        // of these (README Performance).
        PngOptions png;
        png.level = kPngCompressionLevel;
        const std::vector<unsigned char> encoded =
            encodePng(image.pixels.data(), image.width, image.height, 3, png);
        writeOutput(path,
                    std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
                    OutputKind::Binary);
        return;
    }
    ImageSpec spec(image.width, image.height, 3, OIIO::TypeUInt8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    encodeAndWrite(path, format.oiioFormat, format.extension, spec, image.pixels.data());
}

}  // namespace shadediff::compare
