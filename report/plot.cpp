#include "report/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>

#include <cairo.h>
#include <librsvg/rsvg.h>
#if defined(__SANITIZE_ADDRESS__)
#include <fontconfig/fontconfig.h>
#include <pango/pangocairo.h>

#include <mutex>
#endif

#include "compare/text.h"
#include "src/image/frame.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::plot {
namespace {

namespace text = compare::text;

// Colour-blind-safe palette (Okabe & Ito 2008), black left out for lines.
const char* const kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                "#E69F00", "#56B4E9", "#F0E442", "#000000"};

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}

// Tick label: 1e-3 style on log axes for |exponent| >= 4, plain otherwise.
std::string tickLabel(double v) {
    char b[32];
    const double a = std::abs(v);
    if (a == 0 || (a >= 1e-3 && a < 1e5)) {
        std::snprintf(b, sizeof b, "%g", v);
        return b;
    }
    // "1e+05" -> "1e5", "2e-04" -> "2e-4".
    std::snprintf(b, sizeof b, "%.0e", v);
    std::string s = b;
    const std::size_t e = s.find('e');
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent = exponent.substr(1);
    while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
    return mantissa + "e" + (negative ? "-" : "") + exponent;
}

struct Axis {
    bool log = true;
    double lo = 0, hi = 1;            // data range in axis units (log10 when log)
    double pixelLo = 0, pixelHi = 1;  // where lo and hi go on the canvas

    double map(double v) const {
        const double t = ((log ? std::log10(v) : v) - lo) / (hi - lo);
        return pixelLo + t * (pixelHi - pixelLo);
    }
    bool shows(double v) const { return std::isfinite(v) && (!log || v > 0); }

    // Tick values in data units.
    std::vector<double> ticks() const {
        std::vector<double> t;
        if (log) {
            const int a = int(std::floor(lo + 1e-9)), b = int(std::ceil(hi - 1e-9));
            const bool sparse = b - a <= 2;  // few decades: also 2 and 5
            for (int e = a; e <= b; ++e)
                for (double m : sparse ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
                    const double v = m * std::pow(10.0, e);
                    const double l = std::log10(v);
                    if (l >= lo - 1e-9 && l <= hi + 1e-9) t.push_back(v);
                }
        } else {
            const double span = hi - lo;
            const double step0 = std::pow(10.0, std::floor(std::log10(span / 5)));
            double step = step0;
            for (double m : {1.0, 2.0, 5.0, 10.0})
                if (span / (step0 * m) <= 8) {
                    step = step0 * m;
                    break;
                }
            for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step)
                t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
        }
        return t;
    }
};

// Fits the axis range to the values it shows, with a margin; log axes
// snap outwards to whole decades when that adds less than half a decade.
Axis makeAxis(bool log, const std::vector<double>& values, double pixelLo, double pixelHi) {
    Axis a;
    a.log = log;
    a.pixelLo = pixelLo;
    a.pixelHi = pixelHi;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : values)
        if (a.shows(v)) {
            const double u = log ? std::log10(v) : v;
            lo = std::min(lo, u);
            hi = std::max(hi, u);
        }
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) {
        const double pad = log ? 0.5 : std::max(1e-9, std::abs(lo) * 0.1);
        lo -= pad;
        hi += pad;
    }
    // 8% on each side: room for the point labels, which are drawn to the right.
    const double margin = 0.08 * (hi - lo);
    lo -= margin;
    hi += margin;
    if (log) {
        if (lo - std::floor(lo) < 0.5) lo = std::floor(lo);
        if (std::ceil(hi) - hi < 0.5) hi = std::ceil(hi);
    }
    a.lo = lo;
    a.hi = hi;
    return a;
}

// The text of the plot, sized by compare/text.h: FreeType with DejaVu Sans,
// the font the SVG names and librsvg renders, at the SVG's font-size (user
// units = pixels).
constexpr int kTitleSize = 15;  // bold
constexpr int kTextSize = 12;   // ticks, axis labels, legend entries (the document's font-size)
constexpr int kNoteSize = 11;
constexpr int kPointLabelSize = 10;
// Least distance, user units, from any text's ink to the image's edge
// (docs/pictures.md promises 4).
constexpr double kMargin = 6;

double inkRight(const std::string& line, int size, text::Face face = text::Face::Regular) {
    return text::extent(line, size, face).x1;
}

// text::wrap to a width in user units.
std::vector<std::string> wrap(const std::string& s, int size, text::Face face, double maxWidth) {
    return text::wrap(s, size, int(std::floor(maxWidth)), face);
}

// The centre of lines of the given width centred on `want`, moved as little
// as keeps them inside [lo, hi].
double centreWithin(double want, double width, double lo, double hi) {
    return std::clamp(want, lo + width / 2, std::max(lo + width / 2, hi - width / 2));
}

