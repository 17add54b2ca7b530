// libFuzzer target: an image file through what `shadediff compare` does
// with it: readImageFile (readFrame: OIIO, colour decoding, shadediff's AOV
// channels), then compareFrames, attributePixels, the heatmaps and the
// attribution map against a second frame made from the first (its pixels in
// reverse order, AOVs included: same size, other values and ids, so masks,
// per-object statistics and causes all have work to do), and the JSON text.
//
// The file is named by its magic number (.exr, .png, else .img), so OIIO
// opens it as the format it claims to be. Anything thrown other than
// shadediff::Error is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "compare/compare.h"
#include "compare/images.h"
#include "compare/json.h"
#include "compare/read.h"
#include "fuzz/fuzz_files.h"
#include "src/image/imageio.h"
#include "src/util/error.h"

namespace {

std::string extensionFor(std::string_view bytes) {
    if (bytes.substr(0, 4) == std::string_view("\x76\x2f\x31\x01", 4)) return ".exr";
    if (bytes.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return ".png";
    return ".img";
}

template <typename T>
void reversePlane(std::vector<T>& plane) {
    std::reverse(plane.begin(), plane.end());
}

void exercise(const std::string& path) {
    using namespace shadediff;
    const compare::ImageFile ref = compare::readImageFile(path);
    compare::ImageFile test = ref;
    reversePlane(test.frame.rgba);
    reversePlane(test.frame.depth);
    reversePlane(test.frame.normal);
    reversePlane(test.frame.objectId);
    reversePlane(test.frame.primitiveId);

    compare::CompareOptions options;
    options.channels = compare::comparedChannels(ref, test);
    options.threads = 1;
    options.warnThreshold = 1e-3;
    options.objectNames = {"a", "b"};
    options.objectMaterials = {"m", "m"};
    const compare::CompareResult result = compare::compareFrames(ref.frame, test.frame, options);
    (void)compare::attributePixels(ref.frame, test.frame, options);
    compare::HeatmapOptions heat;
    heat.threads = 1;
    (void)compare::renderHeatmap(ref.frame, test.frame, result, heat);
    heat.signedMap = true;
    (void)compare::renderHeatmap(ref.frame, test.frame, result, heat);
    (void)compare::renderAttributionMap(ref.frame, test.frame, result, options);
    (void)compare::toJsonText(result);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The image I/O module (src/image/imageio.h) must load: without it every
    // input would end in the same Error and nothing of OIIO would be fuzzed.
    // Its failure to load is thrown out of here, a finding.
    static const bool loaded = (shadediff::imageio::backend(), true);
    (void)loaded;
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const std::string path = shadediff::fuzz::scratchDirectory() + "/fuzz" + extensionFor(bytes);
    shadediff::fuzz::writeScratchFile(path, bytes);
    try {
        exercise(path);
    } catch (const shadediff::Error&) {
        // An unreadable image, answered with a message: the expected outcome.
    }
    return 0;
}
