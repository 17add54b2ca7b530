// Container checks made before OIIO opens a file that claims to be a PNG or
// an EXR (frame_parts.h): both guard against faults found by fuzz/fuzz_image.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>

#include "src/image/frame_parts.h"

namespace shadediff::frame_detail {
namespace {

// OIIO 2.4's PNG reader leaks a string whenever libpng's read comes up short
// (its read callback builds the message in a std::string, then libpng
// longjmps past the string's destructor; found by fuzz/fuzz_image, input in
// tests/fuzz-regressions/image). So a file with the PNG signature is checked
// here before OIIO opens it: its chunks, walked by their lengths, must reach
// IEND inside the file. Only the 8-byte chunk headers are read.
// `in` holds the whole file, `size` bytes, and starts with PNG's signature.
void checkPngChunks(const std::string& path, std::ifstream& in, std::uint64_t size) {
    std::uint64_t offset = 8;  // the signature
    for (;;) {
        // Each chunk: 4-byte big-endian length, 4-byte type, data, 4-byte CRC.
        unsigned char header[8];
        in.seekg(std::streamoff(offset));
        if (size - offset < 12 || !in.read(reinterpret_cast<char*>(header), sizeof header))
            throw readError(path, "truncated PNG: the file ends at byte " + std::to_string(size) +
                                      " before its IEND chunk");
        const std::uint64_t length =
            std::uint64_t(header[0]) << 24 | header[1] << 16 | header[2] << 8 | header[3];
        std::string type(reinterpret_cast<const char*>(header + 4), 4);
        if (type != "IEND")
            for (char& c : type)
                if (!std::isalpha(static_cast<unsigned char>(c))) c = '?';  // printable
        if (length > size - offset - 12)
            throw readError(path, "truncated PNG: chunk \"" + type + "\" at byte " +
                                      std::to_string(offset) + " has " + std::to_string(length) +
                                      " bytes of data, the file ends at byte " +
                                      std::to_string(size));
        if (type == "IEND") return;
        offset += 12 + length;
    }
}

// The bytes a value of `type` takes when OpenEXR 3.1 reads it, or -1 where
// that is its declared size (string, stringvector, types OpenEXR keeps
// opaque). `value` holds the declared bytes; a value that runs past them
// takes value.size() + 1.
std::int64_t exrValueSize(const std::string& type, const std::string& value) {
    static const std::pair<const char*, int> fixed[] = {
        {"box2i", 16},
        {"box2f", 16},
        {"v2i", 8},
        {"v2f", 8},
        {"v2d", 16},
        {"v3i", 12},
        {"v3f", 12},
        {"v3d", 24},
        {"int", 4},
        {"float", 4},
        {"double", 8},
        {"compression", 1},
        {"lineOrder", 1},
        {"envmap", 1},
        {"m33f", 36},
        {"m44f", 64},
        {"m33d", 72},
        {"m44d", 128},
        {"chromaticities", 32},
        {"keycode", 28},
        {"timecode", 8},
        {"rational", 8},
        {"tiledesc", 9},
        {"deepImageState", 1},
    };
    for (const auto& [name, bytes] : fixed)
        if (type == name) return bytes;
    const std::int64_t past = std::int64_t(value.size()) + 1;
    if (type == "chlist") {  // channels (name, nul, 16 bytes) up to an empty name
        std::size_t at = 0;
        while (at < value.size() && value[at] != '\0') {
            const std::size_t nul = value.find('\0', at);
            if (nul == std::string::npos || value.size() - nul < 17) return past;
            at = nul + 17;
        }
        return at < value.size() ? std::int64_t(at) + 1 : past;
    }
    if (type == "preview") {  // width, height, then 4 bytes per pixel
        if (value.size() < 8) return past;
        const auto u32 = [&](std::size_t i) {
            const auto b = [&](std::size_t k) { return std::uint64_t(std::uint8_t(value[i + k])); };
            return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
        };
        return std::int64_t(std::min<std::uint64_t>(8 + 4 * u32(0) * u32(4), past));
    }
    return -1;
}

// OpenEXR 3.1 allocates each header attribute at the size the file declares
// (up to 2 GiB) before it finds the file too short: a 431-byte file took 3.5 s
// and gigabytes to fail in OIIO's open (found by fuzz/fuzz_image, input in
// tests/fuzz-regressions/image). So a file with the EXR magic number has its
// header walked here first: every attribute (name, type, 4-byte size, value)
// must end inside the file. Headers only; the pixel data is OpenEXR's.
// OpenEXR reads a value of a known type by what the type holds, not by the
// declared size: a chlist up to its empty channel name, a box2i as 16 bytes
// (a 206-byte chlist whose channels ran on let the next "attribute" declare
// 1.7 GB: 10 s in OpenEXR, found by fuzz/fuzz_image). So a value of a known
// type must take exactly the size it declares, as every writer makes it.
// `in` holds the whole file, `size` bytes; `start` is its first 8 bytes: the
// EXR magic number and the version field.
void checkExrHeader(const std::string& path, std::ifstream& in, std::uint64_t size,
                    const unsigned char (&start)[8]) {
    in.seekg(sizeof start);
    const bool multipart = start[5] & 0x10;  // version flags, bit 12
    const auto truncated = [&](const std::string& what) {
        return readError(
            path, "truncated EXR: " + what + ", the file ends at byte " + std::to_string(size));
    };
    // A nul-terminated name of at most 255 characters; "" ends a header.
    // Bytes other than printable ASCII are shown as '?'.
    const auto readName = [&](const char* what) {
        const std::uint64_t at = std::uint64_t(in.tellg());
        std::string name;
        for (char c; in.get(c);) {
            if (c == '\0') return name;
            if (name.size() == 255) break;
            name += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
        }
        throw truncated(std::string("the ") + what + " at byte " + std::to_string(at) +
                        " has no end within 255 bytes");
    };
    // A multi-part file has one header per part, each ended by an empty name,
    // and an empty header after the last.
    do {
        for (std::string name = readName("attribute name"); !name.empty();
             name = readName("attribute name")) {
            const std::string type = readName("attribute type");
            unsigned char b[4];
            if (!in.read(reinterpret_cast<char*>(b), 4))
                throw truncated("attribute \"" + name + "\" has no size");
            const std::int32_t length = std::int32_t(std::uint32_t(b[0]) | b[1] << 8 | b[2] << 16 |
                                                     std::uint32_t(b[3]) << 24);
            const std::uint64_t at = std::uint64_t(in.tellg());
            if (length < 0 || std::uint64_t(length) > size - at)
                throw truncated("attribute \"" + name + "\" (" + type + ") at byte " +
                                std::to_string(at) + " declares " + std::to_string(length) +
                                " bytes");
            std::string value;
            if (type == "chlist" || type == "preview") {
                value.resize(std::size_t(length));
                in.read(value.data(), length);
            }
            const std::int64_t takes = exrValueSize(type, value);
            if (takes >= 0 && takes != length)
                throw readError(path, "malformed EXR: attribute \"" + name + "\" (" + type +
                                          ") at byte " + std::to_string(at) + " declares " +
                                          std::to_string(length) + " bytes, its value takes " +
                                          (takes > length ? "more" : std::to_string(takes)));
            in.seekg(std::streamoff(at + std::uint64_t(length)));
        }
    } while (multipart && in.peek() != 0 && in.peek() != std::char_traits<char>::eof());
}

}  // namespace

void checkContainer(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char start[8];
    if (!in.read(reinterpret_cast<char*>(start), sizeof start)) return;
    in.seekg(0, std::ios::end);
    const std::uint64_t size = std::uint64_t(in.tellg());
    if (std::memcmp(start, "\x89PNG\r\n\x1a\n", 8) == 0) checkPngChunks(path, in, size);
    if (std::memcmp(start, "\x76\x2f\x31\x01", 4) == 0) checkExrHeader(path, in, size, start);
}

}  // namespace shadediff::frame_detail
