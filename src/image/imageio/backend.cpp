// The image I/O module's table (src/image/imageio.h): everything shadediff asks of
// OpenImageIO, on plain data.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "src/image/imageio.h"
#include "src/image/imageio/oiio_parts.h"

namespace shadediff::imageio {
namespace {

using OIIO::ImageBuf;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

// Encoded in memory because OIIO 2.4's PNG writer ignores failed writes (a
// full disk gives a truncated file and success): writeOutput checks every
// write of the bytes.
std::string encode(const EncodeRequest& r, std::vector<unsigned char>& out) {
    ImageSpec spec(r.width, r.height, r.channels, r.floats ? OIIO::TypeFloat : OIIO::TypeUInt8);
    if (!r.channelNames.empty()) spec.channelnames = r.channelNames;
    if (r.noAlpha) spec.alpha_channel = -1;
    for (const auto& [name, value] : r.strings) spec.attribute(name, value);
    for (const auto& [name, value] : r.ints) spec.attribute(name, value);
    out.clear();
    OIIO::Filesystem::IOVecOutput memory(out);  // outlives `file`
    std::unique_ptr<OIIO::ImageOutput> file = OIIO::ImageOutput::create(r.format);
    if (!file) return frame_detail::oneLine(OIIO::geterror());
    if (!file->set_ioproxy(&memory)) return "cannot encode " + r.extension + " in memory";
    if (!file->open("image" + r.extension, spec)) return frame_detail::oneLine(file->geterror());
    bool ok = file->write_image(spec.format, r.pixels);
    ok = file->close() && ok;
    // Always fetched: OIIO also leaves messages after success, e.g. the TIFF
    // writer's "failed TIFFWriteCustomDirectory() of the Exif data".
    const std::string reason = file->geterror();
    if (ok) return {};
    return reason.empty() ? "encoding failed" : frame_detail::oneLine(reason);
}

bool canWrite(const std::string& format) {
    if (std::unique_ptr<OIIO::ImageOutput> probe = OIIO::ImageOutput::create(format)) return true;
    OIIO::geterror();  // clear OIIO's per-thread error
    return false;
}

ImageHeader header(const std::string& path) {
    ImageHeader h;
    if (std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path)) {
        const ImageSpec& spec = in->spec();
        h.hasAlpha = spec.alpha_channel >= 0 || spec.channelindex("A") >= 0;
        const int colour = spec.nchannels > 0 ? std::max(0, spec.channelindex("R")) : -1;
        if (colour >= 0) {
            const OIIO::TypeDesc t = spec.channelformat(colour);
            h.floatColour = t.basetype == OIIO::TypeDesc::HALF ||
                            t.basetype == OIIO::TypeDesc::FLOAT ||
                            t.basetype == OIIO::TypeDesc::DOUBLE;
        }
        return h;
    }
    OIIO::geterror();  // clear OIIO's per-thread error
    return h;
}

std::string yee(const float* a, const float* b, int w, int h, float luminance, float fieldOfView,
                int threads, YeeResult& result) {
    const ImageSpec spec(w, h, 4, OIIO::TypeFloat);
    // Wrapped without a copy.
    ImageBuf bufA(spec, const_cast<float*>(a));
    ImageBuf bufB(spec, const_cast<float*>(b));
    OIIO::ImageBufAlgo::CompareResults cr;
    const int failures =
        OIIO::ImageBufAlgo::compare_Yee(bufA, bufB, cr, luminance, fieldOfView, {}, threads);
    // (cr.error is not looked at: OIIO 2.4 sets it whenever a pixel fails.)
    if (failures < 0 || bufA.has_error() || bufB.has_error()) {
        const std::string why = bufA.geterror() + bufB.geterror() + OIIO::geterror();
        return why.empty() ? "failed" : frame_detail::oneLine(why);
    }
    result.failures = std::uint64_t(failures);
    result.maxError = cr.maxerror;
    result.maxX = cr.maxx;
    result.maxY = cr.maxy;
    return {};
}

std::string resize(const void* pixels, bool floats, int w, int h, int channels, int nw, int nh,
                   int threads, std::vector<unsigned char>& out) {
    const TypeDesc type = floats ? OIIO::TypeFloat : OIIO::TypeUInt8;
    const ImageBuf src(ImageSpec(w, h, channels, type), const_cast<void*>(pixels));
    const ImageBuf scaled = OIIO::ImageBufAlgo::resize(
        src, "", 0.0f, OIIO::ROI(0, nw, 0, nh, 0, 1, 0, channels), threads);
    if (scaled.has_error()) return frame_detail::oneLine(scaled.geterror());
    out.resize(std::size_t(nw) * nh * channels * type.size());
    if (!scaled.get_pixels(OIIO::ROI(0, nw, 0, nh, 0, 1, 0, channels), type, out.data()))
        return frame_detail::oneLine(scaled.geterror());
    return {};
}

constexpr Backend kBackend = {readFrameWithOiio, encode, canWrite, header, yee, resize};

}  // namespace
}  // namespace shadediff::imageio

// The entry point src/image/imageio.cpp looks up: the table, if this module was
// built for the caller's layout.
extern "C" __attribute__((visibility("default"))) const shadediff::imageio::Backend*
shadediff_imageio_backend(int version) {
    return version == shadediff::imageio::kBackendVersion ? &shadediff::imageio::kBackend : nullptr;
}
