#include "src/scene/camera.h"

#include <cmath>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

namespace shadediff {

CameraModel makeCameraModel(const Camera& camera, int width, int height) {
    CameraModel m;
    m.eye = camera.position;
    m.width = width;
    m.height = height;
    m.aspect = float(width) / float(height);
    m.near = camera.near;
    m.far = camera.far;
    m.tanHalfFovY = std::tan(glm::radians(camera.fovYDeg) * 0.5f);
    m.viewFromWorld = glm::lookAt(camera.position, camera.target, camera.up);
    m.clipFromView =
        glm::perspective(glm::radians(camera.fovYDeg), m.aspect, camera.near, camera.far);
    m.clipFromWorld = m.clipFromView * m.viewFromWorld;
    // viewFromWorld is rigid: its inverse is the transposed rotation and the eye.
    glm::mat3 rotation = glm::transpose(glm::mat3(m.viewFromWorld));
    m.worldFromView = glm::mat4(rotation);
    m.worldFromView[3] = glm::vec4(camera.position, 1.0f);
    return m;
}

glm::vec2 CameraModel::project(const glm::vec3& world) const {
    glm::vec4 clip = clipFromWorld * glm::vec4(world, 1.0f);
    glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return glm::vec2((ndc.x + 1.0f) * 0.5f * float(width), (1.0f - ndc.y) * 0.5f * float(height));
}

std::vector<glm::vec2> samplePattern(int n) {
    // Standard patterns in 1/16 pixel units from the centre, y down.
    static const int k2[][2] = {{4, 4}, {-4, -4}};
    static const int k4[][2] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
    static const int k8[][2] = {{1, -3}, {-1, 3},  {5, 1}, {-3, -5},
                                {-5, 5}, {-7, -1}, {3, 7}, {7, -7}};
    static const int k16[][2] = {{1, 1},  {-1, -3}, {-3, 2}, {4, -1}, {-5, -2}, {2, 5},
                                 {5, 3},  {3, -5},  {-2, 6}, {0, -7}, {-4, -6}, {-6, 4},
                                 {-8, 0}, {7, -4},  {6, 7},  {-7, -8}};
    auto table = [](const int(*t)[2], int count) {
        std::vector<glm::vec2> out;
        for (int i = 0; i < count; ++i)
            out.emplace_back(0.5f + float(t[i][0]) / 16.0f, 0.5f + float(t[i][1]) / 16.0f);
        return out;
    };
    if (n <= 1) return {glm::vec2(0.5f)};
    if (n == 2) return table(k2, 2);
    if (n == 4) return table(k4, 4);
    if (n == 8) return table(k8, 8);
    if (n == 16) return table(k16, 16);
    std::vector<glm::vec2> out;
    int k = int(std::lround(std::sqrt(double(n))));
    if (k * k == n) {
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i)
                out.emplace_back((float(i) + 0.5f) / float(k), (float(j) + 0.5f) / float(k));
        return out;
    }
    for (int i = 0; i < n; ++i) {
        unsigned bits = unsigned(i);
        double y = 0.0, scale = 0.5;
        for (; bits; bits >>= 1, scale *= 0.5)
            if (bits & 1u) y += scale;
        out.emplace_back((float(i) + 0.5f) / float(n), float(y + 0.5 / double(n)));
    }
    return out;
}

}  // namespace shadediff
