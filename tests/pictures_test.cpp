// Every picture shadediff writes, listed once (kPictures), made at the sizes
// the product writes, and the text in each checked against the picture's
// edges (docs/pictures.md):
//   - SVG plots: every <text> element's box, measured with compare/text.h at
//     its font-size and weight (FreeType, DejaVu Sans: what librsvg renders
//     with), at least kEdge user units inside the viewBox, and no two boxes
//     overlapping (point labels aside: points may lie close together); the
//     PNG librsvg renders from it has no ink in its outermost kEdge pixels.
//   - Raster pictures (heatmaps and their scale bars, side-by-sides,
//     attribution maps): each line's ink (RgbImage::texts) at least kEdge
//     pixels inside the image and inside the columns its layout gave it,
//     and no two lines' ink overlapping.
// A picture shadediff starts writing joins kPictures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "compare/images.h"
#include "compare/text.h"
#include "pipeline/sweep.h"
#include "report/plot.h"
#include "report/sweep_report.h"
#include "src/image/frame.h"
#include "temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using compare::RgbImage;

constexpr double kEdge = 4;  // least distance of any text's ink from the picture's edge

// One picture as written: an SVG document (its PNG beside it), or a raster
// picture with the lines of text drawn into it.
struct Made {
    std::string what;  // the picture and its size, for the failure message
    std::string svg;   // the SVG's text, or empty
    fs::path png;      // the PNG rendered from the SVG, when svg is not empty
    RgbImage image;    // a raster picture, when svg is empty
};

// ---- The inputs the pictures are made from ----

// A w x h pair whose test differs from its reference by a ramp, with ids
// when `ids` (so the attribution map has every cause's row), a NaN pixel
// when `nonFinite`.
struct Pair {
    Frame ref, test;
    Pair(int w, int h, bool ids, bool nonFinite) : ref(w, h), test(w, h) {
        if (ids) {
            ref.allocateAovs();
            test.allocateAovs();
        }
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t i = ref.index(x, y);
                ref.rgba[i] = glm::vec4(0.25f, 0.25f, 0.25f, 1);
                test.rgba[i] = ref.rgba[i] + glm::vec4(0, 0.5f * float(x) / float(w), 0, 0);
                if (ids) {
                    ref.objectId[i] = test.objectId[i] = 0;
                    ref.primitiveId[i] = test.primitiveId[i] = std::uint32_t(x / 4);
                    ref.depth[i] = test.depth[i] = 2.0f;
                }
            }
        if (nonFinite) test.rgba[0].r = std::numeric_limits<float>::quiet_NaN();
    }
    compare::CompareResult compare(int channels = 3) const {
        compare::CompareOptions o;
        o.channels = channels;
        o.threads = 1;
        return compare::compareFrames(ref, test, o);
    }
};

// Widths a frame can have, from one pixel to past where the text sizes
// stop growing (48 pixels at 2400 wide).
const int kWidths[] = {1, 7, 16, 64, 200, 319, 320, 333, 480, 640, 1000, 1920, 2400, 4096};

std::vector<Made> heatmaps(const fs::path&) {
    std::vector<Made> out;
    for (int w : kWidths)
        for (int variant = 0; variant < 6; ++variant) {
            // magma, viridis and turbo over R G B; R G B A with a NaN; the
            // signed map (run, validate's probes) with and without a NaN.
            const bool nonFinite = variant == 3 || variant == 5;
            const Pair p(w, 3, false, nonFinite);
            compare::HeatmapOptions h;
            h.threads = 1;
            h.colormap = variant == 1   ? compare::Colormap::Viridis
                         : variant == 2 ? compare::Colormap::Turbo
                                        : compare::Colormap::Magma;
            h.signedMap = variant >= 4;
            if (variant == 5) h.scale = 1.234e-5;  // a long tick label, "+1.23e-05"
            const compare::CompareResult r = p.compare(variant == 3 ? 4 : 3);
            const std::string tag = std::to_string(w) + " wide, variant " + std::to_string(variant);
            out.push_back({"heatmap " + tag, "", {}, compare::renderHeatmap(p.ref, p.test, r, h)});
            out.push_back({"scale bar " + tag, "", {}, compare::renderScaleBar(r, h, w)});
        }
    return out;
}

