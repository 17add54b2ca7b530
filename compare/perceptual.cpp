#include "compare/perceptual.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <string>

#include "src/error.h"

namespace shadediff::compare {

PerceptualResult perceptualCompare(const Frame& ref, const Frame& test,
                                   const PerceptualOptions& options) {
    if (ref.width != test.width || ref.height != test.height)
        throw Error(ExitCode::SizeMismatch,
                    "compare: image sizes differ: reference " + std::to_string(ref.width) + "x" +
                        std::to_string(ref.height) + ", test " + std::to_string(test.width) + "x" +
                        std::to_string(test.height));
    const std::size_t n = ref.pixelCount();
    if (!options.mask.empty() && options.mask.size() != n)
        throw Error(ExitCode::SizeMismatch, "compare: the mask does not have the images' size");
    const OIIO::ImageSpec spec(ref.width, ref.height, 4, OIIO::TypeFloat);
    // Wrapped without a copy; the test copied only where a mask replaces pixels.
    OIIO::ImageBuf a(spec, const_cast<glm::vec4*>(ref.rgba.data()));
    Frame masked;
    const Frame* shown = &test;
    std::uint64_t compared = n;
    if (!options.mask.empty()) {
        masked.width = test.width;
        masked.height = test.height;
        masked.rgba = test.rgba;
        compared = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (options.mask[i])
                ++compared;
            else
                masked.rgba[i] = ref.rgba[i];
        }
        shown = &masked;
    }
    OIIO::ImageBuf b(spec, const_cast<glm::vec4*>(shown->rgba.data()));
    OIIO::ImageBufAlgo::CompareResults cr;
    const int failures = OIIO::ImageBufAlgo::compare_Yee(a, b, cr, options.luminance,
                                                         options.fieldOfView, {}, options.threads);
    // (cr.error is not looked at: OIIO 2.4 sets it whenever a pixel fails.)
    if (failures < 0 || a.has_error() || b.has_error())
        throw Error(ExitCode::RenderFailure, "compare: perceptual metric: " + a.geterror() +
                                                 b.geterror() + OIIO::geterror());
    PerceptualResult r;
    r.failures = std::uint64_t(failures);
    r.percent = compared ? 100.0 * double(r.failures) / double(compared) : 0.0;
    r.maxError = cr.maxerror;
    r.maxX = cr.maxx;
    r.maxY = cr.maxy;
    return r;
}

}  // namespace shadediff::compare
