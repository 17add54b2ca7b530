#include "src/image/png.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "src/util/error.h"
#include "src/util/parallel.h"

namespace shadediff {

namespace {

constexpr std::size_t kStripBytes = std::size_t(1) << 20;  // raw bytes per strip, about

void putU32(std::vector<unsigned char>& out, std::uint32_t v) {
    const unsigned char b[4] = {static_cast<unsigned char>(v >> 24),
                                static_cast<unsigned char>(v >> 16),
                                static_cast<unsigned char>(v >> 8), static_cast<unsigned char>(v)};
    out.insert(out.end(), b, b + 4);
}

// One chunk: length, type, data, CRC-32 of type and data (PNG spec, 5.3).
void putChunk(std::vector<unsigned char>& out, const char type[4], const unsigned char* data,
              std::size_t size) {
    putU32(out, static_cast<std::uint32_t>(size));
    const auto* t = reinterpret_cast<const unsigned char*>(type);
    out.insert(out.end(), t, t + 4);
    if (size) out.insert(out.end(), data, data + size);
    uLong crc = crc32(0L, t, 4);
    if (size) crc = crc32_z(crc, data, size);
    putU32(out, static_cast<std::uint32_t>(crc));
}

// A strip's deflated bytes, and the Adler-32 of its raw (filtered) bytes.
struct Strip {
    std::vector<unsigned char> deflated;
    uLong adler = 1;
    std::size_t rawSize = 0;
};

// Deflates rows [y0, y1), each preceded by its filter type byte (0: none),
// as raw deflate: ended by a sync flush (an empty stored block, byte
// aligned, not final) so the next strip may follow, or by the final block.
Strip deflateStrip(const std::uint8_t* pixels, std::size_t rowBytes, int y0, int y1, bool last,
                   int level) {
    Strip s;
    std::vector<unsigned char> raw((rowBytes + 1) * std::size_t(y1 - y0));
    for (int y = y0; y < y1; ++y) {
        unsigned char* row = &raw[(rowBytes + 1) * std::size_t(y - y0)];
        row[0] = 0;
        std::memcpy(row + 1, pixels + rowBytes * std::size_t(y), rowBytes);
    }
    s.rawSize = raw.size();
    s.adler = adler32_z(1L, raw.data(), raw.size());
    z_stream z{};
    if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw Error(ExitCode::BadInput, "PNG: zlib cannot start deflating");
    s.deflated.resize(deflateBound(&z, raw.size()) + 16);
    z.next_in = raw.data();
    z.avail_in = static_cast<uInt>(raw.size());
    z.next_out = s.deflated.data();
    z.avail_out = static_cast<uInt>(s.deflated.size());
    const int r = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
    const bool done = last ? r == Z_STREAM_END : (r == Z_OK && z.avail_in == 0 && z.avail_out > 0);
    s.deflated.resize(z.total_out);
    deflateEnd(&z);
    if (!done) throw Error(ExitCode::BadInput, "PNG: zlib could not deflate a strip");
    return s;
}

}  // namespace

std::vector<unsigned char> encodePng(const std::uint8_t* pixels, int width, int height,
                                     int channels, const PngOptions& options) {
    if (width <= 0 || height <= 0 || width > (1 << 24) || height > (1 << 24) ||
        !(channels == 1 || channels == 3 || channels == 4))
        throw Error(ExitCode::BadInput, "PNG: invalid image (" + std::to_string(width) + "x" +
                                            std::to_string(height) + ", " +
                                            std::to_string(channels) + " channels)");
    const std::size_t rowBytes = std::size_t(width) * channels;
    const int rowsPerStrip = int(std::clamp<std::size_t>(kStripBytes / (rowBytes + 1), 1, height));
    const int strips = (height + rowsPerStrip - 1) / rowsPerStrip;
    const int level = std::clamp(options.level, 0, 9);
    std::vector<Strip> deflated(strips);
    parallel::forEachChunk(strips, parallel::workerCount(options.threads, strips), [&](int k, int) {
        const int y0 = k * rowsPerStrip;
        const int y1 = std::min(height, y0 + rowsPerStrip);
        deflated[k] = deflateStrip(pixels, rowBytes, y0, y1, k + 1 == strips, level);
    });

    std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<unsigned char> header;
    putU32(header, static_cast<std::uint32_t>(width));
    putU32(header, static_cast<std::uint32_t>(height));
    const unsigned char colourType = channels == 1 ? 0 : channels == 3 ? 2 : 6;
    header.insert(header.end(),
                  {8, colourType, 0, 0, 0});  // depth, type, deflate, adaptive, no interlace
    putChunk(out, "IHDR", header.data(), header.size());
    // sRGB with the fallbacks the spec recommends beside it: gamma 1/2.2
    // (45455 / 100000) and the sRGB primaries and white point (x 100000).
    std::vector<unsigned char> gamma;
    putU32(gamma, 45455);
    putChunk(out, "gAMA", gamma.data(), gamma.size());
    const unsigned char intent = 3;  // absolute colorimetric, as OIIO writes it
    putChunk(out, "sRGB", &intent, 1);
    std::vector<unsigned char> chrm;
    for (std::uint32_t v : {31270u, 32900u, 64000u, 33000u, 30000u, 60000u, 15000u, 6000u})
        putU32(chrm, v);
    putChunk(out, "cHRM", chrm.data(), chrm.size());

    // The zlib stream: header (deflate, 32 KiB window, level class fastest),
    // the strips, the Adler-32 of everything they hold.
    uLong adler = deflated[0].adler;
    for (int k = 1; k < strips; ++k)
        adler =
            adler32_combine(adler, deflated[k].adler, static_cast<z_off_t>(deflated[k].rawSize));
    for (int k = 0; k < strips; ++k) {
        std::vector<unsigned char>& d = deflated[k].deflated;
        if (k == 0) d.insert(d.begin(), {0x78, 0x01});
        if (k + 1 == strips) putU32(d, static_cast<std::uint32_t>(adler));
        putChunk(out, "IDAT", d.data(), d.size());
        d = {};
    }
    putChunk(out, "IEND", nullptr, 0);
    return out;
}

}  // namespace shadediff
