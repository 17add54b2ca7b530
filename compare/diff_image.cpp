#include "compare/diff_image.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <vector>

#include "compare/compare.h"
#include "src/image/imageio.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/parallel.h"

namespace shadediff::compare {
namespace {

std::string extensionOf(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// The OIIO format name for the path; throws Error(Usage) when OIIO has no
// writer for it.
std::string formatFor(const std::string& path) {
    const std::string ext = extensionOf(path);
    if (ext.size() < 2)
        throw Error(ExitCode::Usage, "cannot write " + path + ": no file extension (use .exr)");
    if (!imageio::backend().canWrite(ext.substr(1)))
        throw Error(ExitCode::Usage, "cannot write " + path + ": unknown image format \"" +
                                         std::filesystem::path(path).extension().string() +
                                         "\" (use .exr)");
    return ext.substr(1);
}

}  // namespace

void checkDifferenceImagePath(const std::string& path) {
    formatFor(path);
    resolveOutput(path, OutputKind::Binary);
}

void writeDifferenceImage(const Frame& ref, const Frame& test,
                          const DifferenceImageOptions& options, const std::string& path) {
    const std::string format = formatFor(path);
    if (ref.width != test.width || ref.height != test.height)
        throw Error(ExitCode::SizeMismatch,
                    "compare: image sizes differ: reference " + std::to_string(ref.width) + "x" +
                        std::to_string(ref.height) + ", test " + std::to_string(test.width) + "x" +
                        std::to_string(test.height));
    if (ref.width <= 0 || ref.height <= 0)
        throw Error(ExitCode::BadInput, "cannot write " + path + ": empty image");
    if (options.channels != 3 && options.channels != 4)
        throw Error(ExitCode::Usage, "compare: difference image channels must be 3 or 4");
    const std::size_t n = ref.pixelCount();
    const bool masked = !options.mask.empty();
    if (masked && options.mask.size() != n)
        throw Error(ExitCode::SizeMismatch, "compare: the mask does not have the images' size");

    const int colour = options.channels;
    const int nch = colour + (options.luminance ? 1 : 0);
    std::vector<float> pixels(n * nch);
    const bool absolute = options.absolute;
    const float scale = options.scale;
    const int chunks = parallel::chunkCount(ref.height);
    parallel::forEachChunk(chunks, parallel::workerCount(0, chunks), [&](int chunk, int) {
        const std::size_t begin = std::size_t(chunk) * parallel::kChunkRows * ref.width;
        const std::size_t end =
            std::size_t(std::min(ref.height, (chunk + 1) * parallel::kChunkRows)) * ref.width;
        for (std::size_t i = begin; i < end; ++i) {
            float* out = &pixels[i * nch];
            if (masked && !options.mask[i]) {
                std::fill(out, out + nch, 0.0f);
                continue;
            }
            const glm::vec4 a = ref.rgba[i], b = test.rgba[i];
            for (int c = 0; c < colour; ++c)
                out[c] = scale * (absolute ? std::abs(b[c] - a[c]) : a[c] - b[c]);
            if (options.luminance) {
                const float dy = luminance(a) - luminance(b);
                out[colour] = scale * (absolute ? std::abs(dy) : dy);
            }
        }
    });

    imageio::EncodeRequest r;
    r.format = format;
    r.extension = "." + format;
    r.width = ref.width;
    r.height = ref.height;
    r.channels = nch;
    r.floats = true;
    r.pixels = pixels.data();
    r.channelNames = {"R", "G", "B"};
    if (colour == 4) r.channelNames.push_back("A");
    if (options.luminance) r.channelNames.push_back("Y");
    // The difference is no colour: the alpha channel is data like the others.
    r.noAlpha = true;
    r.strings = {{"oiio:ColorSpace", "linear"},
                 {"compression", "zip"},
                 {"Software", softwareName()},
                 {"ImageDescription",
                  std::string(absolute ? "|test - ref|" : "ref - test") + " per channel" +
                      (options.luminance ? ", Y: luminance difference" : "") +
                      (scale != 1.0f ? ", scaled by " + std::to_string(scale) : "")}};
    imageio::writeEncoded(path, r);
}

}  // namespace shadediff::compare
