// The one camera model both renderers use: the GL matrices and the primary
// rays come from the same numbers, so the two images line up pixel for pixel.
//
// Conventions (docs/design.md): pixel (x, y) has column x from the left and row y
// from the top; its centre is at NDC (2(x + 0.5)/W - 1, 1 - 2(y + 0.5)/H).
// Continuous pixel coordinates (px, py) put that centre at (x + 0.5, y + 0.5).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "src/scene/scene.h"

namespace shadediff {

struct Ray {
    glm::vec3 origin;     // world space: the eye
    glm::vec3 direction;  // world space, unit length
    float tMin;           // world units along direction: where the ray crosses the near plane
    float tMax;           // world units along direction: where it crosses the far plane
};

struct CameraModel {
    glm::mat4 viewFromWorld;  // gluLookAt
    glm::mat4 clipFromView;   // gluPerspective (GL clip space, NDC z in [-1, 1])
    glm::mat4 clipFromWorld;  // clipFromView * viewFromWorld
    glm::mat4 worldFromView;  // inverse of viewFromWorld (exact: rigid transform)
    glm::vec3 eye;            // world space
    float tanHalfFovY;        // tan(fov_y / 2)
    float aspect;             // width / height
    float near, far;          // eye-space distances
    int width, height;        // pixels

    // The ray through continuous pixel coordinates (px, py); the centre of
    // pixel (x, y) is (x + 0.5, y + 0.5).
    Ray primaryRay(float px, float py) const;

    // Where a world-space point lands, in continuous pixel coordinates
    // (through clipFromWorld, the way OpenGL's viewport transform does it).
    glm::vec2 project(const glm::vec3& world) const;

    // Eye-space depth (distance along the view axis, positive in front).
    float viewDepth(const glm::vec3& world) const;
};

// Inline, both: the ray tracer calls them for every primary ray, from code
// compiled for several instruction sets (raytrace/raytracer.cpp,
// SHADEDIFF_CLONES); measured +1-2% each on the Cornell box.
inline Ray CameraModel::primaryRay(float px, float py) const {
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

inline float CameraModel::viewDepth(const glm::vec3& world) const {
    return -(viewFromWorld * glm::vec4(world, 1.0f)).z;
}

// The N sample positions inside a pixel, as offsets in [0, 1)^2 from its
// top-left corner (x right, y down), shared by both renderers. N = 1 is the
// centre. N = 2, 4, 8, 16 are the Direct3D / Vulkan standard multisample
// patterns (what Mesa's llvmpipe uses for MSAA). Other N: a k x k grid of
// stratum centres when N = k^2, else N-rooks strata (x_i = (i + 0.5)/N) with
// y from the base-2 radical inverse of i. Deterministic: the same every run.
std::vector<glm::vec2> samplePattern(int n);

// Validates nothing: the scene loader already did. width/height in pixels.
CameraModel makeCameraModel(const Camera& camera, int width, int height);

}  // namespace shadediff