std::vector<Made> sideBySides(const fs::path&) {
    std::vector<Made> out;
    const std::string longName =
        "/renders/a_reference_render_with_a_rather_long_name_teapot_raytrace_exact_t16.exr";
    for (int w : {1, 7, 16, 40, 64, 200, 333, 400, 640, 1024, 1600})
        for (int maxPanel : {1024, 32})
            for (bool labels : {false, true}) {
                const Pair p(w, 2, false, labels);
                compare::CompareResult r = p.compare();
                if (labels) {
                    r.referenceLabel = longName;
                    r.testLabel = "flat.exr";
                }
                compare::HeatmapOptions h;
                h.threads = 1;
                h.signedMap = labels;
                compare::SideBySideOptions o;
                o.maxPanelWidth = maxPanel;
                out.push_back({"side-by-side " + std::to_string(w) + " wide, panels <= " +
                                   std::to_string(maxPanel) + (labels ? ", long labels" : ""),
                               "",
                               {},
                               compare::renderSideBySide(p.ref, p.test, r, h, o)});
            }
    return out;
}

std::vector<Made> attributionMaps(const fs::path&) {
    std::vector<Made> out;
    for (int w : {1, 64, 419, 420, 640, 1000, 2400, 4096})
        for (bool ids : {true, false}) {
            const Pair p(w, 2, ids, true);
            compare::CompareOptions o;
            o.threads = 1;
            const compare::CompareResult r = compare::compareFrames(p.ref, p.test, o);
            out.push_back(
                {"attribution map " + std::to_string(w) + " wide" + (ids ? "" : ", no ids"),
                 "",
                 {},
                 compare::renderAttributionMap(p.ref, p.test, r, o)});
        }
    return out;
}

// A sweep result as shadediff sweep measures it: `groups` series of
// configurations at tessellations 1..16, named as a sweep names them when
// renderer, reflection, msaa and size vary too (the longest names).
pipeline::SweepResult sweepResult(const std::vector<std::string>& groups) {
    pipeline::SweepResult r;
    r.sceneName = "teapot";
    r.referenceSpp = 16;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        pipeline::SweepSeries s;
        s.name = groups[g];
        std::vector<glm::dvec2> pixel, interior;
        for (double t : {1.0, 2.0, 4.0, 8.0, 16.0}) {
            pipeline::SweepConfig c;
            c.tessellation = t;
            c.width = 480;
            c.height = 360;
            pipeline::SweepMeasured m;
            m.frameMedianMs = 2.0 * t * (1.0 + 0.3 * double(g));
            m.pixel.rmse = 0.02 / std::pow(t, 0.18 + 0.1 * double(g));
            m.interior.rmse = 0.0076 / std::pow(t, 2.08 - 0.5 * double(g));
            m.pareto = g == 0;
            s.configs.push_back(r.configs.size());
            pixel.emplace_back(t, m.pixel.rmse);
            interior.emplace_back(t, m.interior.rmse);
            r.configs.push_back(c);
            r.measured.push_back(m);
        }
        s.pixelFit = compare::fitLogLog(pixel);
        s.interiorFit = compare::fitLogLog(interior);
        r.series.push_back(s);
    }
    pipeline::SweepReference ref;
    ref.kind = "pixel";
    ref.seconds = 12.345;
    r.references.push_back(ref);
    return r;
}

std::vector<Made> sweepPlots(const fs::path& dir) {
    const std::vector<std::vector<std::string>> sweeps = {
        {"flat", "gouraud", "phong"},  // the default sweep: six convergence series
        {"raster gouraud blinn-phong msaa 4 1920x1080",
         "raytrace phong cook-torrance spp 16 640x480", "raster flat phong msaa 16 3840x2160"},
        {"gouraud"},
    };
    std::vector<Made> out;
    for (std::size_t k = 0; k < sweeps.size(); ++k) {
        const fs::path d = dir / ("sweep" + std::to_string(k));
        fs::create_directories(d);
        report::writeSweepReport(sweepResult(sweeps[k]), d.string(), "shadediff sweep teapot");
        for (const char* stem : {"sweep", "sweep-convergence"})
            out.push_back({std::string(stem) + ".svg of sweep " + std::to_string(k),
                           testing::readBytes((d / (std::string(stem) + ".svg")).string()),
                           d / (std::string(stem) + ".png"),
                           {}});
    }
    return out;
}

