#include "compare/perceptual.h"

#include <string>

#include "src/image/imageio.h"
#include "src/util/error.h"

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
    // OIIO's compare_Yee, in the image I/O module (src/image/imageio.h).
    imageio::YeeResult yee;
    const std::string why =
        imageio::backend().yee(&ref.rgba[0][0], &shown->rgba[0][0], ref.width, ref.height,
                               options.luminance, options.fieldOfView, options.threads, yee);
    if (!why.empty()) throw Error(ExitCode::RenderFailure, "compare: perceptual metric: " + why);
    PerceptualResult r;
    r.failures = yee.failures;
    r.percent = compared ? 100.0 * double(r.failures) / double(compared) : 0.0;
    r.maxError = yee.maxError;
    r.maxX = yee.maxX;
    r.maxY = yee.maxY;
    return r;
}

}  // namespace shadediff::compare
