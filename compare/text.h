// Text for the pictures' captions and legends, drawn with FreeType in the
// DejaVuSans font (Debian fonts-dejavu-core) the way OIIO's
// ImageBufAlgo::text_size and render_text measure and draw it: the same
// glyph bitmaps, extent, alignment and blend, so the pictures are the same
// bytes (for ASCII text: OIIO 2.4 decodes other UTF-8 wrongly, e acute as
// ')', where this decodes UTF-8). Here the font is opened once and each glyph rendered once per
// size (OIIO searches the font folders and opens the face on every call), and drawing a heatmap
// does not load OIIO. The compare module's pictures draw with it; report/plot.cpp measures its
// SVG text with it (the font librsvg renders those with), so one measure sizes every picture.
#pragma once

#include <string>
#include <vector>

#include "compare/images.h"

namespace shadediff::compare::text {

enum class Align { Left, Centre, Right };  // of the text's extent, against x

// DejaVuSans.ttf, or DejaVuSans-Bold.ttf (an SVG's font-weight="bold").
enum class Face { Regular, Bold };

// Where a line's ink lies, in pixels from its pen's start on the baseline,
// y down: [x0, x1) x [y0, y1), the glyph bitmaps' extent one pixel wider and
// taller (as OIIO counts it); all 0 for a line with no glyphs. advance: how
// far the pen moves over the line (the sum of the glyphs' advances), what an
// SVG text-anchor centres or ends.
struct Extent {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int advance = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x1 <= x0; }
};

// The extent of `line` (UTF-8) at `size` pixels. Throws Error(RenderFailure)
// when the font cannot be found or opened.
Extent extent(const std::string& line, int size, Face face = Face::Regular);

// extent(line, size).width(): as OIIO's text_size. 0 for a line with no glyphs.
int width(const std::string& line, int size, Face face = Face::Regular);

// `s` broken at spaces into lines at most maxWidth pixels wide at `size`,
// each measured from its pen's start or its ink's, whichever is further
// left, to its ink's end; a word too wide alone is broken between
// characters (UTF-8 sequences whole; a character wider than maxWidth gets a
// line of its own). No lines for a text without words. Throws as extent().
std::vector<std::string> wrap(const std::string& s, int size, int maxWidth,
                              Face face = Face::Regular);

// Blends `line` into `image` with its baseline at y: where a glyph covers a
// pixel by c (0..1), the pixel becomes c * colour + (1 - c) * pixel, in
// [0, 1] units, rounded to the byte. Glyphs outside the image are clipped.
// Returns where the ink went, in image pixels, before clipping (empty for a
// line with no glyphs). Throws as extent().
Extent draw(RgbImage& image, int x, int y, const std::string& line, int size, const float colour[3],
            Align align);

}  // namespace shadediff::compare::text