// bench/scaling_bench's plots: four series, two notes.
std::vector<Made> scalingPlots(const fs::path& dir) {
    plot::Plot p;
    p.title = "Frame time against triangle count (512x512)";
    p.xLabel = "triangles";
    p.yLabel = "time, ms (median of 3)";
    const char* names[] = {"raster frame", "raytrace frame", "raster setup", "raytrace setup"};
    for (int s = 0; s < 4; ++s) {
        plot::Series series;
        series.connect = true;
        series.dashed = s >= 2;
        for (double n : {1e3, 4e3, 1.6e4, 6.4e4, 2.6e5, 1e6})
            series.points.push_back({n, 0.3 * std::pow(n, 0.1 * (s + 1)), ""});
        series.name = std::string(names[s]) + ", slope -0.39";
        p.series.push_back(series);
    }
    p.notes = {"slope k: time ~ n^k (least squares)", "setup: GL upload / Embree build"};
    const fs::path stem = dir / "scaling";
    plot::writePlot(p, stem.string());
    return {
        {"scaling plot", testing::readBytes(stem.string() + ".svg"), stem.string() + ".png", {}}};
}

// Every picture the product writes. A new one joins here.
struct Picture {
    const char* name;
    std::vector<Made> (*make)(const fs::path& dir);
};
const Picture kPictures[] = {
    {"heatmaps and scale bars (run, suite, validate's probes, compare --heatmap/--scale-bar)",
     heatmaps},
    {"side-by-sides (compare --side-by-side)", sideBySides},
    {"attribution maps (run, compare --attribution)", attributionMaps},
    {"sweep plots (sweep.svg/png, sweep-convergence.svg/png)", sweepPlots},
    {"scaling plots (bench/scaling_bench)", scalingPlots},
};

// ---- The checks ----

struct Box {
    std::string text;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool pointLabel = false;
};

bool overlap(const Box& a, const Box& b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

std::string unescape(std::string s) {
    const std::pair<const char*, const char*> entities[] = {
        {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#10;", "\n"}, {"&amp;", "&"}};
    for (const auto& [from, to] : entities)
        for (std::size_t i; (i = s.find(from)) != std::string::npos;)
            s.replace(i, std::string(from).size(), to);
    return s;
}

// Each <text> element's ink box, measured with compare/text.h as the SVG
// places it (x, y, text-anchor, font-size, font-weight, a translate-rotate
// transform); `width` and `height` from the viewBox.
std::vector<Box> svgTextBoxes(const std::string& svg, double& width, double& height) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(svg, m, std::regex(R"(viewBox="0 0 ([\d.]+) ([\d.]+)\")")));
    width = std::stod(m[1]);
    height = std::stod(m[2]);
    EXPECT_TRUE(std::regex_search(svg, m, std::regex(R"(<svg [^>]*font-size="(\d+)\")")));
    const int rootSize = std::stoi(m[1]);
    std::vector<Box> out;
    const std::regex textElement(R"(<text([^>]*)>([^<]*)</text>)");
    const std::regex attribute(R"(([a-z-]+)="([^"]*)\")");
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), textElement);
         it != std::sregex_iterator(); ++it) {
        std::map<std::string, std::string> a;
        const std::string attrs = (*it)[1];
        for (auto at = std::sregex_iterator(attrs.begin(), attrs.end(), attribute);
             at != std::sregex_iterator(); ++at)
            a[(*at)[1]] = (*at)[2];
        Box b;
        b.text = unescape((*it)[2]);
        b.pointLabel = a["class"] == "point-label";
        const int size = a.count("font-size") ? std::stoi(a["font-size"]) : rootSize;
        const compare::text::Face face =
            a["font-weight"] == "bold" ? compare::text::Face::Bold : compare::text::Face::Regular;
        const compare::text::Extent e = compare::text::extent(b.text, size, face);
        const double x = a.count("x") ? std::stod(a["x"]) : 0,
                     y = a.count("y") ? std::stod(a["y"]) : 0;
        const std::string anchor = a["text-anchor"];
        const double pen = anchor == "middle" ? x - e.advance / 2.0
                           : anchor == "end"  ? x - e.advance
                                              : x;
        const double u0 = pen + e.x0, u1 = pen + e.x1, v0 = y + e.y0, v1 = y + e.y1;
        if (a.count("transform")) {
            std::smatch t;
            const std::string transform = a["transform"];
            if (!std::regex_match(
                    transform, t,
                    std::regex(R"(translate\(([-\d.]+) ([-\d.]+)\) rotate\(-90\))"))) {
                ADD_FAILURE() << "a transform the check does not know: " << transform;
                continue;
            }
            // A quarter turn anticlockwise about (tx, ty): (u, v) -> (tx + v, ty - u).
            const double tx = std::stod(t[1]), ty = std::stod(t[2]);
            b.x0 = tx + v0, b.x1 = tx + v1, b.y0 = ty - u1, b.y1 = ty - u0;
        } else {
            b.x0 = u0, b.x1 = u1, b.y0 = v0, b.y1 = v1;
        }
        out.push_back(b);
    }
    return out;
}

