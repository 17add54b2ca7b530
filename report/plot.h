// Plots for measurements (shadediff sweep, bench/scaling): scatter series on
// linear or logarithmic axes, written as SVG (text, made here) and PNG (the
// same SVG rendered by librsvg). Plain data in; no measurement logic here.
//
// The layout measures every text with compare/text.h (FreeType, DejaVu
// Sans, at the SVG's font-size) and keeps its ink at least 6 user units
// inside the image: the legend column is as wide as its widest entry (up to
// 42% of the width), longer entries, notes, titles and axis labels wrap,
// point labels turn to the left or below near the plot's edges, and the
// document grows taller when the legend needs it (docs/pictures.md).
#pragma once

#include <string>
#include <vector>

#include "compare/figures.h"

namespace shadediff::plot {

// `s` as XML text or an attribute value (SVG, JUnit): & < > " escaped, a
// newline as &#10;, other control characters (not allowed in XML 1.0) dropped.
std::string xmlEscape(const std::string& s);

struct Point {
    double x = 0, y = 0;
    std::string label;  // drawn beside the marker; empty for none
};

struct Series {
    std::string name;  // legend entry
    std::vector<Point> points;
    bool connect = false;  // join the points in the given order with a line
    bool markers = true;
    bool dashed = false;
    std::string color;  // "#rrggbb"; empty: the next colour of the palette
};

struct Plot {
    std::string title;
    std::string xLabel, yLabel;
    bool logX = true, logY = true;
    std::vector<Series> series;
    std::vector<std::string> notes;  // extra lines under the legend
    int width = 900, height = 560;   // SVG user units = PNG pixels; height: at least
};

// A standalone SVG document, `width` x `height` user units (its viewBox).
struct Svg {
    std::string text;
    int width = 0, height = 0;
};

// The plot as a standalone SVG document: plot.width wide, plot.height high
// or more where the legend needs it. Points that a log axis cannot show
// (<= 0, or not finite) are left out and counted in a note.
Svg toSvg(const Plot& plot);

// Writes `stem`.svg and `stem`.png (toSvg's size), each atomically. Throws Error(BadInput)
// naming the file that cannot be written, Error(RenderFailure) when librsvg
// cannot render the SVG.
void writePlot(const Plot& plot, const std::string& stem);

// Renders an SVG document to 8-bit RGB on white, `width` x `height` pixels,
// and writes it as PNG to `path` (atomically).
void writeSvgAsPng(const std::string& svg, int width, int height, const std::string& path);

// compare::fitLogLog of the points' (x, y): y ~ x^slope.
using LogLogFit = compare::LogLogFit;
LogLogFit fitLogLog(const std::vector<Point>& points);

}  // namespace shadediff::plot
