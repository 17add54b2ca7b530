#include "compare/select.h"

#include <cctype>

#include "src/util/error.h"

namespace shadediff::compare {

unsigned parseChannelList(const std::string& list) {
    static const std::string kNames = "RGBA";
    unsigned mask = 0;
    for (char c : list) {
        if (c == ',' || c == ' ') continue;
        const std::size_t k = kNames.find(char(std::toupper(static_cast<unsigned char>(c))));
        if (k == std::string::npos)
            throw Error(ExitCode::Usage, "compare: --channels " + list + ": unknown channel '" +
                                             std::string(1, c) + "' (use R, G, B, A)");
        mask |= 1u << k;
    }
    if (mask == 0) throw Error(ExitCode::Usage, "compare: --channels: no channel named");
    return mask;
}

std::vector<std::string> channelNames(unsigned channelMask) {
    static const char* kNames[4] = {"R", "G", "B", "A"};
    std::vector<std::string> names;
    for (int c = 0; c < 4; ++c)
        if (channelMask & (1u << c)) names.emplace_back(kNames[c]);
    return names;
}

void clearUnselectedChannels(Frame& frame, unsigned channelMask) {
    glm::vec4 keep(0.0f);
    for (int c = 0; c < 4; ++c) keep[c] = (channelMask & (1u << c)) ? 1.0f : 0.0f;
    for (glm::vec4& v : frame.rgba)
        for (int c = 0; c < 4; ++c)
            if (keep[c] == 0.0f) v[c] = 0.0f;  // not v * 0: NaN * 0 is NaN
}

std::vector<std::uint8_t> readMaskFile(const std::string& path, int width, int height) {
    Frame m;
    try {
        m = readFrame(path);
    } catch (const Error& e) {
        throw Error(e.code(), e.where(), "compare: " + e.message());
    }
    if (m.width != width || m.height != height)
        throw Error(ExitCode::SizeMismatch,
                    "compare: mask " + path + " is " + std::to_string(m.width) + "x" +
                        std::to_string(m.height) + ", the images are " + std::to_string(width) +
                        "x" + std::to_string(height));
    std::vector<std::uint8_t> mask(m.pixelCount());
    for (std::size_t i = 0; i < mask.size(); ++i) {
        const glm::vec4& v = m.rgba[i];
        // readFrame gives alpha 1 to files without alpha: colour decides there.
        mask[i] = (v.r != 0.0f || v.g != 0.0f || v.b != 0.0f) ? 1 : 0;
    }
    return mask;
}

}  // namespace shadediff::compare