std::string where(const Box& b) {
    char s[160];
    std::snprintf(s, sizeof s, "[%.1f, %.1f) x [%.1f, %.1f)", b.x0, b.x1, b.y0, b.y1);
    return "\"" + b.text + "\" at " + s;
}

// The failures of one picture; empty when its text all fits.
std::vector<std::string> check(const Made& made) {
    std::vector<std::string> failures;
    std::vector<Box> boxes;
    double width = 0, height = 0;
    if (!made.svg.empty()) {
        boxes = svgTextBoxes(made.svg, width, height);
        // The PNG as librsvg rendered it: nothing but white near the edges.
        const Frame png = readFrame(made.png.string());
        if (png.width != int(width) || png.height != int(height))
            failures.push_back("the PNG is " + std::to_string(png.width) + "x" +
                               std::to_string(png.height) + ", the SVG's viewBox is not");
        const int e = int(kEdge);
        for (int y = 0; y < png.height; ++y)
            for (int x = 0; x < png.width; ++x)
                if ((x < e || y < e || x >= png.width - e || y >= png.height - e) &&
                    png.at(x, y).r + png.at(x, y).g + png.at(x, y).b < 2.9f) {
                    failures.push_back("the PNG has ink at (" + std::to_string(x) + ", " +
                                       std::to_string(y) + "), within the edge");
                    y = png.height;
                    break;
                }
    } else {
        width = made.image.width;
        height = made.image.height;
        for (const compare::TextBox& t : made.image.texts) {
            const Box b{t.text, double(t.x0), double(t.y0), double(t.x1), double(t.y1), false};
            boxes.push_back(b);
            if (t.x0 < t.slotX0 || t.x1 > t.slotX1)
                failures.push_back(where(b) + " leaves its columns [" + std::to_string(t.slotX0) +
                                   ", " + std::to_string(t.slotX1) + ")");
        }
    }
    if (boxes.empty()) failures.push_back("no text found: the check would see nothing");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const Box& b = boxes[i];
        if (b.x0 < kEdge || b.y0 < kEdge || b.x1 > width - kEdge || b.y1 > height - kEdge)
            failures.push_back(where(b) + " is not " + std::to_string(int(kEdge)) + " inside the " +
                               std::to_string(int(width)) + "x" + std::to_string(int(height)) +
                               " picture");
        for (std::size_t j = i + 1; j < boxes.size(); ++j)
            if (!b.pointLabel && !boxes[j].pointLabel && overlap(b, boxes[j]))
                failures.push_back(where(b) + " overlaps " + where(boxes[j]));
    }
    return failures;
}

TEST(Pictures, NoTextLeavesAnyPictureShadediffWrites) {
    testing::TempDir dir("pictures");
    int pictures = 0;
    for (const Picture& p : kPictures)
        for (const Made& made : p.make(fs::path(dir.file("")))) {
            ++pictures;
            for (const std::string& f : check(made)) ADD_FAILURE() << made.what << ": " << f;
        }
    EXPECT_GT(pictures, 100);
}

