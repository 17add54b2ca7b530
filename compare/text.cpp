#include "compare/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "src/util/error.h"

namespace shadediff::compare::text {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFontFiles[] = {"DejaVuSans.ttf", "DejaVuSans-Bold.ttf"};  // by Face

Error textError(const std::string& reason) {
    return Error(ExitCode::RenderFailure, "compare: cannot draw text: " + reason);
}

// The font file: the first `file` under the user's and the system's font
// folders (searched recursively, as OIIO and fontconfig look there).
std::optional<fs::path> findFont(const std::string& file) {
    std::vector<fs::path> dirs;
    if (const char* home = std::getenv("HOME"); home && *home) {
        const char* data = std::getenv("XDG_DATA_HOME");
        dirs.push_back(data && *data ? fs::path(data) / "fonts"
                                     : fs::path(home) / ".local/share/fonts");
        dirs.push_back(fs::path(home) / ".fonts");
    }
    dirs.push_back("/usr/local/share/fonts");
    dirs.push_back("/usr/share/fonts");
    for (const fs::path& dir : dirs) {
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) continue;
        for (fs::recursive_directory_iterator
                 it(dir, fs::directory_options::skip_permission_denied, ec),
             end;
             !ec && it != end; it.increment(ec))
            if (it->path().filename() == file && it->is_regular_file(ec)) return it->path();
    }
    return std::nullopt;
}

// One glyph at one size: FreeType's rendered bitmap (8-bit coverage) and metrics.
struct Glyph {
    int left = 0, top = 0;  // bitmap origin from the pen, pixels (top: upwards)
    int width = 0, rows = 0;
    int advance = 0;                     // pixels (FreeType's 26.6 advance, truncated)
    std::vector<std::uint8_t> coverage;  // rows x width
};

// The faces, each opened when first used, and every glyph rendered so far.
// FreeType faces are not thread-safe: everything here runs under `mutex`.
class Font {
public:
    // Never destroyed: the faces stay open until the process ends, so no
    // static destructor closes them while another exit handler (pango's
    // and fontconfig's release under the sanitizers, report/plot.cpp) or a
    // late caption still uses FreeType.
    static Font& instance() {
        static Font* font = new Font;
        return *font;
    }
    std::mutex mutex;

    // nullptr when FreeType cannot render the character (OIIO skips it too).
    const Glyph* glyph(Face which, char32_t ch, int size) {
        const int f = int(which);
        FT_Face face = open(f);
        const auto key = std::make_tuple(f, size, ch);
        auto it = glyphs_.find(key);
        if (it != glyphs_.end()) return it->second ? &*it->second : nullptr;
        std::optional<Glyph> g;
        if (size != sizes_[f]) {
            if (FT_Set_Pixel_Sizes(face, 0, FT_UInt(size)))
                throw textError("cannot set the font size to " + std::to_string(size));
            sizes_[f] = size;
        }
        if (!FT_Load_Char(face, FT_ULong(ch), FT_LOAD_RENDER)) {
            const FT_GlyphSlot slot = face->glyph;
            g.emplace();
            g->left = slot->bitmap_left;
            g->top = slot->bitmap_top;
            g->width = int(slot->bitmap.width);
            g->rows = int(slot->bitmap.rows);
            g->advance = int(slot->advance.x >> 6);
            g->coverage.resize(std::size_t(g->width) * g->rows);
            for (int j = 0; j < g->rows; ++j)
                std::copy_n(slot->bitmap.buffer + std::ptrdiff_t(slot->bitmap.pitch) * j, g->width,
                            &g->coverage[std::size_t(j) * g->width]);
        }
        it = glyphs_.emplace(key, std::move(g)).first;
        return it->second ? &*it->second : nullptr;
    }

private:
    Font() = default;
    FT_Face open(int f) {
        if (faces_[f]) return faces_[f];
        const std::string file = kFontFiles[f];
        const std::optional<fs::path> path = findFont(file);
        if (!path) throw textError("font " + file.substr(0, file.size() - 4) + " not found");
        if (!library_ && FT_Init_FreeType(&library_)) throw textError("FreeType cannot start");
        if (FT_New_Face(library_, path->c_str(), 0, &faces_[f])) {
            faces_[f] = nullptr;
            throw textError("cannot open the font " + path->string());
        }
        return faces_[f];
    }

    FT_Library library_ = nullptr;
    FT_Face faces_[2] = {nullptr, nullptr};  // by Face
    int sizes_[2] = {0, 0};                  // the size each face is set to
    std::map<std::tuple<int, int, char32_t>, std::optional<Glyph>> glyphs_;
};

// UTF-8 to code points; a malformed sequence's first byte becomes U+FFFD.
std::u32string decode(const std::string& s) {
    std::u32string out;
    std::size_t i = 0;
    while (i < s.size()) {
        const auto b = static_cast<unsigned char>(s[i]);
        std::size_t extra = 0;
        char32_t c = b;
        if (b >= 0x80) {
            if ((b >> 5) == 0x6) {
                extra = 1, c = b & 0x1F;
            } else if ((b >> 4) == 0xE) {
                extra = 2, c = b & 0x0F;
            } else if ((b >> 3) == 0x1E) {
                extra = 3, c = b & 0x07;
            } else {
                out.push_back(0xFFFD);
                ++i;
                continue;
            }
        }
        bool ok = i + extra < s.size();
        for (std::size_t k = 1; ok && k <= extra; ++k) {
            const auto n = static_cast<unsigned char>(s[i + k]);
            ok = (n >> 6) == 0x2;
            c = (c << 6) | (n & 0x3F);
        }
        if (!ok) {
            out.push_back(0xFFFD);
            ++i;
            continue;
        }
        out.push_back(c);
        i += extra + 1;
    }
    return out;
}

