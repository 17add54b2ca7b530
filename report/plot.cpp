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

#include "src/error.h"
#include "src/files.h"
#include "src/frame.h"

namespace shadediff::plot {
namespace {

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

}  // namespace

std::string toSvg(const Plot& plot) {
    const double W = plot.width, H = plot.height;
    const double left = 84, right = 250, top = 44, bottom = 64;
    std::vector<double> xs, ys;
    for (const Series& s : plot.series)
        for (const Point& p : s.points) {
            xs.push_back(p.x);
            ys.push_back(p.y);
        }
    const Axis ax = makeAxis(plot.logX, xs, left, W - right);
    const Axis ay = makeAxis(plot.logY, ys, H - bottom, top);

    std::ostringstream o;
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\""
      << plot.height << "\" viewBox=\"0 0 " << plot.width << ' ' << plot.height
      << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << fmt(W / 2 - right / 2 + left / 2) << "\" y=\"24\" text-anchor=\"middle\" "
      << "font-size=\"15\" font-weight=\"bold\">" << xmlEscape(plot.title) << "</text>\n";

    // Grid, ticks, axis labels.
    o << "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
    const std::vector<double> tx = ax.ticks(), ty = ay.ticks();
    for (double v : tx)
        o << "<line x1=\"" << fmt(ax.map(v)) << "\" y1=\"" << fmt(top) << "\" x2=\""
          << fmt(ax.map(v)) << "\" y2=\"" << fmt(H - bottom) << "\"/>\n";
    for (double v : ty)
        o << "<line x1=\"" << fmt(left) << "\" y1=\"" << fmt(ay.map(v)) << "\" x2=\""
          << fmt(W - right) << "\" y2=\"" << fmt(ay.map(v)) << "\"/>\n";
    o << "</g>\n<rect x=\"" << fmt(left) << "\" y=\"" << fmt(top) << "\" width=\""
      << fmt(W - right - left) << "\" height=\"" << fmt(H - bottom - top)
      << "\" fill=\"none\" stroke=\"#333333\"/>\n";
    for (double v : tx)
        o << "<text x=\"" << fmt(ax.map(v)) << "\" y=\"" << fmt(H - bottom + 16)
          << "\" text-anchor=\"middle\">" << tickLabel(v) << "</text>\n";
    for (double v : ty)
        o << "<text x=\"" << fmt(left - 6) << "\" y=\"" << fmt(ay.map(v) + 4)
          << "\" text-anchor=\"end\">" << tickLabel(v) << "</text>\n";
    o << "<text x=\"" << fmt((left + W - right) / 2) << "\" y=\"" << fmt(H - 18)
      << "\" text-anchor=\"middle\">" << xmlEscape(plot.xLabel) << "</text>\n"
      << "<text transform=\"translate(18 " << fmt((top + H - bottom) / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << xmlEscape(plot.yLabel) << "</text>\n";

    // Series, clipped to the plot area.
    o << "<defs><clipPath id=\"area\"><rect x=\"" << fmt(left) << "\" y=\"" << fmt(top)
      << "\" width=\"" << fmt(W - right - left) << "\" height=\"" << fmt(H - bottom - top)
      << "\"/></clipPath></defs>\n<g clip-path=\"url(#area)\">\n";
    std::size_t hidden = 0, colourIndex = 0;
    std::vector<std::string> colours;
    for (const Series& s : plot.series) {
        const std::string c =
            s.color.empty() ? kPalette[colourIndex++ % std::size(kPalette)] : s.color;
        colours.push_back(c);
        std::vector<const Point*> shown;
        for (const Point& p : s.points)
            if (ax.shows(p.x) && ay.shows(p.y))
                shown.push_back(&p);
            else
                ++hidden;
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
            if (!p->label.empty())
                o << "<text x=\"" << fmt(x + 6) << "\" y=\"" << fmt(y - 6)
                  << "\" font-size=\"10\" fill=\"#444444\">" << xmlEscape(p->label) << "</text>\n";
        }
    }
    o << "</g>\n";

    // Legend and notes, right of the plot.
    double ly = top + 10;
    const double lx = W - right + 16;
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        const Series& s = plot.series[i];
        if (s.connect || s.dashed)
            o << "<line x1=\"" << fmt(lx) << "\" y1=\"" << fmt(ly) << "\" x2=\"" << fmt(lx + 22)
              << "\" y2=\"" << fmt(ly) << "\" stroke=\"" << colours[i] << "\" stroke-width=\"1.6\""
              << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
        if (s.markers)
            o << "<circle cx=\"" << fmt(lx + 11) << "\" cy=\"" << fmt(ly) << "\" r=\"4\" fill=\""
              << colours[i] << "\"/>\n";
        o << "<text x=\"" << fmt(lx + 30) << "\" y=\"" << fmt(ly + 4) << "\">" << xmlEscape(s.name)
          << "</text>\n";
        ly += 20;
    }
    std::vector<std::string> notes = plot.notes;
    if (hidden)
        notes.push_back(std::to_string(hidden) + " point(s) not shown (zero or not finite)");
    ly += 8;
    for (const std::string& n : notes) {
        o << "<text x=\"" << fmt(lx) << "\" y=\"" << fmt(ly)
          << "\" font-size=\"11\" fill=\"#333333\">" << xmlEscape(n) << "</text>\n";
        ly += 16;
    }
    o << "</svg>\n";
    return o.str();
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
    const std::string svg = toSvg(plot);
    writeFileAtomically(stem + ".svg", svg);
    writeSvgAsPng(svg, plot.width, plot.height, stem + ".png");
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
