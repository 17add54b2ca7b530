// A synthetic render pair for the image benchmarks (compare_bench,
// flip_bench): shaded spheres over a gradient, as smooth and as compressible
// as a real render, and the same scene as a rasterizer might draw it.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include <glm/glm.hpp>

#include "src/image/frame.h"

namespace shadediff::bench {

struct SyntheticSphere {
    float cx, cy, r;  // pixels
    glm::vec3 colour;
};

// Lambert + a Blinn-Phong-like highlight (`highlight` times the specular
// term) on a sphere's analytic normal at pixel position (x, y).
inline glm::vec3 shadeSphere(const SyntheticSphere& s, float x, float y, float highlight) {
    const float dx = (x - s.cx) / s.r, dy = (y - s.cy) / s.r;
    const float dz = std::sqrt(std::max(0.0f, 1.0f - dx * dx - dy * dy));
    const glm::vec3 n(dx, -dy, dz);
    const glm::vec3 l = glm::normalize(glm::vec3(-0.4f, 0.6f, 0.7f));
    const float diffuse = std::max(0.0f, glm::dot(n, l));
    const glm::vec3 h = glm::normalize(l + glm::vec3(0, 0, 1));
    const float specular = std::pow(std::max(0.0f, glm::dot(n, h)), 40.0f);
    return 0.05f + s.colour * diffuse + glm::vec3(highlight * specular);
}

// The reference (exact: shading at every pixel) or the test (shading
// bilinearly interpolated from a 16-pixel grid, each radius 0.5 px larger).
inline Frame syntheticRender(int width, int height, std::span<const SyntheticSphere> spheres,
                             bool exact, float highlight) {
    Frame f(width, height);
    constexpr float kGrid = 16.0f;
    auto shade = [highlight](const SyntheticSphere& s, float x, float y) {
        return shadeSphere(s, x, y, highlight);
    };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float px = x + 0.5f, py = y + 0.5f;
            glm::vec3 c(0.1f + 0.2f * py / height, 0.12f, 0.2f - 0.1f * px / width);
            for (const SyntheticSphere& s0 : spheres) {
                SyntheticSphere s = s0;
                if (!exact) s.r += 0.5f;
                const float d2 = (px - s.cx) * (px - s.cx) + (py - s.cy) * (py - s.cy);
                if (d2 > s.r * s.r) continue;
                if (exact) {
                    c = shade(s, px, py);
                } else {
                    const float gx = std::floor(px / kGrid) * kGrid,
                                gy = std::floor(py / kGrid) * kGrid;
                    const float tx = (px - gx) / kGrid, ty = (py - gy) / kGrid;
                    c = glm::mix(
                        glm::mix(shade(s, gx, gy), shade(s, gx + kGrid, gy), tx),
                        glm::mix(shade(s, gx, gy + kGrid), shade(s, gx + kGrid, gy + kGrid), tx),
                        ty);
                }
            }
            f.at(x, y) = glm::vec4(c, 1.0f);
        }
    return f;
}

}  // namespace shadediff::bench
