#include "src/scene/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/gtc/constants.hpp>

#include "src/image/frame.h"
#include "src/util/error.h"

namespace shadediff {

Texture loadTexture(const std::string& path) {
    const Frame f = readFrame(path);
    Texture t;
    t.file = path;
    t.width = f.width;
    t.height = f.height;
    t.texels = f.rgba;
    return t;
}

namespace {

// Value noise on a 3D lattice (hash of the lattice point, smooth
// interpolation): seamless on the sphere when sampled at unit directions.
float latticeValue(int x, int y, int z) {
    std::uint32_t h =
        std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u ^ std::uint32_t(z) * 83492791u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return float(h & 0xFFFFFFu) / float(0xFFFFFF);
}

float valueNoise(glm::vec3 p) {
    const glm::vec3 f = glm::floor(p), t = p - f;
    const glm::vec3 s = t * t * (3.0f - 2.0f * t);
    const int x = int(f.x), y = int(f.y), z = int(f.z);
    float c[2][2][2];
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
            for (int k = 0; k < 2; ++k) c[i][j][k] = latticeValue(x + i, y + j, z + k);
    auto lerp = [](float a, float b, float w) { return a + (b - a) * w; };
    const float x00 = lerp(c[0][0][0], c[1][0][0], s.x), x10 = lerp(c[0][1][0], c[1][1][0], s.x);
    const float x01 = lerp(c[0][0][1], c[1][0][1], s.x), x11 = lerp(c[0][1][1], c[1][1][1], s.x);
    return lerp(lerp(x00, x10, s.y), lerp(x01, x11, s.y), s.z);
}

float fbm(glm::vec3 p) {
    float sum = 0, amplitude = 0.5f;
    for (int octave = 0; octave < 5; ++octave) {
        sum += amplitude * valueNoise(p);
        p *= 2.03f;
        amplitude *= 0.5f;
    }
    return sum;  // in [0, ~0.97]
}

glm::vec3 earth(float u, float v) {
    // u = longitude / 2 pi, v = latitude mapped to [0, 1] (1 = north pole),
    // as makeSphere's texture coordinates.
    const float phi = glm::two_pi<float>() * u, theta = glm::pi<float>() * (1.0f - v);
    const glm::vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta),
                      std::sin(theta) * std::cos(phi));
    const float h = fbm(2.2f * d + glm::vec3(7.1f, 3.3f, 1.7f));
    const float latitude = std::abs(90.0f - 180.0f * (1.0f - v));  // degrees from the equator
    if (latitude > 72.0f + 8.0f * (h - 0.5f)) return {0.85f, 0.88f, 0.9f};  // ice
    if (h < 0.52f) {
        const float depth = (0.52f - h) / 0.52f;
        return glm::mix(glm::vec3(0.02f, 0.12f, 0.32f), glm::vec3(0.005f, 0.02f, 0.09f),
                        std::min(1.0f, 2.5f * depth));
    }
    const float height = (h - 0.52f) / 0.45f;  // 0 at the coast
    const glm::vec3 green(0.06f, 0.22f, 0.04f), brown(0.28f, 0.18f, 0.07f);
    return glm::mix(green, brown, std::min(1.0f, 1.6f * height));
}

}  // namespace

const std::vector<std::string>& proceduralTextureNames() {
    static const std::vector<std::string> names = {"earth", "checker", "uv-grid"};
    return names;
}

Texture proceduralTexture(const std::string& name, int width, int height) {
    const auto& names = proceduralTextureNames();
    if (std::find(names.begin(), names.end(), name) == names.end())
        throw Error(ExitCode::Usage,
                    "unknown procedural texture \"" + name + "\" (known: earth, checker, uv-grid)");
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw Error(ExitCode::Usage, "texture size must be 1..16384 on each side");
    Texture t;
    t.file = "procedural:" + name;
    t.width = width;
    t.height = height;
    t.texels.resize(std::size_t(width) * height);
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            // The texel's centre in (u, v), v up (texture.h).
            const float u = (float(i) + 0.5f) / float(width);
            const float v = 1.0f - (float(j) + 0.5f) / float(height);
            glm::vec3 c(1.0f);
            if (name == "earth") {
                c = earth(u, v);
            } else if (name == "checker") {
                const bool odd = (int(std::floor(8 * u)) + int(std::floor(8 * v))) % 2 != 0;
                c = odd ? glm::vec3(0.9f) : glm::vec3(0.05f);
            } else {
                const bool line = std::fmod(8 * u, 1.0f) < 0.06f || std::fmod(8 * v, 1.0f) < 0.06f;
                c = line ? glm::vec3(1.0f) : glm::vec3(u, v, 0.15f);
            }
            t.texels[std::size_t(j) * width + i] = glm::vec4(c, 1.0f);
        }
    return t;
}

void writeTexture(const Texture& t, const std::string& path) {
    std::vector<std::uint8_t> bytes(std::size_t(t.width) * t.height * 3);
    for (std::size_t p = 0; p < t.texels.size(); ++p)
        for (int c = 0; c < 3; ++c) {
            const float x = t.texels[p][c];
            const float v = x > 0.0f ? std::min(x, 1.0f) : 0.0f;  // NaN -> 0
            bytes[3 * p + c] = std::uint8_t(std::lround(255.0f * srgbEncode(v)));
        }
    writeImage8(path, t.width, t.height, 3, bytes.data());
}

}  // namespace shadediff
