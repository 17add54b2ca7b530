#include "report/camera_json.h"

#include <nlohmann/json.hpp>

#include "src/scene/camera.h"

namespace shadediff::report {
namespace {

// Row-major: json[row][column] of a glm (column-major) matrix.
nlohmann::json rows(const glm::mat4& m) {
    nlohmann::json out = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) out.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
    return out;
}
nlohmann::json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

std::string cameraJson(const Scene& scene, int w, int h) {
    const CameraModel c = makeCameraModel(scene.camera, w, h);
    const nlohmann::json j = {
        {"schema", "shadediff-camera/1"},
        {"scene", scene.name},
        {"image", {{"width", w}, {"height", h}}},
        {"camera",
         {{"position", vec(scene.camera.position)},
          {"target", vec(scene.camera.target)},
          {"up", vec(scene.camera.up)},
          {"fov_y_deg", scene.camera.fovYDeg},
          {"near", scene.camera.near},
          {"far", scene.camera.far}}},
        {"eye", vec(c.eye)},
        {"matrix_layout",
         "row-major: m[row][column]; column vectors, p_clip = clip_from_world * "
         "(x, y, z, 1)"},
        {"view_from_world", rows(c.viewFromWorld)},
        {"clip_from_view", rows(c.clipFromView)},
        {"clip_from_world", rows(c.clipFromWorld)},
        {"conventions",
         {{"world",
           "right-handed; the view looks down -z of view space, y up "
           "(gluLookAt)"},
          {"projection",
           "gluPerspective: vertical field of view, aspect = width "
           "/ height, NDC z in [-1, 1]"},
          {"pixel", "pixel (x, y): column x from the left, row y from the top"},
          {"pixel_centre",
           "the centre of pixel (x, y) is NDC (2 (x + 0.5) / width - 1, "
           "1 - 2 (y + 0.5) / height); one sample per pixel goes through it, "
           "where OpenGL samples"},
          {"depth_aov", "eye-space distance along -z, positive"}}},
    };
    return j.dump(2) + "\n";
}

}  // namespace shadediff::report