double widest(const std::vector<std::string>& lines, int size,
              text::Face face = text::Face::Regular) {
    double w = 0;
    for (const std::string& l : lines) w = std::max(w, inkRight(l, size, face));
    return w;
}

}  // namespace

Svg toSvg(const Plot& plot) {
    using text::Face;
    const double W = plot.width;
    std::vector<double> xs, ys;
    for (const Series& s : plot.series)
        for (const Point& p : s.points) {
            xs.push_back(p.x);
            ys.push_back(p.y);
        }
    std::size_t hidden = 0;
    for (std::size_t i = 0; i < xs.size(); ++i)
        if (!(std::isfinite(xs[i]) && (!plot.logX || xs[i] > 0) && std::isfinite(ys[i]) &&
              (!plot.logY || ys[i] > 0)))
            ++hidden;
    std::vector<std::string> notes = plot.notes;
    if (hidden)
        notes.push_back(std::to_string(hidden) + " point(s) not shown (zero or not finite)");

    // The legend column, right of the plot: as wide as its widest entry
    // (swatch, gap, name) between the default and 42% of the width; entries
    // and notes wider than that wrap.
    const double swatch = 30;  // the name's x from the column's left
    const double colMin = 250 - 16 - kMargin, colMax = std::max(colMin, 0.42 * W - 16 - kMargin);
    double entries = 0;
    for (const Series& s : plot.series)
        entries = std::max(entries, swatch + inkRight(s.name, kTextSize));
    const double colWidth = std::clamp(std::ceil(entries), colMin, colMax);
    const double right = 16 + colWidth + kMargin;
    std::vector<std::vector<std::string>> names, noteLines;
    for (const Series& s : plot.series)
        names.push_back(wrap(s.name, kTextSize, Face::Regular, colWidth - swatch));
    for (const std::string& n : notes)
        noteLines.push_back(wrap(n, kNoteSize, Face::Regular, colWidth));

    // Title lines above the plot, the x label's below it.
    const std::vector<std::string> title =
        wrap(plot.title, kTitleSize, Face::Bold, W - 2 * kMargin);
    const std::vector<std::string> xLabel =
        wrap(plot.xLabel, kTextSize, Face::Regular, W - 2 * kMargin);
    const double titlePitch = 18, pitch = 14;  // baseline to baseline
    const double top = 44 + titlePitch * std::max<double>(0, double(title.size()) - 1);
    const double bottom = 64 + pitch * std::max<double>(0, double(xLabel.size()) - 1);

    // The legend's rows: each entry's swatch centre (its name's lines from 4
    // below it), then each note line's baseline. The document grows where
    // the plot's height does not hold them.
    std::vector<double> entryY, noteY;
    double ly = top + 10, legendBottom = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
        entryY.push_back(ly);
        for (std::size_t k = 0; k < names[i].size(); ++k)
            legendBottom = std::max(
                legendBottom, ly + 4 + pitch * double(k) + text::extent(names[i][k], kTextSize).y1);
        legendBottom = std::max(legendBottom, ly + 4);  // the swatch
        ly += 20 + pitch * (double(std::max<std::size_t>(names[i].size(), 1)) - 1);
    }
    ly += 8;
    for (const auto& lines : noteLines)
        for (const std::string& n : lines) {
            noteY.push_back(ly);
            legendBottom = std::max(legendBottom, ly + text::extent(n, kNoteSize).y1);
            ly += 16;
        }
    const double H = std::max<double>(plot.height, std::ceil(legendBottom + kMargin));

    const Axis ay = makeAxis(plot.logY, ys, H - bottom, top);
    const std::vector<double> ty = ay.ticks();
    // Left of the plot: the y label's lines (rotated, along the plot's
    // height), then the tick labels.
    const std::vector<std::string> yLabel =
        wrap(plot.yLabel, kTextSize, Face::Regular, H - 2 * kMargin);
    double tickWidth = 0;
    for (double v : ty) tickWidth = std::max(tickWidth, inkRight(tickLabel(v), kTextSize));
    const double yLabelX = 18;  // the first line's baseline
    const double left = std::max(
        84.0, std::ceil(yLabelX + pitch * (double(yLabel.size()) - 1) + 4 + 6 + tickWidth + 6));
    const Axis ax = makeAxis(plot.logX, xs, left, W - right);

    std::ostringstream o;
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << plot.width << ' ' << H
      << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"" << kTextSize << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    const double titleX = centreWithin((left + W - right) / 2,
                                       widest(title, kTitleSize, Face::Bold), kMargin, W - kMargin);
    for (std::size_t i = 0; i < title.size(); ++i)
        o << "<text x=\"" << fmt(titleX) << "\" y=\"" << fmt(24 + titlePitch * double(i))
          << "\" text-anchor=\"middle\" font-size=\"" << kTitleSize << "\" font-weight=\"bold\">"
          << xmlEscape(title[i]) << "</text>\n";

    // Grid, ticks, axis labels.
    o << "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
    const std::vector<double> tx = ax.ticks();
    for (double v : tx)
        o << "<line x1=\"" << fmt(ax.map(v)) << "\" y1=\"" << fmt(top) << "\" x2=\""
          << fmt(ax.map(v)) << "\" y2=\"" << fmt(H - bottom) << "\"/>\n";
    for (double v : ty)
        o << "<line x1=\"" << fmt(left) << "\" y1=\"" << fmt(ay.map(v)) << "\" x2=\""
          << fmt(W - right) << "\" y2=\"" << fmt(ay.map(v)) << "\"/>\n";
    o << "</g>\n<rect x=\"" << fmt(left) << "\" y=\"" << fmt(top) << "\" width=\""
      << fmt(W - right - left) << "\" height=\"" << fmt(H - bottom - top)
      << "\" fill=\"none\" stroke=\"#333333\"/>\n";
    for (double v : tx) {
        const std::string l = tickLabel(v);
        const double x = centreWithin(ax.map(v), inkRight(l, kTextSize), kMargin, W - kMargin);
        o << "<text x=\"" << fmt(x) << "\" y=\"" << fmt(H - bottom + 16)
          << "\" text-anchor=\"middle\">" << l << "</text>\n";
    }
    for (double v : ty)
        o << "<text x=\"" << fmt(left - 6) << "\" y=\"" << fmt(ay.map(v) + 4)
          << "\" text-anchor=\"end\">" << tickLabel(v) << "</text>\n";
    const double xLabelX =
        centreWithin((left + W - right) / 2, widest(xLabel, kTextSize), kMargin, W - kMargin);
    for (std::size_t i = 0; i < xLabel.size(); ++i)
        o << "<text x=\"" << fmt(xLabelX) << "\" y=\""
          << fmt(H - 18 - pitch * double(xLabel.size() - 1 - i)) << "\" text-anchor=\"middle\">"
          << xmlEscape(xLabel[i]) << "</text>\n";
    // Rotated a quarter turn anticlockwise: a line's length runs up the page.
    const double yLabelY =
        centreWithin((top + H - bottom) / 2, widest(yLabel, kTextSize), kMargin, H - kMargin);
    for (std::size_t i = 0; i < yLabel.size(); ++i)
        o << "<text transform=\"translate(" << fmt(yLabelX + pitch * double(i)) << ' '
          << fmt(yLabelY) << ") rotate(-90)\" text-anchor=\"middle\">" << xmlEscape(yLabel[i])
          << "</text>\n";

    // Series, clipped to the plot area.
    o << "<defs><clipPath id=\"area\"><rect x=\"" << fmt(left) << "\" y=\"" << fmt(top)
      << "\" width=\"" << fmt(W - right - left) << "\" height=\"" << fmt(H - bottom - top)
      << "\"/></clipPath></defs>\n<g clip-path=\"url(#area)\">\n";
    std::size_t colourIndex = 0;
    std::vector<std::string> colours;
    std::ostringstream labels;  // the point labels, drawn over the series, not clipped
    for (const Series& s : plot.series) {
        const std::string c =
            s.color.empty() ? kPalette[colourIndex++ % std::size(kPalette)] : s.color;
        colours.push_back(c);
        std::vector<const Point*> shown;
        for (const Point& p : s.points)
            if (ax.shows(p.x) && ay.shows(p.y)) shown.push_back(&p);
        if (s.connect && shown.size() > 1) {
            o << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.6\""
              << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
            for (const Point* p : shown) o << fmt(ax.map(p->x)) << ',' << fmt(ay.map(p->y)) << ' ';
            o << "\"/>\n";
        }
        for (const Point* p : shown) {
            const double x = ax.map(p->x), y = ay.map(p->y);
            if (s.markers)
                o << "<circle cx=\"" << fmt(x) << "\" cy=\"" << fmt(y) << "\" r=\"4\" fill=\"" << c
                  << "\" fill-opacity=\"0.85\" stroke=\"white\" stroke-width=\"0.8\"/>\n";
            if (p->label.empty()) continue;
            // Up and right of the marker; left of it where that would pass the
            // plot's right edge, below it where it would pass the top.
            const text::Extent e = text::extent(p->label, kPointLabelSize);
            const bool flipX = x + 6 + e.x1 > W - right - 2;
            const double ly = y - 6 + e.y0 < top + 2 ? y + 6 - e.y0 : y - 6;
            labels << "<text class=\"point-label\" x=\"" << fmt(flipX ? x - 6 : x + 6) << "\" y=\""
                   << fmt(ly) << '"' << (flipX ? " text-anchor=\"end\"" : "") << " font-size=\""
                   << kPointLabelSize << "\" fill=\"#444444\">" << xmlEscape(p->label)
                   << "</text>\n";
        }
    }
    o << "</g>\n" << labels.str();

    // Legend and notes, right of the plot.
    const double lx = W - right + 16;
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        const Series& s = plot.series[i];
        const double ly = entryY[i];
        if (s.connect || s.dashed)
            o << "<line x1=\"" << fmt(lx) << "\" y1=\"" << fmt(ly) << "\" x2=\"" << fmt(lx + 22)
              << "\" y2=\"" << fmt(ly) << "\" stroke=\"" << colours[i] << "\" stroke-width=\"1.6\""
              << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
        if (s.markers)
            o << "<circle cx=\"" << fmt(lx + 11) << "\" cy=\"" << fmt(ly) << "\" r=\"4\" fill=\""
              << colours[i] << "\"/>\n";
        for (std::size_t k = 0; k < names[i].size(); ++k)
            o << "<text x=\"" << fmt(lx + swatch) << "\" y=\"" << fmt(ly + 4 + pitch * double(k))
              << "\">" << xmlEscape(names[i][k]) << "</text>\n";
    }
    std::size_t line = 0;
    for (const auto& lines : noteLines)
        for (const std::string& n : lines)
            o << "<text x=\"" << fmt(lx) << "\" y=\"" << fmt(noteY[line++]) << "\" font-size=\""
              << kNoteSize << "\" fill=\"#333333\">" << xmlEscape(n) << "</text>\n";
    o << "</svg>\n";
    return {o.str(), plot.width, int(H)};
}

