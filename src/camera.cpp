#include "src/camera.h"

#include <cmath>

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

Ray CameraModel::primaryRay(float px, float py) const {
    // NDC of the sample, then the eye-space point on the plane z = -1 that
    // projects there: x_ndc = x / (-z) / (aspect tan), y_ndc = y / (-z) / tan.
    float ndcX = 2.0f * px / float(width) - 1.0f;
    float ndcY = 1.0f - 2.0f * py / float(height);
    glm::vec3 dView(ndcX * aspect * tanHalfFovY, ndcY * tanHalfFovY, -1.0f);
    float len = glm::length(dView);
    Ray ray;
    ray.origin = eye;
    ray.direction = glm::normalize(glm::mat3(worldFromView) * dView);
    // dView has z = -1, so the near plane z = -near is at t = near * |dView|.
    ray.tMin = near * len;
    ray.tMax = far * len;
    return ray;
}

glm::vec2 CameraModel::project(const glm::vec3& world) const {
    glm::vec4 clip = clipFromWorld * glm::vec4(world, 1.0f);
    glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return glm::vec2((ndc.x + 1.0f) * 0.5f * float(width), (1.0f - ndc.y) * 0.5f * float(height));
}

float CameraModel::viewDepth(const glm::vec3& world) const {
    return -(viewFromWorld * glm::vec4(world, 1.0f)).z;
}

}  // namespace shadediff