// A line laid out from the pen at (0, 0): each glyph with its pen x, and
// the extent [x0, x1) x [y0, y1) of their bitmaps (one pixel wider and
// taller at the end, as OIIO counts it). Caller holds the font's mutex.
struct Layout {
    std::vector<std::pair<int, const Glyph*>> glyphs;
    int x0 = INT_MAX, x1 = INT_MIN, y0 = INT_MAX, y1 = INT_MIN;
    int advance = 0;  // the pen's x after the last glyph
    bool empty() const { return glyphs.empty(); }
};

Layout layout(Font& font, const std::string& line, int size, Face face) {
    Layout l;
    int x = 0, y = 0;
    for (char32_t ch : decode(line)) {
        if (ch == U'\n') {
            x = 0;
            y += size;
            continue;
        }
        const Glyph* g = font.glyph(face, ch, size);
        if (!g) continue;
        l.glyphs.emplace_back(x, g);
        l.y0 = std::min(l.y0, y - g->top);
        l.y1 = std::max(l.y1, y + g->rows - g->top + 1);
        l.x0 = std::min(l.x0, x + g->left);
        l.x1 = std::max(l.x1, x + g->width + g->left + 1);
        x += g->advance;
        l.advance = std::max(l.advance, x);
    }
    return l;
}

}  // namespace

Extent extent(const std::string& line, int size, Face face) {
    Font& font = Font::instance();
    std::lock_guard<std::mutex> lock(font.mutex);
    const Layout l = layout(font, line, size, face);
    if (l.empty()) return {};
    return {l.x0, l.y0, l.x1, l.y1, l.advance};
}

int width(const std::string& line, int size, Face face) { return extent(line, size, face).width(); }

std::vector<std::string> wrap(const std::string& s, int size, int maxWidth, Face face) {
    auto fits = [&](const std::string& line) {
        const Extent e = extent(line, size, face);
        return e.x1 - std::min(e.x0, 0) <= maxWidth;
    };
    std::vector<std::string> words, lines;
    std::size_t i = 0;
    while (i < s.size()) {
        const std::size_t j = s.find(' ', i);
        const std::size_t end = j == std::string::npos ? s.size() : j;
        if (end > i) words.push_back(s.substr(i, end - i));
        i = end + 1;
    }
    std::string line;
    for (std::string w : words) {
        const std::string joined = line.empty() ? w : line + " " + w;
        if (fits(joined)) {
            line = joined;
            continue;
        }
        if (!line.empty()) lines.push_back(line);
        line.clear();
        // The word alone, broken where it must be: as many whole characters
        // as fit, at least one.
        while (!fits(w)) {
            std::size_t n = 0, taken = 0;
            while (n < w.size()) {
                std::size_t next = n + 1;
                while (next < w.size() && (static_cast<unsigned char>(w[next]) & 0xC0) == 0x80)
                    ++next;
                if (taken > 0 && !fits(w.substr(0, next))) break;
                taken = n = next;
            }
            if (taken >= w.size()) break;  // one character, wider than maxWidth
            lines.push_back(w.substr(0, taken));
            w = w.substr(taken);
        }
        line = w;
    }
    if (!line.empty()) lines.push_back(line);
    return lines;
}

Extent draw(RgbImage& image, int x, int y, const std::string& line, int size, const float colour[3],
            Align align) {
    Font& font = Font::instance();
    std::lock_guard<std::mutex> lock(font.mutex);
    const Layout l = layout(font, line, size, Face::Regular);
    if (l.empty()) return {};
    const int w = l.x1 - l.x0, h = l.y1 - l.y0;
    if (align == Align::Right) x -= w;
    if (align == Align::Centre) x -= w / 2 + l.x0;
    // Each glyph's coverage into the line's box (a later glyph's bitmap
    // replaces an earlier one's where they overlap), then blended.
    std::vector<float> cover(std::size_t(w) * h, 0.0f);
    for (const auto& [pen, g] : l.glyphs)
        for (int j = 0; j < g->rows; ++j)
            for (int i = 0; i < g->width; ++i) {
                const int bx = pen + i + g->left - l.x0, by = j - g->top - l.y0;
                cover[std::size_t(by) * w + bx] =
                    g->coverage[std::size_t(j) * g->width + i] / 255.0f;
            }
    const int px0 = std::max(0, x + l.x0), px1 = std::min(image.width, x + l.x1);
    const int py0 = std::max(0, y + l.y0), py1 = std::min(image.height, y + l.y1);
    for (int py = py0; py < py1; ++py)
        for (int px = px0; px < px1; ++px) {
            const float c = cover[std::size_t(py - y - l.y0) * w + (px - x - l.x0)];
            if (c == 0.0f) continue;  // the blend would give the pixel back
            std::uint8_t* p = &image.pixels[(std::size_t(py) * image.width + px) * 3];
            for (int k = 0; k < 3; ++k) {
                // OIIO's byte <-> float conversions: v / 255 in, round half up out.
                const float v = c * colour[k] + (1.0f - c) * (float(p[k]) * (1.0f / 255.0f));
                p[k] = std::uint8_t(std::clamp(v * 255.0f + 0.5f, 0.0f, 255.0f));
            }
        }
    return {x + l.x0, y + l.y0, x + l.x1, y + l.y1, l.advance};
}

}  // namespace shadediff::compare::text
