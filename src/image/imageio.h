// The image I/O that needs OpenImageIO (readFrame, formats other than EXR
// and PNG, Yee's metric, resizing), behind one table of plain functions in
// a module of its own, libshadediff_imageio.so, opened on first use.
//
// Debian's OIIO brings in 261 shared libraries (its every plugin's: FFmpeg,
// OpenCV, DCMTK, OpenVDB, ...), and loading them took 0.33 s of every
// process's start, `shadediff --version` included. EXR and PNG are written
// without OIIO (OpenEXR, src/image/png.h), so `run`, `render`, `sweep` and the
// other writers never load it; what reads an image or writes another format
// pays the load once, when it first needs it.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "src/image/frame.h"

namespace shadediff::imageio {

// A picture to encode in memory, as OIIO's ImageOutput writes it.
struct EncodeRequest {
    std::string format;     // OIIO's format name: "tiff", "jpeg", "bmp", "hdr", "openexr", ...
    std::string extension;  // ".tif": names the in-memory file for the encoder
    int width = 0, height = 0, channels = 0;
    bool floats = false;  // pixels: float32 when true, else uint8; interleaved, rows top down
    const void* pixels = nullptr;
    std::vector<std::string> channelNames;  // empty: OIIO's defaults
    bool noAlpha = false;                   // true: no channel is alpha (all are data)
    std::vector<std::pair<std::string, std::string>> strings;  // header attributes
    std::vector<std::pair<std::string, int>> ints;
};

// What an image file's header says; all false when it cannot be read.
struct ImageHeader {
    bool hasAlpha = false;     // a channel is alpha
    bool floatColour = false;  // the colour channels are floating point (half, float, double)
};

// compare_Yee's figures (OIIO ImageBufAlgo::compare_Yee).
struct YeeResult {
    std::uint64_t failures = 0;
    double maxError = 0;
    int maxX = 0, maxY = 0;
};

// The module's functions. Errors: those returning std::string return "" or
// the reason (one line); readFrame throws Error as frame.h says.
struct Backend {
    // frame.h's readFrame.
    Frame (*readFrame)(const std::string& path, FrameInfo* info);
    // The file `request` describes, into `out`.
    std::string (*encode)(const EncodeRequest& request, std::vector<unsigned char>& out);
    // Whether OIIO has a writer for the format (name or extension without the dot).
    bool (*canWrite)(const std::string& format);
    // The image file's header, read without its pixels.
    ImageHeader (*header)(const std::string& path);
    // Yee's perceptual metric on two linear RGBA float images of w x h.
    std::string (*yee)(const float* a, const float* b, int w, int h, float luminance,
                       float fieldOfView, int threads, YeeResult& result);
    // `pixels` (w x h, `channels`, uint8 or float32 as `floats`) resized to
    // nw x nh by OIIO's default filter, in the same type, into `out`.
    std::string (*resize)(const void* pixels, bool floats, int w, int h, int channels, int nw,
                          int nh, int threads, std::vector<unsigned char>& out);
};

// Raised when a Backend's layout changes: a module of another layout is refused.
inline constexpr int kBackendVersion = 2;

// The module's table, loaded on the first call (thread-safe). Looked for at
// $SHADEDIFF_IMAGEIO when set, else, in a shared object that links core
// (the Python extension), beside that object, else beside the executable (../lib/shadediff
// from its folder, as installed and as in the build tree), else in the
// installed library folder. Throws Error(RenderFailure) naming where it
// looked when the module cannot be loaded.
const Backend& backend();

// Encodes `request` with backend().encode, then writes the bytes to `path`
// through writeOutput (src/util/files.h: through links, into devices and FIFOs,
// `-` is stdout, a regular file replaced atomically). Throws
// Error(BadInput) "cannot write PATH: reason" when encoding fails.
void writeEncoded(const std::string& path, const EncodeRequest& request);

}  // namespace shadediff::imageio
