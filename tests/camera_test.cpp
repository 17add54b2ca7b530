// The camera: a primary ray through a pixel centre projects back to that
// pixel centre through the GL matrices, and the clip planes agree.
#include <gtest/gtest.h>

#include "src/scene/camera.h"

namespace shadediff {
namespace {

Camera testCamera() {
    Camera c;
    c.position = {1.5f, 2.0f, 4.0f};
    c.target = {-0.3f, 0.2f, 0.1f};
    c.up = {0.1f, 1.0f, 0.0f};
    c.fovYDeg = 50.0f;
    c.near = 0.25f;
    c.far = 40.0f;
    return c;
}

TEST(Camera, PrimaryRayProjectsBackToThePixelCentre) {
    CameraModel cam = makeCameraModel(testCamera(), 320, 200);
    double worst = 0.0;
    for (int y = 0; y < 200; y += 7) {
        for (int x = 0; x < 320; x += 11) {
            glm::vec2 centre(x + 0.5f, y + 0.5f);
            Ray r = cam.primaryRay(centre.x, centre.y);
            EXPECT_NEAR(glm::length(r.direction), 1.0f, 1e-6f);
            for (float t : {r.tMin, 1.0f, 7.5f}) {
                glm::vec2 p = cam.project(r.origin + t * r.direction);
                worst = std::max(worst, double(glm::distance(p, centre)));
            }
        }
    }
    EXPECT_LT(worst, 1e-5 * 320) << "worst reprojection error " << worst << " px";
    EXPECT_LT(worst, 1e-3);
}

TEST(Camera, PixelCentreConventionMatchesDesign) {
    // Pixel (0, 0) is top-left: its centre is NDC (-1 + 1/W, 1 - 1/H).
    CameraModel cam = makeCameraModel(testCamera(), 4, 2);
    Ray r = cam.primaryRay(0.5f, 0.5f);
    glm::vec4 clip = cam.clipFromWorld * glm::vec4(r.origin + 3.0f * r.direction, 1.0f);
    EXPECT_NEAR(clip.x / clip.w, -1.0f + 1.0f / 4.0f, 1e-6f);
    EXPECT_NEAR(clip.y / clip.w, 1.0f - 1.0f / 2.0f, 1e-6f);
}

TEST(Camera, RayClipDistancesAreTheGlPlanes) {
    CameraModel cam = makeCameraModel(testCamera(), 64, 64);
    Ray r = cam.primaryRay(3.5f, 60.5f);  // off-centre: |dView| > 1
    EXPECT_NEAR(cam.viewDepth(r.origin + r.tMin * r.direction), 0.25f, 1e-5f);
    EXPECT_NEAR(cam.viewDepth(r.origin + r.tMax * r.direction), 40.0f, 1e-3f);
    // GL NDC depth: -1 on the near plane, +1 on the far plane.
    glm::vec4 n = cam.clipFromWorld * glm::vec4(r.origin + r.tMin * r.direction, 1.0f);
    glm::vec4 f = cam.clipFromWorld * glm::vec4(r.origin + r.tMax * r.direction, 1.0f);
    EXPECT_NEAR(n.z / n.w, -1.0f, 1e-4f);
    EXPECT_NEAR(f.z / f.w, 1.0f, 1e-3f);
}

TEST(Camera, CentreRayLooksAtTheTarget) {
    Camera c = testCamera();
    CameraModel cam = makeCameraModel(c, 100, 100);
    Ray r = cam.primaryRay(50.0f, 50.0f);
    EXPECT_NEAR(glm::distance(r.direction, glm::normalize(c.target - c.position)), 0.0f, 1e-6f);
    EXPECT_NEAR(cam.viewDepth(c.target), glm::length(c.target - c.position), 1e-5f);
}

}  // namespace
}  // namespace shadediff
