// shadediff camera SCENE [--size WxH] [-o FILE]: the view as matrices and
// conventions (JSON), so that another renderer can draw the very image
// shadediff compares against (one function in core, makeCameraModel, makes
// the GL matrices and the primary rays).
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/validate.h"
#include "src/camera.h"
#include "src/files.h"

namespace shadediff::cli {
namespace {

// Row-major: json[row][column] of a glm (column-major) matrix.
nlohmann::json rows(const glm::mat4& m) {
    nlohmann::json out = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) out.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
    return out;
}
nlohmann::json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

std::vector<Command> registerCameraCommands(CLI::App& app) {
    struct Args {
        std::string scene, size, output = "-";
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "camera", "Print the scene's view as matrices and pixel conventions (JSON)");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name")->required();
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    cmd->add_option("-o,--output", a->output, "Output file ('-': stdout)")->default_str("-");
    return {{cmd, [a] {
                 const Scene scene = loadSceneArgument(a->scene);
                 int w = scene.image.width, h = scene.image.height;
                 if (!a->size.empty()) parseSize(a->size, w, h);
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
                 writeOutput(a->output, j.dump(2) + "\n");
                 return 0;
             }}};
}

}  // namespace shadediff::cli