#if defined(__SANITIZE_ADDRESS__)
// librsvg renders text through pango and fontconfig, which keep their font
// map and configuration for the life of the process. Under AddressSanitizer
// they are released at exit, so that LeakSanitizer reports only real leaks
// (a normal build leaves that memory to the operating system, as every
// pango program does).
void releaseFontCaches() {
    pango_cairo_font_map_set_default(nullptr);
    FcFini();
}
#endif

void writeSvgAsPng(const std::string& svg, int width, int height, const std::string& path) {
#if defined(__SANITIZE_ADDRESS__)
    static std::once_flag once;
    std::call_once(once, [] { std::atexit(releaseFontCaches); });
#endif
    GError* error = nullptr;
    RsvgHandle* handle =
        rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error);
    if (!handle) {
        const std::string why = error ? error->message : "unknown error";
        if (error) g_error_free(error);
        throw Error(ExitCode::RenderFailure, "plot: librsvg cannot read the SVG: " + why);
    }
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cairo_t* cr = cairo_create(surface);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    const RsvgRectangle viewport{0, 0, double(width), double(height)};
    const bool ok = rsvg_handle_render_document(handle, cr, &viewport, &error);
    cairo_destroy(cr);
    g_object_unref(handle);
    std::string why;
    if (!ok) {
        why = error ? error->message : "unknown error";
        if (error) g_error_free(error);
    }
    cairo_surface_flush(surface);
    // ARGB32 is premultiplied, one native-endian 32-bit word per pixel; on a
    // white opaque background alpha is 255 everywhere.
    std::vector<std::uint8_t> rgb(std::size_t(width) * height * 3);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    for (int y = 0; y < height; ++y) {
        const auto* row = reinterpret_cast<const std::uint32_t*>(data + std::size_t(y) * stride);
        for (int x = 0; x < width; ++x) {
            const std::uint32_t p = row[x];
            std::uint8_t* out = &rgb[(std::size_t(y) * width + x) * 3];
            out[0] = std::uint8_t(p >> 16);
            out[1] = std::uint8_t(p >> 8);
            out[2] = std::uint8_t(p);
        }
    }
    cairo_surface_destroy(surface);
    if (!ok) throw Error(ExitCode::RenderFailure, "plot: librsvg cannot render the SVG: " + why);
    writeImage8(path, width, height, 3, rgb.data());
}

void writePlot(const Plot& plot, const std::string& stem) {
    const Svg svg = toSvg(plot);
    writeFileAtomically(stem + ".svg", svg.text);
    writeSvgAsPng(svg.text, svg.width, svg.height, stem + ".png");
}

compare::LogLogFit fitLogLog(const std::vector<Point>& points) {
    std::vector<glm::dvec2> xy;
    for (const Point& p : points) xy.emplace_back(p.x, p.y);
    return compare::fitLogLog(xy);
}

std::string xmlEscape(const std::string& s) {
    std::string out;
    for (unsigned char ch : s) {
        switch (ch) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\n':
                out += "&#10;";
                break;
            default:
                // XML 1.0 has no other control characters.
                if (ch >= 0x20 || ch == '\t') out += char(ch);
        }
    }
    return out;
}

}  // namespace shadediff::plot