// The check can fail: text past the right edge, past the bottom, and a
// rotated label too long for the height are each found.
TEST(Pictures, TheCheckFindsTextOutsideThePicture) {
    const auto svg = [](const std::string& texts) {
        return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"200\" height=\"100\" "
               "viewBox=\"0 0 200 100\" font-size=\"12\">" +
               texts + "</svg>";
    };
    Made made;
    made.what = "a made-up SVG";
    auto failures = [&](const std::string& texts) {
        made.svg = svg(texts);
        testing::TempDir dir("pictures");
        made.png = fs::path(dir.file("p.png"));
        plot::writeSvgAsPng(made.svg, 200, 100, made.png.string());
        return check(made);
    };
    EXPECT_TRUE(failures("<text x=\"10\" y=\"50\">fits</text>").empty());
    EXPECT_FALSE(failures("<text x=\"150\" y=\"50\">cut at the right</text>").empty());
    EXPECT_FALSE(failures("<text x=\"10\" y=\"98\">low</text>").empty());
    EXPECT_FALSE(failures("<text x=\"100\" y=\"50\" text-anchor=\"middle\" font-size=\"15\" "
                          "font-weight=\"bold\">a bold title that is too long</text>")
                     .empty());
    EXPECT_FALSE(failures("<text transform=\"translate(18 50) rotate(-90)\" "
                          "text-anchor=\"middle\">a label longer than the height</text>")
                     .empty());
    EXPECT_FALSE(
        failures("<text x=\"10\" y=\"50\">one</text><text x=\"12\" y=\"52\">two</text>").empty());
    // Raster: ink out of its columns, or out of the image.
    Made raster;
    raster.image.width = 100;
    raster.image.height = 40;
    raster.image.texts = {{"fits", 10, 10, 40, 20, 10, 50}};
    EXPECT_TRUE(check(raster).empty());
    raster.image.texts = {{"too wide", 10, 10, 60, 20, 10, 50}};
    EXPECT_FALSE(check(raster).empty());
    raster.image.texts = {{"cut", 80, 10, 110, 20, 80, 120}};
    EXPECT_FALSE(check(raster).empty());
}

// The measure agrees with what librsvg draws: each line's ink in the PNG
// lies inside its FreeType-measured box, give or take 2 pixels, and fills
// at least 90% of its width.
TEST(Pictures, FreeTypesMeasureIsWhatLibrsvgDraws) {
    const std::vector<std::pair<std::string, std::string>> lines = {
        {"gouraud interior (shading), slope -0.62", ""},
        {"dashed: all pixels, pixel error (supersampled reference)", " font-size=\"11\""},
        {"teapot: convergence with tessellation", " font-size=\"15\" font-weight=\"bold\""},
        {"RMSE against the exact reference", " text-anchor=\"middle\""},
        {"1e-4", " text-anchor=\"end\""},
        {"t=16", " font-size=\"10\""},
    };
    const int W = 600, pitch = 30;
    std::string texts;
    for (std::size_t i = 0; i < lines.size(); ++i)
        texts += std::string("<text x=\"") +
                 (lines[i].second.find("middle") != std::string::npos ? "300"
                  : lines[i].second.find("end") != std::string::npos  ? "580"
                                                                      : "20") +
                 "\" y=\"" + std::to_string(pitch * (i + 1)) + "\"" + lines[i].second + ">" +
                 lines[i].first + "</text>";
    const int H = pitch * int(lines.size() + 1);
    const std::string svg =
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(W) + "\" height=\"" +
        std::to_string(H) + "\" viewBox=\"0 0 " + std::to_string(W) + " " + std::to_string(H) +
        "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"12\">" + texts + "</svg>";
    double width = 0, height = 0;
    const std::vector<Box> boxes = svgTextBoxes(svg, width, height);
    ASSERT_EQ(boxes.size(), lines.size());
    testing::TempDir dir("pictures");
    const fs::path path = fs::path(dir.file("lines.png"));
    plot::writeSvgAsPng(svg, W, H, path.string());
    const Frame png = readFrame(path.string());
    for (std::size_t i = 0; i < lines.size(); ++i) {
        // The ink in this line's band.
        const int band0 = pitch * int(i) + pitch / 2, band1 = band0 + pitch;
        int x0 = W, x1 = -1, y0 = H, y1 = -1;
        for (int y = band0; y < band1; ++y)
            for (int x = 0; x < W; ++x)
                if (png.at(x, y).r < 0.8f) {
                    x0 = std::min(x0, x), x1 = std::max(x1, x + 1);
                    y0 = std::min(y0, y), y1 = std::max(y1, y + 1);
                }
        const Box& b = boxes[i];
        // Never more than 2 pixels past the measure (the layout keeps 6, the
        // check 4); FreeType's hinted advances run up to 5% wide at 11 pixels.
        EXPECT_GE(x0, b.x0 - 2) << b.text;
        EXPECT_LE(x1, b.x1 + 2) << b.text;
        EXPECT_GE(y0, b.y0 - 2) << b.text;
        EXPECT_LE(y1, b.y1 + 2) << b.text;
        EXPECT_GE(x1 - x0, 0.9 * (b.x1 - b.x0)) << b.text;
    }
}

}  // namespace
}  // namespace shadediff
