// Text for the pictures' captions and legends, drawn with FreeType in the
// DejaVuSans font (Debian fonts-dejavu-core) the way OIIO's
// ImageBufAlgo::text_size and render_text measure and draw it: the same
// glyph bitmaps, extent, alignment and blend, so the pictures are the same
// bytes (for ASCII text: OIIO 2.4 decodes other UTF-8 wrongly, e acute as
// ')', where this decodes UTF-8). Here the font is opened once and each glyph rendered once per
// size (OIIO searches the font folders and opens the face on every call), and drawing a heatmap
// does not load OIIO. Internal to the compare module.
#pragma once

#include <string>

#include "compare/images.h"

namespace shadediff::compare::text {

enum class Align { Left, Centre, Right };  // of the text's extent, against x

// The width in pixels of `line` (UTF-8) at `size` pixels: its glyph bitmaps'
// extent, pen advancing by each glyph's advance, plus one pixel (as OIIO's
// text_size). 0 for a line with no glyphs. Throws Error(RenderFailure) when
// the font cannot be found or opened.
int width(const std::string& line, int size);

// Blends `line` into `image` with its baseline at y: where a glyph covers a
// pixel by c (0..1), the pixel becomes c * colour + (1 - c) * pixel, in
// [0, 1] units, rounded to the byte. Glyphs outside the image are clipped.
// Throws as width().
void draw(RgbImage& image, int x, int y, const std::string& line, int size, const float colour[3],
          Align align);

}  // namespace shadediff::compare::text
