#include "compare/read.h"

#include "src/image/imageio.h"
#include "src/util/error.h"

namespace shadediff::compare {

ImageFile readImageFile(const std::string& path) {
    ImageFile f;
    try {
        f.frame = readFrame(path);
    } catch (const Error& e) {
        throw Error(e.code(), e.where(), "compare: " + e.message());
    }
    // The header only (the pixels were read above), in the image I/O module.
    const imageio::ImageHeader header = imageio::backend().header(path);
    f.hasAlpha = header.hasAlpha;
    f.floatColour = header.floatColour;
    return f;
}

}  // namespace shadediff::compare
