#include "compare/read.h"

#include <OpenImageIO/imageio.h>

#include <memory>

#include "src/error.h"

namespace shadediff::compare {

ImageFile readImageFile(const std::string& path) {
    ImageFile f;
    try {
        f.frame = readFrame(path);
    } catch (const Error& e) {
        throw Error(e.code(), e.where(), "compare: " + e.message());
    }
    // The header only: the pixels were read above.
    if (std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path)) {
        const OIIO::ImageSpec& spec = in->spec();
        f.hasAlpha = spec.alpha_channel >= 0 || spec.channelindex("A") >= 0;
    } else {
        OIIO::geterror();  // clear OIIO's per-thread error
    }
    return f;
}

}  // namespace shadediff::compare
